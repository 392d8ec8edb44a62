//! The bike-rider optimal-control tracker (Zignoli 2025, docs/methods.md
//! section 2).
//!
//! A point-mass inverted pendulum tracks the fitted path's curvature k(s)
//! and the GPS speed v*(s) over arc length; its roll and road-plane
//! accelerations are the estimates. The problem is transcribed on a uniform
//! arc-length mesh (0.5 m by default) by RK4 multiple shooting
//! ([`integrate`]), the cost is a sum of squares ([`cost`]), and a
//! Gauss-Newton method whose step is a backward Riccati recursion over the
//! block-tridiagonal KKT system ([`riccati`], [`solver`]) solves a ride
//! warm-started from the steady state, at the no-pedalling cap directly or,
//! where that stalls, by a continuation over it ([`continuation`]), in
//! overlapping windows of about 1 km
//! ([`window`]) so that the iterations, and the time per km, do not grow
//! with the ride's length.
//!
//! ```no_run
//! use leanest_track::ocp::{solve, Params, Track};
//! let track = Track::sample(1000.0, 0.5, |s| (if s > 300.0 { 0.02 } else { 0.0 }, 0.0, 10.0))?;
//! let sol = solve(&track, &Params::default(), &mut |_, _| {})?;
//! println!("peak roll {:.1} deg", sol.roll.iter().fold(0.0f64, |a, r| a.max(r.abs())).to_degrees());
//! # Ok::<(), leanest_track::ocp::OcpError>(())
//! ```

pub mod compare;
pub mod continuation;
pub mod cost;
pub mod dump;
pub mod integrate;
pub mod model;
pub mod params;
pub mod pipeline;
pub mod problem;
pub mod riccati;
pub mod rider;
pub mod segments;
pub mod solution;
pub mod solver;
pub mod summary;
pub mod window;

pub use params::{Params, SolverSettings, Weights, MAX_LEAN_LEAD, MAX_LEAN_SMOOTHING};
pub use problem::Track;
pub use rider::rider_lean;
pub use solution::{Convergence, Solution};
pub use solver::solve;

/// Why the tracker could not give a converged answer.
#[derive(Debug, thiserror::Error)]
pub enum OcpError {
    /// A parameter is unusable or the parameter file is not valid.
    #[error("OCP parameters: {0}")]
    Params(String),
    /// The reference track is unusable.
    #[error("OCP track: {0}")]
    Track(String),
    /// The iteration stopped making progress (line search or factorisation).
    #[error("OCP solver diverged: {0}")]
    Diverged(String),
    /// The iteration limit was reached; the last iterate is attached so a
    /// caller may still use it, flagged.
    #[error(
        "OCP not converged after {} iterations (predicted decrease {:.3e}, KKT residual {:.3e})",
        .0.convergence.iterations, .0.convergence.predicted_decrease, .0.convergence.kkt_residual
    )]
    NotConverged(Box<Solution>),
}
