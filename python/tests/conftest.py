"""Shared fixtures: the release CLI the bindings are compared with, the
shared real data, and simulated logs written by the CLI."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get("LEANEST_SHARED_DATA", REPO.parent / "shared" / "data"))


def _cli_path() -> Path:
    return Path(os.environ.get("LEANEST_CLI", REPO / "target" / "release" / "leanest"))


@pytest.fixture(scope="session")
def cli():
    """Run the release `leanest` binary; returns a function of its arguments."""
    exe = _cli_path()
    if not exe.exists():
        msg = f"no CLI at {exe}: cargo build --release -p leanest-cli (or set LEANEST_CLI)"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)

    def run(*args, check=True):
        p = subprocess.run([str(exe), "--quiet", *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"leanest {' '.join(map(str, args))} failed:\n{p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def shared():
    """../shared/data, or a skip saying it is absent."""
    if not SHARED.is_dir():
        pytest.skip(f"no shared data at {SHARED} (real recordings live beside the clone)")
    return SHARED


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("leanest")


@pytest.fixture(scope="session")
def moto_csv(cli, work):
    """A simulated motorcycle slalom (76 s, 100 Hz, GNSS at 10 Hz) as the CLI writes it."""
    p = work / "slalom.csv"
    cli("simulate", "motorcycle-slalom", "--seed", 3, "-o", p)
    return p


@pytest.fixture(scope="session")
def car_csv(cli, work):
    """A simulated drive over hills as the CLI writes it."""
    p = work / "hills.csv"
    cli("simulate", "car-hills", "--seed", 2, "-o", p)
    return p


def read_parquet(path):
    """A Parquet file as a DataFrame, with its footer's key-values as attrs."""
    import pyarrow.parquet as pq

    t = pq.read_table(path)
    df = t.to_pandas()
    df.attrs["metadata"] = {k.decode(): v.decode() for k, v in (t.schema.metadata or {}).items()}
    return df


def assert_same_bits(ours: pd.DataFrame, cli: pd.DataFrame, columns=None):
    """Every column equal bit for bit (NaN equal to NaN), in the same order."""
    cols = list(cli.columns) if columns is None else columns
    assert list(ours.columns) == cols if columns is None else True
    assert len(ours) == len(cli), f"{len(ours)} rows, the CLI wrote {len(cli)}"
    for c in cols:
        a = np.asarray(ours[c], dtype=np.float64)
        b = np.asarray(cli[c], dtype=np.float64)
        same = (a.view(np.uint64) == b.view(np.uint64)) | (np.isnan(a) & np.isnan(b))
        assert same.all(), (
            f"column {c}: {int((~same).sum())} values differ, first at row "
            f"{int(np.argmin(same))}: {a[~same][0]!r} vs the CLI's {b[~same][0]!r}"
        )


def same_metadata(ours: dict, cli: dict, ignore=("leanest.source",)):
    """The CLI footer's keys and values, except the input's name."""
    for k, v in cli.items():
        if k.startswith("leanest.") and k not in ignore:
            assert ours.get(k) == v, f"{k}: {ours.get(k)!r}, the CLI wrote {v!r}"
