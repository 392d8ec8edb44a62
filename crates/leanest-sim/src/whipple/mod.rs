//! Whipple-Carvallo benchmark bicycle: the linearised balance and steer
//! dynamics of Meijaard, Papadopoulos, Ruina & Schwab (2007), "Linearized
//! dynamics equations for the balance and steer of a bicycle: a benchmark
//! and review", Proc. R. Soc. A 463:1955-1982.
//!
//! # The model
//!
//! Four rigid bodies, a rear body B (frame and a rigidly attached rider), a
//! front frame H (fork and handlebar), and two knife-edge wheels R and F that
//! roll without slipping on flat ground, joined by the rear hub, the steer
//! axis and the front hub. Of the many coordinates, only two matter for
//! balance once the bicycle runs straight at constant speed `v`: the roll of
//! the rear frame `phi` (positive: leaning right) and the steer angle
//! `delta` about the steer axis (positive: steering right). Linearising the
//! exact nonlinear equations about upright, straight running gives
//!
//! ```text
//! M q'' + v C1 q' + (g K0 + v^2 K2) q = f,     q = [phi, delta],  f = [T_phi, T_delta]
//! ```
//!
//! `M` is the mass matrix; `K0` the gravity stiffness (a bicycle at rest is an
//! inverted pendulum, and the steer falls towards the lean through the trail
//! and the front assembly's mass ahead of the steer axis); `K2` the
//! centrifugal stiffness of steering into a curve; and `C1` the speed-borne
//! damping, from the gyroscopic torque of the spinning wheels and from the
//! yaw rate the steer creates. All four follow from the 25 parameters of
//! [`BenchmarkParams`] by the closed-form expressions of the paper's
//! Appendix A ([`AppendixA`], [`LinearModel::from_params`]).
//!
//! # Self-stability
//!
//! Seeking `q = q0 exp(s t)` gives `det(M s^2 + v C1 s + g K0 + v^2 K2) = 0`,
//! a quartic in `s` ([`LinearModel::eigenvalues`]). At rest the bicycle
//! falls over (two positive roots). With speed, the two unstable roots merge
//! into an oscillation, the **weave**, whose growth turns to decay at the
//! weave speed (4.29 m/s for the benchmark); the slow **capsize** root turns
//! positive at the capsize speed (6.02 m/s), where the bicycle starts to fall
//! over too slowly for a rider to notice; the **castering** root stays
//! strongly negative. Between the two speeds the riderless bicycle balances
//! itself ([`LinearModel::self_stable_range`], [`modes`](LinearModel::modes)).
//!
//! # Use
//!
//! ```
//! use leanest_sim::whipple::{BenchmarkParams, LinearModel};
//! let model = LinearModel::from_params(&BenchmarkParams::default()).unwrap();
//! let (weave, capsize) = model.self_stable_range().unwrap();
//! assert!((weave - 4.29238253634111).abs() < 1e-10);
//! assert!((capsize - 6.02426201538837).abs() < 1e-10);
//! ```
//!
//! A TOML file can override any subset of the parameters by their paper
//! symbols ([`BenchmarkParams::from_toml_str`]), e.g. `mB = 100.0`.

mod eigen;
mod error;
mod matrices;
mod modes;
mod params;
mod table;

pub use error::WhippleError;
pub use matrices::{AppendixA, LinearModel};
pub use modes::{Modes, Weave, SPEED_SEARCH_MAX};
pub use params::BenchmarkParams;
pub use table::{eigen_table, EigenRow};

/// Complex number type of the eigenvalues (`num_complex::Complex`, as
/// re-exported by nalgebra).
pub use nalgebra::Complex;
