"""Streaming: one `update` per sample equals `update_batch`, and batches
split anywhere equal one batch (the state carries over)."""

import numpy as np
import pandas as pd
import pytest

import leanest
from conftest import assert_same_bits
from leanest import LeanestError

# Every channel ImuRoll takes (the simulated log has them all).
CHANS = ["gyro_x", "gyro_y", "gyro_z", "gyro_y45", "gyro_z45", "acc_x", "acc_y", "acc_z", "speed"]


@pytest.fixture(scope="module")
def log(moto_csv):
    return leanest.read_log(moto_csv).iloc[:3000]


@pytest.mark.parametrize("method", ["blend", "speed", "gyro", "fusion"])
def test_update_equals_update_batch(log, method):
    t = log["t"].to_numpy()
    cols = {c: log[c].to_numpy() for c in CHANS}
    batch = pd.DataFrame(leanest.ImuRoll(method=method).update_batch(t, **cols))
    one = leanest.ImuRoll(method=method)
    rows = []
    for k in range(len(t)):
        e = one.update(t[k], **{c: float(v[k]) for c, v in cols.items()})
        rows.append([getattr(e, n) for n in leanest.ImuRoll.columns])
    assert_same_bits(pd.DataFrame(rows, columns=leanest.ImuRoll.columns), batch)


def test_batches_split_anywhere(log):
    t = log["t"].to_numpy()
    cols = {c: log[c].to_numpy() for c in CHANS}
    whole = pd.DataFrame(leanest.ImuRoll().update_batch(t, **cols))
    est = leanest.ImuRoll()
    parts = [pd.DataFrame(est.update_batch(t[a:b], **{c: v[a:b] for c, v in cols.items()}))
             for a, b in [(0, 1), (1, 1234), (1234, 3000)]]
    assert_same_bits(pd.concat(parts, ignore_index=True), whole)


def test_car_update_equals_update_batch(car_csv):
    log = leanest.read_log(car_csv).iloc[:2000]
    names = ["wheel_speed_fl", "wheel_speed_fr", "wheel_speed_rl", "wheel_speed_rr",
             "drive_torque", "acc_x", "acc_y", "gyro_x", "gyro_z"]
    t = log["t"].to_numpy()
    arrays = [log[n].to_numpy() for n in names]
    batch = pd.DataFrame(leanest.CarObserver().update_batch(t, *arrays))
    one = leanest.CarObserver()
    rows = [[t[k], *one.update(t[k], *[float(a[k]) for a in arrays])] for k in range(len(t))]
    assert_same_bits(pd.DataFrame(rows, columns=leanest.CarObserver.columns), batch)


def test_row_without_channels_keeps_the_clock():
    # dt spans the row without a channel: the next estimate is the one an
    # estimator fed without that row gives.
    a, b = leanest.ImuRoll(method="naive"), leanest.ImuRoll(method="naive")
    a.update(0.0, gyro_x=0.1)
    assert a.update(0.5) is None
    b.update(0.0, gyro_x=0.1)
    assert a.update(1.0, gyro_x=0.1).roll == b.update(1.0, gyro_x=0.1).roll


def test_refused_batch_leaves_the_state(log):
    # The whole batch is checked before its first row is fed: a batch
    # refused at any row changes nothing, whatever the fault.
    t = log["t"].to_numpy()
    cols = {c: log[c].to_numpy() for c in CHANS}
    part = lambda a, b, **over: {c: over.get(c, v[a:b]) for c, v in cols.items()}  # noqa: E731
    est, ref = leanest.ImuRoll(), leanest.ImuRoll()
    est.update_batch(t[:1000], **part(0, 1000))
    ref.update_batch(t[:1000], **part(0, 1000))
    late = t[1000:2000].copy()
    late[500] = late[499]
    with pytest.raises(LeanestError, match=r"ImuRoll, row 1501 \(line 1502\): time t = .* does not come after"):
        est.update_batch(late, **part(1000, 2000))
    with pytest.raises(LeanestError, match=r"ImuRoll, row 1001 .*does not come after"):
        est.update_batch(t[500:600], **part(500, 600))
    gyro = cols["gyro_z"][1000:2000].copy()
    gyro[700] = -np.inf
    with pytest.raises(LeanestError, match=r"ImuRoll, row 1701 .*column `gyro_z`: `-inf` is not a finite"):
        est.update_batch(t[1000:2000], **part(1000, 2000, gyro_z=gyro))
    nan_t = t[1000:2000].copy()
    nan_t[-1] = np.nan
    with pytest.raises(LeanestError, match=r"ImuRoll, row 2000 .*the time `t` is empty"):
        est.update_batch(nan_t, **part(1000, 2000))
    assert_same_bits(pd.DataFrame(est.update_batch(t[1000:], **part(1000, 3000))),
                     pd.DataFrame(ref.update_batch(t[1000:], **part(1000, 3000))))


