"""Type stubs of the leanest package."""

import os
from typing import Any, Dict, Mapping, Optional, Tuple, Union

import pandas as pd

from ._leanest import CarObserver as CarObserver
from ._leanest import ImuRoll as ImuRoll
from ._leanest import LeanestError as LeanestError
from ._leanest import Ride as Ride
from ._leanest import RollEstimate as RollEstimate
from ._leanest import __version__ as __version__

_Path = Union[str, "os.PathLike[str]"]
_Mapping = Union[None, _Path, Mapping[str, str]]

def read_log(path: _Path, preset: Optional[str] = None, mapping: _Mapping = None, mount: Optional[str] = None) -> pd.DataFrame: ...
def read_ride(path: _Path) -> Ride: ...
def read_ride_bytes(name: str, data: bytes) -> Ride: ...
def estimate_imu(
    data: Any,
    *,
    method: str = "blend",
    fc: float = 0.15,
    warping: Optional[_Path] = None,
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
    mapping: _Mapping = None,
) -> pd.DataFrame: ...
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
    params: Optional[_Path] = None,
    course_fit: Optional[_Path] = None,
) -> pd.DataFrame: ...
def estimate_car(
    data: Any,
    *,
    method: str = "levant",
    vehicle: Optional[str] = None,
    preset: Optional[str] = None,
    mount: Optional[str] = None,
    roll_gradient: Union[None, float, str] = None,
    fit_roll_gradient: bool = False,
) -> pd.DataFrame: ...
def simulate(scenario: str, seed: int = 1, rate: float = 100.0, params: Union[None, str, Mapping[str, Any]] = None) -> pd.DataFrame: ...
def scenarios() -> Dict[str, str]: ...
def evaluate(est: Any, truth: Any, warmup: float = 0.0) -> Dict[str, Any]: ...
