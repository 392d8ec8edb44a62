"""leanest: vehicle lean and road tilt from cheap sensors.

The Python face of the ``leanest`` Rust crates: the same estimators as the
``leanest`` command line, bit for bit, on the same samples.

Streaming (state kept between calls, numpy in and out)::

    >>> import numpy as np, leanest
    >>> est = leanest.ImuRoll(method="blend")
    >>> t = np.arange(0, 20, 0.01)
    >>> out = est.update_batch(t, gyro_x=np.zeros_like(t), gyro_z=np.zeros_like(t),
    ...                        speed=np.full_like(t, 10.0))
    >>> float(abs(out["roll"][-1])) < 1e-9
    True

Batch (pandas DataFrames in the canonical columns, or any file the CLI
reads; ``.attrs`` hold the method, its parameters and the units)::

    >>> run = leanest.simulate("motorcycle-country", seed=1)
    >>> est = leanest.estimate_imu(run)
    >>> est.attrs["method"], est.attrs["units"]["roll"]
    ('blend', 'rad')

Errors are :class:`LeanestError` (a ``ValueError``) with the CLI's message.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np
import pandas as pd

from . import _leanest as _rs
from ._leanest import CarObserver, ImuRoll, LeanestError, Ride, RollEstimate, __version__

__all__ = [
    "LeanestError",
    "ImuRoll",
    "CarObserver",
    "Ride",
    "estimate_imu",
    "estimate_gps",
    "estimate_car",
    "read_log",
    "read_ride",
    "read_ride_bytes",
    "simulate",
    "scenarios",
    "evaluate",
    "__version__",
]

PathLike = Union[str, "os.PathLike[str]"]


def _is_path(x: Any) -> bool:
    return isinstance(x, (str, os.PathLike))


def _without_na(name: str, values: Any) -> Any:
    """A pandas column of a nullable or pyarrow-backed numeric dtype
    (``Float64``, ``Int64``, ``boolean``, ``float64[pyarrow]``...) as
    float64, or a LeanestError naming the first row with a missing value.

    NA is refused rather than read as NaN (no sample): pandas keeps NA and
    NaN apart, and which one a column means is the caller's to say. Other
    values pass unchanged."""
    dtype = getattr(values, "dtype", None)
    if not isinstance(values, pd.Series) or not isinstance(dtype, pd.api.extensions.ExtensionDtype):
        return values
    if dtype.kind not in "iufb":
        return values
    na = values.isna().to_numpy()
    if na.any():
        row = int(np.argmax(na)) + 1
        raise LeanestError(
            f"column '{name}', row {row}: missing value (pandas NA) in a {dtype} column; "
            f"give NaN for no sample (.astype('float64') turns NA into NaN) or drop the row"
        )
    return values.to_numpy(dtype=np.float64)


def _columns(data: Any) -> Dict[str, np.ndarray]:
    """The columns of a pandas or polars DataFrame, a pyarrow Table or a
    dict of arrays, as float64 numpy arrays (a wrong dtype is a
    LeanestError naming the column)."""
    if isinstance(data, pd.DataFrame):
        items = [(str(k), data[k]) for k in data.columns]
    elif isinstance(data, Mapping):
        items = [(str(k), v) for k, v in data.items()]
    elif hasattr(data, "column_names") and hasattr(data, "column"):  # pyarrow.Table
        items = [(n, data.column(n).to_numpy()) for n in data.column_names]
    elif hasattr(data, "to_pandas") and hasattr(data, "columns"):  # polars.DataFrame
        return _columns(data.to_pandas())
    else:
        raise LeanestError(
            f"expected a pandas DataFrame, pyarrow Table, polars DataFrame, dict of arrays "
            f"or a path, got {type(data).__name__}"
        )
    out = {}
    for name, values in items:
        values = _without_na(name, values)
        arr = np.asarray(values)
        if arr.dtype.kind in "iuf":
            arr = np.ascontiguousarray(arr, dtype=np.float64)
        elif arr.dtype.kind == "b":
            arr = arr.astype(np.float64)
        else:
            raise LeanestError(
                f"column '{name}': {arr.dtype} values, expected numbers in SI units "
                f"(convert the column to float64)"
            )
        if arr.ndim != 1:
            raise LeanestError(f"column '{name}': {arr.ndim}-D, expected one value per row")
        out[name] = arr
    return out


def _frame(result: Tuple[list, list, dict]) -> pd.DataFrame:
    names, arrays, attrs = result
    df = pd.DataFrame(dict(zip(names, arrays)), copy=False)
    summary = attrs.pop("summary_json", None)
    if summary:
        attrs["summary"] = json.loads(summary)
    df.attrs.update(attrs)
    return df


def read_log(
    path: PathLike,
    preset: Optional[str] = None,
    mapping: Union[None, PathLike, Mapping[str, str]] = None,
    mount: Optional[str] = None,
) -> pd.DataFrame:
    """A log file as a DataFrame in the canonical columns (SI units).

    ``path`` is a canonical CSV or Parquet log, or with ``preset`` a foreign
    export (``"sensorlog"``, ``"phyphox"``, ``"racechrono"``, ``"comma2k19"``).
    ``mapping`` maps columns as the CLI's ``--mapping FILE.toml`` (a path) or
    ``--map COL=SRC:UNIT`` (a dict ``{"gyro_x": "gx:deg/s"}``). ``mount`` gives
    the phone's axes with a preset (``"-y,-x,-z"``; default: estimated).

    Example::

        >>> log = leanest.read_log("ride.csv", mapping={"gyro_x": "gx:deg/s"})
    """
    return _frame(_rs.read_log(os.fspath(path), preset, mapping, mount))


def read_ride(path: PathLike) -> Ride:
    """A ride file (FIT, GPX, TCX, canonical CSV with lat/lon, SA, VBO),
    cleaned as the CLI cleans it; ``ride.repairs`` says what was repaired
    and ``ride.to_pandas()`` gives the fixes.

    Example::

        >>> ride = leanest.read_ride("morning.fit")
        >>> df = ride.to_pandas()          # t, lat, lon, alt, speed, ...
    """
    return _rs.read_ride(os.fspath(path))


def read_ride_bytes(name: str, data: bytes) -> Ride:
    """A ride file held in memory (e.g. from Spark's ``binaryFile``); ``name``
    names it in errors and its extension decides the format when the bytes
    do not."""
    return _rs.read_ride_bytes(name, data)


def estimate_imu(
    data: Any,
    *,
    method: str = "blend",
    fc: float = 0.15,
    warping: Optional[PathLike] = None,
    tyre_radius: Optional[float] = None,
    cog_height: Optional[float] = None,
    calibration: Union[None, str, Tuple[float, float]] = None,
    lean_lead: Union[str, float] = "auto",
    gyro_delay: float = 0.0,
    grade_time: float = 10.0,
    ratio_share_std: float = 0.0,
    roll_share_std: float = 0.0,
    preset: Optional[str] = None,
    mount: Optional[str] = None,
    mapping: Union[None, PathLike, Mapping[str, str]] = None,
) -> pd.DataFrame:
    """Two-wheeler roll over a whole log, as ``leanest estimate imu``.

    ``data`` is a DataFrame (pandas, polars, or a pyarrow Table) in the
    canonical columns (``t``, ``gyro_x``, ``gyro_z``, ``speed``, ... in SI
    units), or a path to any log the CLI reads (``preset=``/``mapping=`` as
    in :func:`read_log`). Methods: ``speed``, ``gyro``, ``blend`` (default),
    and the baselines ``naive``, ``inclinometer``, ``madgwick``, ``mahony``,
    ``fusion``. ``calibration``: ``None`` finds it (standstills, else the
    opening straight, else learnt on-line), ``"none"``, ``"START:END"`` or
    ``(start, end)`` in log seconds. ``grade_time``: the blend's pitch term's
    time constant in seconds (as ``estimate imu --grade-time``; 0 turns it
    off); its accelerometer offset is measured on the calibration window,
    so it is off where there is none. (:class:`ImuRoll`, a stream, keeps it
    off.) ``ratio_share_std``: the prior sigma of the blend's gyro-ratio
    cross-axis shares, learnt from the ride (as ``estimate imu
    --ratio-share-std``; 0, the default: not learnt; 0.03 turns it on).
    ``roll_share_std``: the prior sigma of the roll gyro's share of the
    pitch rate, learnt from the ride (as ``estimate imu --roll-share-std``;
    0, the default: not learnt).

    Returns the columns ``t, roll, roll_hf, roll_lf, roll_lf_speed,
    roll_lf_gyro, gyro_x_bias, gyro_z_bias, roll_std, valid, saturated,
    lean_lead``; ``.attrs`` has ``method``, ``params``, ``units``,
    ``metadata`` (the CLI's Parquet footer) and the run's counts.

    Example::

        >>> run = leanest.simulate("motorcycle-country", seed=1)
        >>> est = leanest.estimate_imu(run, method="speed", fc=0.2)
        >>> m = leanest.evaluate(est, run, warmup=10)
    """
    cols, path = (None, os.fspath(data)) if _is_path(data) else (_columns(data), None)
    return _frame(
        _rs.estimate_imu(
            cols,
            path,
            method=method,
            fc=fc,
            warping=None if warping is None else os.fspath(warping),
            tyre_radius=tyre_radius,
            cog_height=cog_height,
            calibration=calibration,
            lean_lead=lean_lead,
            gyro_delay=gyro_delay,
            grade_time=grade_time,
            ratio_share_std=ratio_share_std,
            roll_share_std=roll_share_std,
            preset=preset,
            mount=mount,
            mapping=mapping,
        )
    )


def estimate_gps(
    ride: Any,
    *,
    method: str = "ocp",
    vehicle: str = "road-bike",
    mesh: float = 0.5,
    tyre_radius: Optional[float] = None,
    hang_off: Optional[float] = None,
    cog_height: Optional[float] = None,
    lean_lead: Optional[float] = None,
    lean_smoothing: Optional[float] = None,
    params: Optional[PathLike] = None,
    course_fit: Optional[PathLike] = None,
) -> pd.DataFrame:
    """Roll and road-plane accelerations from GPS alone, as ``leanest
    estimate gps`` (Zignoli 2025: clothoid fit, bike-rider optimal control).

    ``ride`` is a :class:`Ride`, a path to a ride file, or a DataFrame with
    ``t``, ``lat``, ``lon`` (and optionally ``alt``, ``speed``, ``course``).
    ``method``: ``"ocp"`` (the tracker) or ``"steady"`` (``atan(v^2 k / g)``).
    ``vehicle``: a preset (``road-bike``, ``mtb``, ``city-bike``,
    ``motorcycle``, ``motorcycle-track``) or a TOML file; the keyword
    overrides are the CLI's flags of the same names.

    Returns ``t, t_log, lat, lon, s, speed, curvature, roll, roll_steady,
    acc_long, acc_lat, slope, source`` (and ``roll_ref`` when the file logs
    a lean); ``.attrs["summary"]`` is the run's account (``ocp_coverage``,
    ``moving_distance``, ...).

    Example::

        >>> est = leanest.estimate_gps("morning.fit", vehicle="road-bike")
        >>> est.plot(x="s", y="roll")
    """
    if _is_path(ride):
        ride = read_ride(ride)
    elif not isinstance(ride, Ride):
        ride = Ride.from_columns(_columns(ride))
    return _frame(
        _rs.estimate_gps(
            ride,
            method=method,
            vehicle=vehicle,
            mesh=mesh,
            tyre_radius=tyre_radius,
            hang_off=hang_off,
            cog_height=cog_height,
            lean_lead=lean_lead,
            lean_smoothing=lean_smoothing,
            params=None if params is None else os.fspath(params),
            course_fit=None if course_fit is None else os.fspath(course_fit),
        )
    )


def estimate_car(
    data: Any,
    *,
    method: str = "levant",
    vehicle: Optional[str] = None,
    preset: Optional[str] = None,
    mount: Optional[str] = None,
    roll_gradient: Union[None, float, str] = None,
    fit_roll_gradient: bool = False,
) -> pd.DataFrame:
    """Car road slope and bank by sliding-mode observers, as ``leanest
    estimate car`` (Jaballah et al. 2009).

    ``data``: a DataFrame with ``t``, ``wheel_speed_fl/fr/rl/rr`` (rad/s),
    ``drive_torque`` (N m; substituted from ``acc_x`` when missing),
    ``acc_x``, ``acc_y``, ``gyro_x``, ``gyro_z``, or a path (``preset=
    "comma2k19"`` for a comma2k19 segment folder). ``method``: ``smo``,
    ``super-twisting``, ``levant`` (default), ``accel``, ``kalman``.
    ``vehicle``: ``bmw-320i`` (default; ``ford-escort`` with comma2k19),
    ``ford-escort``, ``vw-vanagon`` or a TOML file. ``roll_gradient``:
    fix the body's steady roll gradient the bank estimator assumes, deg/g
    (2-12), or ``"vehicle"`` for the vehicle's own springs
    (``--roll-gradient``); ``fit_roll_gradient=True`` learns it from the
    drive (``--fit-roll-gradient``, experimental). Neither: the
    population-typical prior.

    Returns ``t, slope, bank, roll, speed, accel, fx, valid``.

    Example::

        >>> drive = leanest.simulate("car-hills", seed=1)
        >>> est = leanest.estimate_car(drive, method="super-twisting")
    """
    cols, path = (None, os.fspath(data)) if _is_path(data) else (_columns(data), None)
    return _frame(
        _rs.estimate_car(
            cols, path, method=method, vehicle=vehicle, preset=preset, mount=mount,
            roll_gradient=roll_gradient, fit_roll_gradient=fit_roll_gradient,
        )
    )


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise LeanestError(f"simulate: cannot write {v!r} as a parameter value")


def _overrides_toml(overrides: Mapping[str, Any]) -> str:
    tables: Dict[str, list] = {}
    for key, value in overrides.items():
        table, _, name = key.rpartition(".")
        tables.setdefault(table, []).append(f"{name} = {_toml_value(value)}")
    text = "\n".join(tables.pop("", []))
    for table, lines in tables.items():
        text += f"\n[{table}]\n" + "\n".join(lines) + "\n"
    return text


def simulate(
    scenario: str,
    seed: int = 1,
    rate: float = 100.0,
    params: Union[None, str, Mapping[str, Any]] = None,
) -> pd.DataFrame:
    """A simulated ride or drive with its ground truth, as ``leanest
    simulate``: the sensors (SI units, NaN between GNSS fixes) and the truth
    they came from (``*_ref`` columns).

    ``scenario``: see :func:`scenarios`. ``params`` overrides parameters as
    the CLI's ``--params FILE``: TOML text, or a dict of dotted keys
    (``{"sensors.gyro_noise": 0.01}``; the keys of ``leanest simulate
    SCENARIO --print-params``).

    Example::

        >>> run = leanest.simulate("motorcycle-country", seed=3)
        >>> run[["t", "gyro_x", "speed", "roll_ref"]].head()
    """
    if isinstance(params, Mapping):
        params = _overrides_toml(params)
    return _frame(_rs.simulate(scenario, seed, rate, params))


def scenarios() -> Dict[str, str]:
    """Every scenario :func:`simulate` knows, with a line on each."""
    return dict(_rs.scenarios())


def evaluate(est: Any, truth: Any, warmup: float = 0.0) -> Dict[str, Any]:
    """Score estimates against the truth, as ``leanest evaluate --json``:
    RMSE, peak (max abs error), ESR (var(error)/var(truth)) and mean (bias)
    for every estimated column that has a ``*_ref`` in ``truth``.

    Example::

        >>> run = leanest.simulate("motorcycle-country", seed=1)
        >>> leanest.evaluate(leanest.estimate_imu(run), run, warmup=10)
    """
    def name(df: Any, default: str) -> str:
        # A log read from a file is named by it, as in the CLI's report.
        return str(getattr(df, "attrs", {}).get("source") or default)

    e = _columns(est)
    tr = _columns(truth)
    return json.loads(_rs.evaluate(e, tr, warmup, name(est, "estimates"), name(truth, "truth")))
