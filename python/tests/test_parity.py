"""The bindings give the CLI's numbers bit for bit on the same inputs, for
every estimator, and the CLI's Parquet metadata in `.attrs`."""

import json

import numpy as np
import pytest

import leanest
from conftest import assert_same_bits, read_parquet, same_metadata

IMU_METHODS = ["speed", "gyro", "blend", "naive", "inclinometer", "madgwick", "mahony", "fusion"]
# Every channel ImuRoll takes; the CLI reads whichever the log has.
ALL_CHANNELS = ["gyro_x", "gyro_y", "gyro_z", "gyro_y45", "gyro_z45", "acc_x", "acc_y", "acc_z", "speed"]
CAR_METHODS = ["smo", "super-twisting", "levant", "accel", "kalman"]


def test_simulate_matches_cli(cli, work):
    p = work / "sim-circles.parquet"
    cli("simulate", "motorcycle-circles", "--seed", 5, "-o", p)
    assert_same_bits(leanest.simulate("motorcycle-circles", seed=5), read_parquet(p))


@pytest.mark.parametrize("method", IMU_METHODS)
def test_estimate_imu_matches_cli(cli, work, moto_csv, method):
    out = work / f"imu-{method}.parquet"
    cli("estimate", "imu", moto_csv, "-o", out, "--method", method)
    ref = read_parquet(out)
    from_path = leanest.estimate_imu(moto_csv, method=method)
    assert_same_bits(from_path, ref)
    same_metadata(from_path.attrs["metadata"], ref.attrs["metadata"])
    assert from_path.attrs["method"] == method
    assert from_path.attrs["units"]["roll"] == "rad"
    # The same log as a DataFrame gives the same numbers.
    assert_same_bits(leanest.estimate_imu(leanest.read_log(moto_csv), method=method), ref)


def test_estimate_imu_options_match_cli(cli, work, moto_csv):
    out = work / "imu-opts.parquet"
    cli("estimate", "imu", moto_csv, "-o", out, "--fc", 0.25, "--lean-lead", 0.1,
        "--tyre-radius", 0.06, "--cog-height", 0.55, "--calibration", "0:8", "--gyro-delay", 0.02)
    ours = leanest.estimate_imu(moto_csv, fc=0.25, lean_lead=0.1, tyre_radius=0.06,
                                cog_height=0.55, calibration="0:8", gyro_delay=0.02)
    ref = read_parquet(out)
    assert_same_bits(ours, ref)
    same_metadata(ours.attrs["metadata"], ref.attrs["metadata"])


def test_estimate_imu_pitch_term_off_matches_cli(cli, work, moto_csv):
    # grade_time=0 is `--grade-time 0`: the blend's pitch term off; the
    # default (10 s, as the CLI's) is covered by the tests above.
    out = work / "imu-grade0.parquet"
    cli("estimate", "imu", moto_csv, "-o", out, "--grade-time", 0)
    ours = leanest.estimate_imu(moto_csv, grade_time=0.0)
    ref = read_parquet(out)
    assert_same_bits(ours, ref)
    same_metadata(ours.attrs["metadata"], ref.attrs["metadata"])
    assert ours.attrs["metadata"]["leanest.param.grade_time"] == "0"


def test_estimate_imu_preset_matches_cli(cli, work, shared):
    log = shared / "phone" / "2016-08-09-Motorbike-SensorLog.csv"
    out = work / "sensorlog.parquet"
    cli("estimate", "imu", log, "--preset", "sensorlog", "-o", out)
    assert_same_bits(leanest.estimate_imu(log, preset="sensorlog"), read_parquet(out))


@pytest.mark.parametrize("method", ["blend", "speed", "gyro", "mahony"])
def test_imu_roll_stream_matches_cli(cli, work, moto_csv, method):
    out = work / f"imu-none-{method}.parquet"
    cli("estimate", "imu", moto_csv, "-o", out, "--method", method, "--calibration", "none")
    log = leanest.read_log(moto_csv)
    chans = [c for c in ALL_CHANNELS if c in log]
    res = leanest.ImuRoll(method=method).update_batch(
        log["t"].to_numpy(), **{c: log[c].to_numpy() for c in chans})
    import pandas as pd
    assert_same_bits(pd.DataFrame(res), read_parquet(out))


@pytest.mark.parametrize("method", CAR_METHODS)
def test_estimate_car_matches_cli(cli, work, car_csv, method):
    out = work / f"car-{method}.parquet"
    cli("estimate", "car", car_csv, "-o", out, "--method", method)
    ref = read_parquet(out)
    ours = leanest.estimate_car(car_csv, method=method)
    assert_same_bits(ours, ref)
    same_metadata(ours.attrs["metadata"], ref.attrs["metadata"])
    assert_same_bits(leanest.estimate_car(leanest.read_log(car_csv), method=method), ref)


