"""The Spark batch on local[2]: every shared ride file, 20 simulated rides
and a corrupt file; one Parquet partition per ride with the CLI's metadata,
a summary row per file, an error row for the broken one."""

import os
import shutil
import sys

import numpy as np
import pandas as pd
import pytest

import leanest
import leanest.spark
from conftest import assert_same_bits, read_parquet

pyspark = pytest.importorskip("pyspark", reason="pyspark is not installed")


def gps_csv(path, seed):
    """A simulated slalom's GNSS fixes (76 s, 10 Hz) as a canonical ride CSV."""
    run = leanest.simulate("motorcycle-slalom", seed=seed, rate=10.0)
    fixes = run.dropna(subset=["lat", "lon"])
    cols = [c for c in ["t", "lat", "lon", "alt", "gnss_speed", "course"] if c in fixes]
    fixes[cols].to_csv(path, index=False, float_format="%.17g")


@pytest.fixture(scope="module")
def spark():
    if shutil.which("java") is None and not os.environ.get("JAVA_HOME"):
        pytest.skip("no Java: Spark needs a JRE (Debian: openjdk-17-jre-headless)")
    from pyspark.sql import SparkSession

    # The workers must run the interpreter that has leanest installed.
    os.environ["PYSPARK_PYTHON"] = sys.executable
    s = (SparkSession.builder.master("local[2]").appName("leanest-test")
         .config("spark.ui.enabled", "false")
         .config("spark.sql.shuffle.partitions", "4").getOrCreate())
    yield s
    s.stop()


def test_estimate_rides_on_local2(spark, shared, tmp_path):
    rides = tmp_path / "rides"
    rides.mkdir()
    for f in sorted((shared / "rides").iterdir()):
        (rides / f.name).symlink_to(f)
    for seed in range(1, 21):
        gps_csv(rides / f"sim-slalom-{seed:02d}.csv", seed)
    (rides / "broken.fit").write_bytes(b"\x0e\x10 this is not a FIT file at all " * 4)
    out = tmp_path / "out"

    # The steady method keeps CI short (the tracker's numbers are checked
    # against the CLI in test_parity.py); the plumbing is the same.
    summary = leanest.spark.estimate_rides(spark, str(rides), kind="gps", out=str(out),
                                           method="steady", vehicle="motorcycle").toPandas()

    files = sorted(p.name for p in rides.iterdir())
    assert sorted(summary["path"].map(os.path.basename)) == files
    assert set(summary["status"]) <= {"ok", "error"}
    broken = summary.set_index("ride").loc["broken"]
    assert broken["status"] == "error" and "broken.fit" in broken["error"]
    ok = summary[summary["status"] == "ok"]
    # Every simulated ride and the readable shared rides went through.
    assert ok["ride"].str.startswith("sim-slalom-").sum() == 20
    # The steady method solves no OCP window: the account says 0 coverage.
    assert (ok["ocp_coverage"] == 0.0).all(), ok[["ride", "ocp_coverage"]]
    assert (ok["roll_abs_max"] >= ok["roll_abs_p95"]).all()
    # A slalom leans about 45 degrees each way.
    sims = ok[ok["ride"].str.startswith("sim-slalom-")]
    assert (sims["roll_abs_max"] > np.radians(30)).all(), sims[["ride", "roll_abs_max"]]
    assert (ok["duration_s"] > 0).all() and (ok["wall_s"] > 0).all()

    est = pd.read_parquet(out / "estimates")
    counts = est.groupby("ride", observed=True).size()
    for _, row in ok.iterrows():
        assert counts[row["ride"]] == row["rows"], row["ride"]
    assert "broken" not in set(est["ride"].astype(str))

    # One partition, read back, is the Python estimate bit for bit, with
    # the CLI's footer.
    for name in ["sim-slalom-07", "Edge810-Vector-2013-08-16-15-35-10"]:
        part = read_parquet(out / "estimates" / f"ride={name}" / "part-0.parquet")
        path = next(rides.glob(name + ".*"))
        direct = leanest.estimate_gps(leanest.read_ride_bytes(path.name, path.read_bytes()),
                                      method="steady", vehicle="motorcycle")
        assert_same_bits(part, direct)
        meta = part.attrs["metadata"]
        assert meta["leanest.method"] == "steady"
        assert meta["leanest.param.vehicle"] == "motorcycle"
        assert meta["leanest.unit.roll"] == "rad" and meta["leanest.unit.t"] == "s"
