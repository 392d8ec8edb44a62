"""The README's Python benchmarks, side by side in one run:

1. per sample: ImuRoll.update (a Python loop), ImuRoll.update_batch, the
   same estimator in Rust alone, and imufusion.Ahrs.update_no_magnetometer;
2. per ride: estimate_gps through Python against the CLI on the same file;
3. Spark: 200 simulated rides on local[1] and local[2] (rides per minute),
   and a plain Python loop over the same files.

Run: python python/bench/bench.py [--rides 200] [--cli target/release/leanest] [--parts sample,ride,spark] [--reps 9]
(needs imufusion and pyspark for parts 1 and 3; a part whose package is
missing is skipped and says so).
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import leanest


def best_of(f, rounds=5):
    best = float("inf")
    for _ in range(rounds):
        start = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - start)
    return best


def loop_best(make, n, rounds=3, chunk=1000):
    """Seconds of a Python loop of `update(k)` over k < n, where
    `make()` returns a fresh `update`: each chunk of `chunk` samples is
    timed and its best of `rounds` passes kept, so a long loop is judged
    by its least disturbed stretches as a short batch call is by its
    least disturbed pass (on a loaded machine a 100 ms loop is always
    preempted somewhere, a 1 ms call often not)."""
    starts = range(0, n, chunk)
    best = [float("inf")] * len(starts)
    for _ in range(rounds):
        up = make()
        for j, a in enumerate(starts):
            start = time.perf_counter()
            for k in range(a, min(a + chunk, n)):
                up(k)
            best[j] = min(best[j], time.perf_counter() - start)
    return sum(best)


def per_sample(reps=9):
    run = leanest.simulate("motorcycle-city", seed=1)
    t = run["t"].to_numpy()
    gx, gy, gz = (np.ascontiguousarray(run[c].to_numpy()) for c in ["gyro_x", "gyro_y", "gyro_z"])
    ax, ay, az = (np.ascontiguousarray(run[c].to_numpy()) for c in ["acc_x", "acc_y", "acc_z"])
    v = np.ascontiguousarray(run["speed"].to_numpy())
    n = len(t)
    print(f"## per sample ({n} samples of a simulated city ride, 100 Hz)")
    print(f"Rust `update` and `update_batch` alternate {reps} times, each the best of 3 passes;")
    print("the medians are given, and the median and range of the per-repetition ratios.")
    print("Python loops: per 1000-sample chunk the best of 3 passes.")
    print("| estimator | ns/sample |")
    print("|---|---:|")
    for method in ["speed", "blend"]:
        def batch():
            leanest.ImuRoll(method=method).update_batch(t, gyro_x=gx, gyro_z=gz, speed=v)

        rust, ours = [], []
        for _ in range(reps):
            rust.append(leanest._leanest.rust_update_ns(method, t, gx, gz, v, 3))
            ours.append(best_of(batch, 3) / n * 1e9)
        ratio = sorted(b / r for b, r in zip(ours, rust))

        def make():
            up = leanest.ImuRoll(method=method).update
            return lambda k: up(t[k], gx[k], gz[k], v[k])

        one = loop_best(make, n) / n * 1e9
        print(f"| {method}: Rust `update` alone (same build) | {np.median(rust):.0f} |")
        print(f"| {method}: `ImuRoll.update_batch` | {np.median(ours):.0f} "
              f"({np.median(ratio):.2f}x Rust; {ratio[0]:.2f}-{ratio[-1]:.2f}) |")
        print(f"| {method}: `ImuRoll.update`, Python loop | {one:.0f} |")
    try:
        import imufusion
    except ImportError:
        print("| imufusion | not installed (pip install imufusion) |")
        return
    gyro_deg = np.degrees(np.column_stack([gx, gy, gz]))
    acc_g = np.column_stack([ax, ay, az]) / 9.80665
    dt = 0.01

    def make():
        ahrs = imufusion.Ahrs()
        ahrs.set_sample_period(dt)
        up = ahrs.update_no_magnetometer
        return lambda k: up(gyro_deg[k], acc_g[k])

    fus = loop_best(make, n) / n * 1e9
    from importlib.metadata import version
    print(f"| `imufusion.Ahrs.update_no_magnetometer` ({version('imufusion')}, attitude only, "
          f"no roll out), Python loop | {fus:.0f} |")


def per_ride(cli):
    ride = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "rides" / "Edge810-Vector-2013-08-16-15-35-10.fit"
    if not ride.exists():
        print("\n## per ride: no shared ride file; skipped")
        return
    print(f"\n## per ride: estimate_gps on {ride.name} (best of 3)")
    py = best_of(lambda: leanest.estimate_gps(ride), 3)
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "e.parquet")
        c = best_of(lambda: subprocess.run([cli, "--quiet", "estimate", "gps", str(ride), "-o", out],
                                           check=True, capture_output=True), 3)
    print(f"| path | s |\n|---|---:|\n| `leanest.estimate_gps` (read + estimate + DataFrame) | {py:.2f} |")
    print(f"| CLI `leanest estimate gps -o e.parquet` | {c:.2f} |")


def spark_part(n_rides):
    try:
        from pyspark.sql import SparkSession

        # The workers must run the Python that has leanest installed.
        os.environ.setdefault("PYSPARK_PYTHON", sys.executable)
    except ImportError:
        print("\n## Spark: pyspark not installed; skipped")
        return
    import leanest.spark as ls

    with tempfile.TemporaryDirectory() as d:
        rides = Path(d) / "rides"
        rides.mkdir()
        for seed in range(1, n_rides + 1):
            run = leanest.simulate("motorcycle-slalom", seed=seed, rate=10.0)
            fixes = run.dropna(subset=["lat", "lon"])
            fixes[["t", "lat", "lon", "alt", "gnss_speed", "course"]].to_csv(
                rides / f"sim-{seed:03d}.csv", index=False, float_format="%.17g")
        print(f"\n## Spark: {n_rides} simulated slalom rides (76 s, 10 Hz GNSS), estimate_gps steady")
        start = time.perf_counter()
        for f in sorted(rides.iterdir()):
            leanest.estimate_gps(leanest.read_ride_bytes(f.name, f.read_bytes()), method="steady",
                                 vehicle="motorcycle")
        loop = time.perf_counter() - start
        print("| run | wall s | rides/min |\n|---|---:|---:|")
        print(f"| plain Python loop | {loop:.1f} | {60 * n_rides / loop:.0f} |")
        for master in ["local[1]", "local[2]"]:
            spark = (SparkSession.builder.master(master).appName("bench")
                     .config("spark.ui.enabled", "false").getOrCreate())
            start = time.perf_counter()
            s = ls.estimate_rides(spark, str(rides), out=os.path.join(d, master.replace("[", "").replace("]", "")), method="steady",
                                  vehicle="motorcycle").toPandas()
            wall = time.perf_counter() - start
            assert (s["status"] == "ok").all()
            print(f"| Spark {master} | {wall:.1f} | {60 * n_rides / wall:.0f} |")
            spark.stop()


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--rides", type=int, default=200)
    ap.add_argument("--cli", default=str(Path(__file__).resolve().parents[2] / "target" / "release" / "leanest"))
    ap.add_argument("--parts", default="sample,ride,spark", help="comma-separated parts to run")
    ap.add_argument("--reps", type=int, default=9, help="repetitions of the per-sample part")
    a = ap.parse_args()
    parts = a.parts.split(",")
    if "sample" in parts:
        per_sample(a.reps)
    if "ride" in parts:
        per_ride(a.cli)
    if "spark" in parts:
        spark_part(a.rides)
