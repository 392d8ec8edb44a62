"""Type stubs of the Rust extension module (leanest._leanest)."""

from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]
_Frame = Tuple[List[str], List[_F64], Dict[str, Any]]

__version__: str

class LeanestError(ValueError):
    """Bad input or options, with the message the CLI prints."""

class RollEstimate:
    """One estimate of ImuRoll.update (SI units: s, rad, rad/s)."""

    t: float
    roll: float
    roll_hf: float
    roll_lf: float
    roll_lf_speed: float
    roll_lf_gyro: float
    gyro_x_bias: float
    gyro_z_bias: float
    roll_std: float
    valid: bool
    saturated: bool
    lean_lead: float

class ImuRoll:
    """Streaming two-wheeler roll; bit-identical to `leanest estimate imu
    --calibration none` on the same samples."""

    columns: List[str]
    method: str
    def __init__(
        self,
        method: str = "blend",
        fc: float = 0.15,
        warping: Optional[str] = None,
        tyre_radius: Optional[float] = None,
        cog_height: Optional[float] = None,
        lean_lead: Union[str, float, None] = None,
        gyro_delay: float = 0.0,
        calibration: Union[str, Mapping[str, float], None] = None,
    ) -> None: ...
    def update(
        self,
        t: float,
        gyro_x: Optional[float] = None,
        gyro_z: Optional[float] = None,
        speed: Optional[float] = None,
        gyro_y: Optional[float] = None,
        gyro_y45: Optional[float] = None,
        gyro_z45: Optional[float] = None,
        acc_x: Optional[float] = None,
        acc_y: Optional[float] = None,
        acc_z: Optional[float] = None,
    ) -> Optional[RollEstimate]: ...
    def update_batch(
        self,
        t: _F64,
        gyro_x: Optional[_F64] = None,
        gyro_z: Optional[_F64] = None,
        speed: Optional[_F64] = None,
        gyro_y: Optional[_F64] = None,
        gyro_y45: Optional[_F64] = None,
        gyro_z45: Optional[_F64] = None,
        acc_x: Optional[_F64] = None,
        acc_y: Optional[_F64] = None,
        acc_z: Optional[_F64] = None,
    ) -> Dict[str, _F64]: ...

class CarObserver:
    """Streaming car slope and bank; bit-identical to `leanest estimate car`
    on a log with drive_torque."""

    columns: List[str]
    method: str
    def __init__(
        self, method: str = "levant", vehicle: str = "bmw-320i", cal_time: Optional[float] = None
    ) -> None: ...
    def update(
        self,
        t: float,
        wheel_speed_fl: float,
        wheel_speed_fr: float,
        wheel_speed_rl: float,
        wheel_speed_rr: float,
        drive_torque: float,
        acc_x: float,
        acc_y: float,
        gyro_x: float,
        gyro_z: float,
    ) -> Tuple[float, float, float, float, float, float, bool]: ...
    def update_batch(
        self,
        t: _F64,
        wheel_speed_fl: _F64,
        wheel_speed_fr: _F64,
        wheel_speed_rl: _F64,
        wheel_speed_rr: _F64,
        drive_torque: _F64,
        acc_x: _F64,
        acc_y: _F64,
        gyro_x: _F64,
        gyro_z: _F64,
    ) -> Dict[str, _F64]: ...

class Ride:
    """A ride: its cleaned fixes and the repairs made while reading it."""

    source: str
    time_origin: float
    repairs: List[str]
    @staticmethod
    def from_columns(columns: Mapping[str, _F64], source: str = "DataFrame") -> "Ride": ...
    def to_pandas(self) -> Any: ...
    def columns(self) -> _Frame: ...
    def __len__(self) -> int: ...

def read_ride(path: str) -> Ride: ...
def read_ride_bytes(name: str, data: bytes) -> Ride: ...
def estimate_imu(columns: Optional[Mapping[str, _F64]] = None, path: Optional[str] = None, **kw: Any) -> _Frame: ...
def estimate_car(columns: Optional[Mapping[str, _F64]] = None, path: Optional[str] = None, **kw: Any) -> _Frame: ...
def estimate_gps(ride: Ride, **kw: Any) -> _Frame: ...
def read_log(path: str, preset: Optional[str] = None, mapping: Any = None, mount: Optional[str] = None) -> _Frame: ...
def simulate(scenario: str, seed: int = 1, rate: float = 100.0, params: Optional[str] = None) -> _Frame: ...
def scenarios() -> List[Tuple[str, str]]: ...
def evaluate(
    est: Mapping[str, _F64], truth: Mapping[str, _F64], warmup: float = 0.0,
    est_name: str = "estimates", truth_name: str = "truth",
) -> str: ...
def rust_update_ns(method: str, t: _F64, gyro_x: _F64, gyro_z: _F64, speed: _F64, rounds: int = 5) -> float: ...