def test_update_refuses_an_infinity_as_the_cli_does():
    est = leanest.ImuRoll(method="speed")
    with pytest.raises(LeanestError, match=r"ImuRoll, row 1 .*column `speed`: `inf`"):
        est.update(0.0, gyro_x=0.0, gyro_z=0.0, speed=np.inf)
    # Refused, so the next row is row 1 at any time.
    assert est.update(-1.0, gyro_x=0.0, gyro_z=0.0, speed=5.0).valid


def two_car_streams(car_csv):
    """The first 2000 rows of the car log as (t, channels), and two
    observers fed its first 1000 rows alike."""
    log = leanest.read_log(car_csv).iloc[:2000]
    names = ["wheel_speed_fl", "wheel_speed_fr", "wheel_speed_rl", "wheel_speed_rr",
             "drive_torque", "acc_x", "acc_y", "gyro_x", "gyro_z"]
    t = log["t"].to_numpy()
    arrays = [log[n].to_numpy() for n in names]
    obs, ref = leanest.CarObserver(), leanest.CarObserver()
    obs.update_batch(t[:1000], *[a[:1000] for a in arrays])
    ref.update_batch(t[:1000], *[a[:1000] for a in arrays])
    return t, arrays, obs, ref


def same_rest(t, arrays, obs, ref):
    """Both observers give the same bits on rows 1000 on."""
    assert_same_bits(pd.DataFrame(obs.update_batch(t[1000:], *[a[1000:] for a in arrays])),
                     pd.DataFrame(ref.update_batch(t[1000:], *[a[1000:] for a in arrays])))


def test_car_refused_batch_leaves_the_state(car_csv):
    t, arrays, obs, ref = two_car_streams(car_csv)
    bad = t[1000:].copy()
    bad[600] = np.nan
    with pytest.raises(LeanestError, match=r"CarObserver, row 1601: time t = NaN"):
        obs.update_batch(bad, *[a[1000:] for a in arrays])
    same_rest(t, arrays, obs, ref)


def test_car_refuses_an_infinity_as_the_cli_does(car_csv):
    # A file cannot carry an infinite channel value, so neither can the
    # stream: the batch is refused naming column and row, and changes nothing.
    t, arrays, obs, ref = two_car_streams(car_csv)
    late = [a[1000:].copy() for a in arrays]
    late[8][700] = -np.inf  # gyro_z, row 1701
    late[4][800] = np.inf  # drive_torque, a later row: the earliest is named
    with pytest.raises(LeanestError,
                       match=r"CarObserver, row 1701 .*column `gyro_z`: `-inf` is not a finite"):
        obs.update_batch(t[1000:], *late)
    same_rest(t, arrays, obs, ref)
    one = leanest.CarObserver()
    with pytest.raises(LeanestError, match=r"CarObserver, row 1 .*column `acc_y`: `inf`"):
        one.update(0.0, *[10.0] * 4, 0.0, 0.0, np.inf, 0.0, 0.0)
    # Refused, so the next row is row 1 at any time.
    one.update(-1.0, *[10.0] * 4, 0.0, 0.0, 0.0, 0.0, 0.0)
