"""Fleet batch on Apache Spark: every ride file of a folder (or a list of
paths) through one leanest estimator, one task per ride.

    >>> from pyspark.sql import SparkSession
    >>> import leanest.spark
    >>> spark = SparkSession.builder.master("local[2]").getOrCreate()
    >>> summary = leanest.spark.estimate_rides(spark, "rides/", kind="gps",
    ...                                        out="out/", vehicle="road-bike")
    >>> summary.filter("status = 'error'").show()

The files are read with Spark's ``binaryFile`` source and estimated inside
``mapInPandas`` (one ride per Arrow batch, one partition per ride). Each
task writes its ride's estimate with pyarrow to
``OUT/estimates/ride=RIDE/part-0.parquet`` (a Hive-partitioned dataset:
``spark.read.parquet("OUT/estimates")`` or ``pandas.read_parquet`` read it
with a ``ride`` column), whose footer holds the CLI's metadata (method,
parameters, SI units of every column). The driver writes the summary
table, one row per ride, to ``OUT/summary`` (Parquet) and returns it:
status (``ok``/``error``), error message, rows, duration, distance, OCP
coverage, wall time, and the 95th percentile and maximum of ``|roll|``.
A broken file gives an error row; it never fails the job.

Command line (also through ``spark-submit``)::

    python -m leanest.spark RIDES_DIR OUT_DIR [--master local[2]] [--kind gps]

On a cluster, install the wheel on every executor (``pip install
leanest-*.whl`` in the image, or ``spark-submit --archives`` of a packed
venv with ``PYSPARK_PYTHON`` pointing into it) and give ``OUT`` on a
filesystem every executor can write (HDFS, S3, a shared mount): the tasks
write through ``pyarrow.fs``.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
import time
from typing import Any, Dict, Iterator, List, Sequence, Union

import numpy as np
import pandas as pd

import leanest

__all__ = ["estimate_rides", "SUMMARY_COLUMNS", "main"]

#: Columns of the summary table, in order, with their Spark SQL types.
SUMMARY_COLUMNS = [
    ("ride", "string"),
    ("path", "string"),
    ("status", "string"),
    ("error", "string"),
    ("rows", "long"),
    ("duration_s", "double"),
    ("distance_m", "double"),
    ("ocp_coverage", "double"),
    ("wall_s", "double"),
    ("roll_abs_p95", "double"),
    ("roll_abs_max", "double"),
]

_SCHEMA = ", ".join(f"{n} {t}" for n, t in SUMMARY_COLUMNS)


def ride_id(path: str) -> str:
    """The partition value of a ride: its file name without the extension,
    with any character but letters, digits, ``.``, ``_`` and ``-`` as ``_``."""
    stem = os.path.basename(path.rstrip("/"))
    stem = stem.rsplit(".", 1)[0] if "." in stem else stem
    return re.sub(r"[^A-Za-z0-9._-]", "_", stem) or "ride"


def _local_name(path: str) -> str:
    return path[len("file:") :] if path.startswith("file:") else path


def _estimate_one(kind: str, path: str, content: bytes, options: Dict[str, Any]) -> pd.DataFrame:
    name = os.path.basename(_local_name(path))
    if kind == "gps":
        ride = leanest.read_ride_bytes(name, content)
        return leanest.estimate_gps(ride, **options)
    # The log readers take files: the bytes go to a temporary one.
    suffix = os.path.splitext(name)[1]
    with tempfile.NamedTemporaryFile(suffix=suffix) as f:
        f.write(content)
        f.flush()
        if kind == "imu":
            return leanest.estimate_imu(f.name, **options)
        if kind == "car":
            return leanest.estimate_car(f.name, **options)
    raise leanest.LeanestError(f"kind='{kind}': choose gps, imu or car")


def _write_partition(out: str, ride: str, est: pd.DataFrame) -> None:
    import pyarrow as pa
    import pyarrow.fs as pafs
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(est, preserve_index=False)
    meta = {k.encode(): str(v).encode() for k, v in est.attrs.get("metadata", {}).items()}
    table = table.replace_schema_metadata(meta)
    fs, root = pafs.FileSystem.from_uri(out if "://" in out else os.path.abspath(out))
    folder = f"{root.rstrip('/')}/estimates/ride={ride}"
    fs.create_dir(folder, recursive=True)
    pq.write_table(table, f"{folder}/part-0.parquet", filesystem=fs)


def _summary_row(ride: str, path: str, est: pd.DataFrame, wall: float) -> Dict[str, Any]:
    t = est["t"].to_numpy()
    roll = np.abs(est["roll"].to_numpy()) if "roll" in est else np.array([np.nan])
    finite = roll[np.isfinite(roll)]
    summary = est.attrs.get("summary", {})
    if "s" in est:
        distance = float(np.nanmax(est["s"].to_numpy()) - np.nanmin(est["s"].to_numpy()))
    else:
        distance = float("nan")
    return {
        "ride": ride,
        "path": path,
        "status": "ok",
        "error": None,
        "rows": int(len(est)),
        "duration_s": float(t[-1] - t[0]) if len(t) else 0.0,
        "distance_m": distance,
        "ocp_coverage": float(summary.get("ocp_coverage", float("nan"))),
        "wall_s": wall,
        "roll_abs_p95": float(np.percentile(finite, 95)) if finite.size else float("nan"),
        "roll_abs_max": float(finite.max()) if finite.size else float("nan"),
    }


def _error_row(ride: str, path: str, message: str, wall: float) -> Dict[str, Any]:
    nan = float("nan")
    return {
        "ride": ride,
        "path": path,
        "status": "error",
        "error": message,
        "rows": 0,
        "duration_s": nan,
        "distance_m": nan,
        "ocp_coverage": nan,
        "wall_s": wall,
        "roll_abs_p95": nan,
        "roll_abs_max": nan,
    }


def process_batch(
    batches: Iterator[pd.DataFrame], kind: str, out: str, options: Dict[str, Any]
) -> Iterator[pd.DataFrame]:
    """The task body: each row of each batch (``path``, ``content``) is one
    ride; its estimate goes to ``out``, its summary row is yielded. Any
    exception becomes an error row (the job never fails on one file)."""
    for batch in batches:
        rows = []
        for path, content in zip(batch["path"], batch["content"]):
            ride = ride_id(_local_name(path))
            start = time.perf_counter()
            try:
                est = _estimate_one(kind, path, bytes(content), options)
                _write_partition(out, ride, est)
                rows.append(_summary_row(ride, path, est, time.perf_counter() - start))
            except Exception as e:  # noqa: BLE001 - a broken ride is a row, not a failed job
                msg = str(e) if isinstance(e, leanest.LeanestError) else f"{type(e).__name__}: {e}"
                rows.append(_error_row(ride, path, msg, time.perf_counter() - start))
        yield pd.DataFrame(rows, columns=[c for c, _ in SUMMARY_COLUMNS])


def estimate_rides(
    spark: Any,
    paths: Union[str, Sequence[str]],
    kind: str = "gps",
    out: str = "leanest-out",
    **options: Any,
):
    """Estimate every ride of ``paths`` (a folder, a glob, or a list of
    them) on ``spark`` with ``leanest.estimate_gps`` (``kind="gps"``),
    ``estimate_imu`` or ``estimate_car``, passing ``options`` on (e.g.
    ``vehicle="road-bike"``, ``method="steady"``). Returns the summary as a
    Spark DataFrame (also written to ``OUT/summary``); the estimates are in
    ``OUT/estimates``, partitioned by ``ride``."""
    if kind not in ("gps", "imu", "car"):
        raise leanest.LeanestError(f"kind='{kind}': choose gps, imu or car")
    if any(c in out for c in "[]*?{}"):
        # Hadoop paths glob: the summary could not be read back.
        raise leanest.LeanestError(f"out='{out}': a glob character ([]*?{{}}) in the output path")
    files = spark.read.format("binaryFile").load(list(paths) if not isinstance(paths, str) else paths)
    listed = [r.path for r in files.select("path").collect()]
    # A log's metadata sidecar (``X.csv.json`` beside ``X.csv``, written by
    # the CLI) describes a ride, it is not one.
    present = set(listed)
    sidecars = [p for p in listed if p.endswith(".json") and p[: -len(".json")] in present]
    if sidecars:
        files = files.filter(~files.path.isin(sidecars))
        listed = [p for p in listed if p not in set(sidecars)]
    if not listed:
        raise leanest.LeanestError(f"no files under {paths}")
    ids: Dict[str, str] = {}
    for p in listed:
        r = ride_id(_local_name(p))
        if r in ids:
            raise leanest.LeanestError(
                f"two rides named '{r}' ({ids[r]} and {p}): rename one, the name is the partition"
            )
        ids[r] = p
    # One ride per Arrow batch and one partition per ride: a task per ride.
    spark.conf.set("spark.sql.execution.arrow.maxRecordsPerBatch", "1")
    files = files.select("path", "content").repartitionByRange(len(listed), "path")
    out_abs = out if "://" in out else os.path.abspath(out)
    summary = files.mapInPandas(
        lambda it: process_batch(it, kind, out_abs, options), schema=_SCHEMA
    )
    summary_path = f"{out_abs.rstrip('/')}/summary"
    summary.write.mode("overwrite").parquet(summary_path)
    return spark.read.parquet(summary_path)


def main(argv: List[str] = None) -> int:
    """``python -m leanest.spark RIDES_DIR OUT_DIR [--master local[2]]``."""
    ap = argparse.ArgumentParser(prog="python -m leanest.spark", description=__doc__.split("\n\n")[0])
    ap.add_argument("rides", help="folder (or glob) of ride files")
    ap.add_argument("out", help="output folder: estimates/ (by ride) and summary/")
    ap.add_argument("--master", default=None, help="Spark master, e.g. local[2] (default: spark-submit's)")
    ap.add_argument("--kind", default="gps", choices=["gps", "imu", "car"])
    ap.add_argument("--method", default=None)
    ap.add_argument("--vehicle", default=None)
    args = ap.parse_args(argv)
    from pyspark.sql import SparkSession

    # A local master's workers run this interpreter, which has leanest.
    if (args.master or "").startswith("local"):
        os.environ.setdefault("PYSPARK_PYTHON", sys.executable)
    builder = SparkSession.builder.appName("leanest")
    if args.master:
        builder = builder.master(args.master)
    spark = builder.getOrCreate()
    options = {k: v for k, v in (("method", args.method), ("vehicle", args.vehicle)) if v}
    start = time.perf_counter()
    summary = estimate_rides(spark, args.rides, kind=args.kind, out=args.out, **options).toPandas()
    wall = time.perf_counter() - start
    ok = int((summary["status"] == "ok").sum())
    print(summary.to_string(index=False))
    print(
        f"{ok} of {len(summary)} rides estimated in {wall:.1f} s "
        f"({60 * len(summary) / wall:.0f} rides/min); estimates in {args.out}/estimates"
    )
    spark.stop()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
