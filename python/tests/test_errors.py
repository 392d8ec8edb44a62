"""Bad input raises LeanestError (a ValueError) with a message that says
what is wrong and where, never a panic or a crash."""

import numpy as np
import pandas as pd
import pytest

import leanest
from leanest import LeanestError


def small_log(n=500):
    t = np.arange(n) * 0.01
    return pd.DataFrame({"t": t, "gyro_x": np.zeros(n), "gyro_z": np.zeros(n),
                         "speed": np.full(n, 10.0)})


def test_error_is_a_value_error():
    assert issubclass(LeanestError, ValueError)


def test_wrong_dtype_in_a_dataframe():
    df = small_log()
    df["gyro_x"] = ["a"] * len(df)
    with pytest.raises(LeanestError, match=r"column 'gyro_x': object values"):
        leanest.estimate_imu(df)


def test_wrong_dtype_in_update_batch():
    t = np.arange(10) * 0.01
    with pytest.raises(LeanestError, match=r"column 'gyro_x'.*float64"):
        leanest.ImuRoll().update_batch(t, gyro_x=np.zeros(10, dtype=np.int32),
                                       gyro_z=np.zeros(10), speed=np.ones(10))


def test_strided_and_short_arrays():
    t = np.arange(20) * 0.01
    with pytest.raises(LeanestError, match="contiguous"):
        leanest.ImuRoll().update_batch(t[::2], gyro_x=np.zeros(10), gyro_z=np.zeros(10),
                                       speed=np.ones(10))
    with pytest.raises(LeanestError, match=r"column 'speed': 5 values, but t has 20"):
        leanest.ImuRoll().update_batch(t, gyro_x=np.zeros(20), gyro_z=np.zeros(20),
                                       speed=np.ones(5))


def test_missing_column():
    with pytest.raises(LeanestError, match=r"speed"):
        leanest.estimate_imu(small_log().drop(columns="speed"), method="speed")
    with pytest.raises(LeanestError, match=r"speed"):
        leanest.ImuRoll(method="speed").update(0.0, gyro_x=0.0, gyro_z=0.0)
    with pytest.raises(LeanestError, match=r"no column 'wheel_speed_fl'"):
        leanest.estimate_car(small_log())


def test_nan_time():
    df = small_log()
    df.loc[7, "t"] = np.nan
    with pytest.raises(LeanestError, match=r"row 8"):
        leanest.estimate_imu(df)
    est = leanest.ImuRoll()
    with pytest.raises(LeanestError, match=r"ImuRoll, row 1"):
        est.update(float("nan"), gyro_x=0.0, gyro_z=0.0, speed=1.0)


def test_infinite_value():
    df = small_log()
    df.loc[3, "gyro_x"] = np.inf
    with pytest.raises(LeanestError, match=r"gyro_x"):
        leanest.estimate_imu(df)


def test_time_not_increasing():
    df = small_log()
    df.loc[10, "t"] = df.loc[9, "t"]
    with pytest.raises(LeanestError, match=r"row 11.*does not come after"):
        leanest.estimate_imu(df)
    est = leanest.ImuRoll()
    est.update(1.0, gyro_x=0.0, gyro_z=0.0, speed=1.0)
    with pytest.raises(LeanestError, match=r"does not come after t = 1 s"):
        est.update(0.5, gyro_x=0.0, gyro_z=0.0, speed=1.0)
    # The refused sample left the state as it was.
    assert est.update(1.01, gyro_x=0.0, gyro_z=0.0, speed=1.0).valid
    obs = leanest.CarObserver()
    obs.update(1.0, *[10.0] * 4, 0.0, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(LeanestError, match=r"does not come after"):
        obs.update(1.0, *[10.0] * 4, 0.0, 0.0, 0.0, 0.0, 0.0)


def test_corrupt_files(tmp_path):
    junk = tmp_path / "junk.fit"
    junk.write_bytes(b"\x0e\x10garbage that is no FIT file" * 3)
    with pytest.raises(LeanestError, match=r"junk.fit"):
        leanest.read_ride(junk)
    with pytest.raises(LeanestError, match=r"junk.fit"):
        leanest.estimate_gps(junk)
    bad = tmp_path / "bad.csv"
    bad.write_text("t,gyro_x,gyro_z,speed\n0,0,0,1\n0.01,abc,0,1\n")
    with pytest.raises(LeanestError, match=r"bad.csv.*row 2.*gyro_x"):
        leanest.estimate_imu(bad)
    with pytest.raises(LeanestError, match=r"no such file|No such file|not found"):
        leanest.read_log(tmp_path / "absent.csv")


def test_shared_truncated_fit_is_repaired_and_said(shared):
    # A FIT file that breaks off keeps the records before the break, as the
    # CLI does, and says so; it is not an error.
    ride = leanest.read_ride(shared / "rides" / "activity-unexpected-eof.fit")
    assert len(ride) > 0
    assert any("breaks off" in r for r in ride.repairs)


def test_bad_options_have_the_cli_messages():
    with pytest.raises(LeanestError, match=r"fc=-1: give a cut-off in Hz > 0"):
        leanest.ImuRoll(fc=-1.0)
    with pytest.raises(LeanestError, match=r"unknown method 'kalmann'; choose one of speed"):
        leanest.estimate_imu(small_log(), method="kalmann")
    with pytest.raises(LeanestError, match=r"no such preset"):
        leanest.estimate_gps(pd.DataFrame({"t": [0.0, 1.0], "lat": [45.0, 45.0001],
                                           "lon": [7.0, 7.0001]}), vehicle="tandem")
    with pytest.raises(LeanestError, match=r"no scenario named 'moon'"):
        leanest.simulate("moon")
    with pytest.raises(LeanestError, match=r"lean_lead"):
        leanest.ImuRoll(lean_lead=42.0)
    with pytest.raises(LeanestError, match=r"tyre_radius= and cog_height= go together"):
        leanest.estimate_imu(small_log(), tyre_radius=0.06)


def test_nullable_dtypes():
    # pandas' nullable and pyarrow-backed numbers are numbers: read as
    # float64 when complete, refused with the column and row when not.
    from conftest import assert_same_bits
    df = small_log()
    df["gyro_x"] = np.sin(np.arange(len(df)) * 0.05) * 0.2
    plain = leanest.estimate_imu(df, calibration="none")
    nullable = df.astype({"gyro_x": "Float64", "gyro_z": "Int64", "speed": "float64[pyarrow]"})
    assert_same_bits(leanest.estimate_imu(nullable, calibration="none"), plain)
    for col in ["gyro_x", "gyro_z", "speed"]:
        holed = nullable.copy()
        holed.loc[7, col] = pd.NA
        with pytest.raises(LeanestError, match=rf"column '{col}', row 8: missing value \(pandas NA\)"):
            leanest.estimate_imu(holed)
