//! A car on roads with slope and bank: longitudinal dynamics with four
//! rotating wheels and magic-formula tyres, body roll on the suspension,
//! a driver following a speed plan, and ESC-grade virtual sensors (wheel
//! speeds, drive torque, longitudinal and lateral accelerometers, roll- and
//! yaw-rate gyros). Deterministic from a seed.
//!
//! * [`params`]: presets (CommonRoad BMW 320i, Ford Escort, VW Vanagon).
//! * [`tyre`], [`dynamics`]: the physics; [`driver`]: the speed plan.
//! * [`sensors`]: error models; [`faults`]: scheduled dropouts, wheel
//!   lock and spin; [`scenario`]: `car-hills`, `car-banked`,
//!   `car-mixed`; [`ride`]: the simulation loop into a [`crate::ride::SimulatedRide`].

pub mod body;
pub mod config;
pub mod driver;
pub mod dynamics;
pub mod error;
pub mod faults;
pub mod lateral;
pub mod params;
pub mod ride;
pub mod scenario;
pub mod sensors;
pub mod tyre;

pub use config::{vehicle_from, CarConfig};
pub use error::CarConfigError;
pub use faults::{CarFaults, TorqueEvent, WheelDropout};
pub use params::{CarParams, DrivenAxle, TyreParams};
pub use ride::{config_for, simulate, simulate_course, simulate_named, CarSimError};
pub use scenario::{find, CarScenario, CAR_SCENARIOS};
pub use sensors::{CarSensorConfig, ChannelConfig};