@pytest.mark.parametrize("flags, kwargs", [
    (["--roll-gradient", "7"], {"roll_gradient": 7}),
    (["--roll-gradient", "vehicle"], {"roll_gradient": "vehicle"}),
    (["--fit-roll-gradient"], {"fit_roll_gradient": True}),
])
def test_estimate_car_roll_gradient_matches_cli(cli, work, car_csv, flags, kwargs):
    out = work / f"car-grad-{flags[-1].lstrip('-')}.parquet"
    cli("estimate", "car", car_csv, "-o", out, *flags)
    ref = read_parquet(out)
    ours = leanest.estimate_car(car_csv, **kwargs)
    assert_same_bits(ours, ref)
    same_metadata(ours.attrs["metadata"], ref.attrs["metadata"])
    fit = ours.attrs["metadata"]["leanest.param.roll_gradient_fit"]
    assert fit == ("true" if kwargs.get("fit_roll_gradient") else "false")
    if kwargs.get("roll_gradient") == 7:
        assert ours.attrs["metadata"]["leanest.param.roll_gradient_deg_per_g"] == "7"


def test_estimate_car_roll_gradient_errors(car_csv):
    for bad, words in [(1.0, "outside"), ("stiff", "neither"), ([7], "number")]:
        with pytest.raises(leanest.LeanestError, match=words):
            leanest.estimate_car(car_csv, roll_gradient=bad)
    with pytest.raises(leanest.LeanestError, match="conflict"):
        leanest.estimate_car(car_csv, roll_gradient=7, fit_roll_gradient=True)


@pytest.mark.parametrize("method", ["levant", "smo"])
def test_car_observer_stream_matches_cli(cli, work, car_csv, method):
    out = work / f"car-{method}-stream.parquet"
    cli("estimate", "car", car_csv, "-o", out, "--method", method)
    log = leanest.read_log(car_csv)
    names = ["wheel_speed_fl", "wheel_speed_fr", "wheel_speed_rl", "wheel_speed_rr",
             "drive_torque", "acc_x", "acc_y", "gyro_x", "gyro_z"]
    res = leanest.CarObserver(method=method).update_batch(
        log["t"].to_numpy(), *[log[n].to_numpy() for n in names])
    import pandas as pd
    assert_same_bits(pd.DataFrame(res), read_parquet(out))


@pytest.mark.parametrize("method", ["ocp", "steady"])
def test_estimate_gps_matches_cli(cli, work, moto_csv, method):
    out = work / f"gps-{method}.parquet"
    cli("estimate", "gps", moto_csv, "-o", out, "--method", method, "--vehicle", "motorcycle")
    ref = read_parquet(out)
    ours = leanest.estimate_gps(moto_csv, method=method, vehicle="motorcycle")
    assert_same_bits(ours, ref)
    same_metadata(ours.attrs["metadata"], ref.attrs["metadata"])
    assert 0.0 <= ours.attrs["summary"]["ocp_coverage"] <= 1.0


def test_estimate_gps_fit_matches_cli(cli, work, shared):
    ride = shared / "rides" / "Edge810-Vector-2013-08-16-15-35-10.fit"
    out = work / "edge810.parquet"
    cli("estimate", "gps", ride, "-o", out, "--lean-lead", 0.2)
    ref = read_parquet(out)
    ours = leanest.estimate_gps(leanest.read_ride(ride), lean_lead=0.2)
    assert_same_bits(ours, ref)
    same_metadata(ours.attrs["metadata"], ref.attrs["metadata"])


def test_evaluate_matches_cli(cli, work, moto_csv):
    est_path = work / "imu-eval.csv"
    cli("estimate", "imu", moto_csv, "-o", est_path)
    ref = json.loads(cli("evaluate", est_path, "--truth", moto_csv, "--warmup", 10, "--json").stdout)
    ours = leanest.evaluate(leanest.read_log(est_path), leanest.read_log(moto_csv), warmup=10)
    assert ours == ref


def test_pyarrow_table_and_dict_inputs(moto_csv):
    pa = pytest.importorskip("pyarrow")
    log = leanest.read_log(moto_csv)
    ref = leanest.estimate_imu(log, method="speed")
    assert_same_bits(leanest.estimate_imu(pa.Table.from_pandas(log), method="speed"), ref)
    cols = {c: log[c].to_numpy() for c in log.columns}
    assert_same_bits(leanest.estimate_imu(cols, method="speed"), ref)
