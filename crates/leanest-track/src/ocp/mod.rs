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
//! where that stalls, by a continuation over it ([`continuation`]), from
//! the steady start and a cap-free one, the cheaper kept (`ocp/starts.rs`), in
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

pub mod balance;
pub mod compare;
pub mod continuation;
pub mod cost;
pub mod departure;
pub mod dump;
mod fix_fit;
mod homotopy;
pub mod integrate;
pub mod model;
pub mod params;
pub mod pipeline;
pub mod problem;
mod relaxed;
pub mod riccati;
pub mod rider;
mod saddle;
pub mod segments;
pub mod solution;
pub mod solver;
mod starts;
pub mod summary;
pub mod window;
pub mod work;

pub use params::{Params, SolverSettings, Weights, MAX_LEAN_LEAD, MAX_LEAN_SMOOTHING};
pub use problem::Track;
pub use rider::rider_lean;
pub use solution::{Convergence, Solution};
pub use solver::solve;

pub use crate::error::{Allowed, ParamError};

/// Why the tracker could not give a converged answer.
#[derive(Debug, thiserror::Error)]
pub enum OcpError {
    /// A parameter is unusable.
    #[error("OCP parameters: {0}")]
    Params(#[from] crate::error::ParamError),
    /// The parameter text is not valid TOML or does not match the fields
    /// (boxed: the TOML error is large).
    #[error("OCP parameters: {0}")]
    Toml(#[source] Box<toml::de::Error>),
    /// The parameters could not be turned into a TOML table to merge
    /// overrides into.
    #[error("OCP parameters: {0}")]
    TomlSer(#[source] Box<toml::ser::Error>),
    /// The reference track is unusable.
    #[error("OCP track: {0}")]
    Track(#[from] TrackError),
    /// The iteration stopped making progress (line search or factorisation).
    #[error("OCP solver diverged: {0}")]
    Diverged(#[from] Divergence),
    /// The iteration limit was reached; the last iterate is attached so a
    /// caller may still use it, flagged.
    #[error(
        "OCP not converged after {} iterations (predicted decrease {:.3e}, KKT residual {:.3e})",
        .0.convergence.iterations, .0.convergence.predicted_decrease, .0.convergence.kkt_residual
    )]
    NotConverged(Box<Solution>),
}

impl From<toml::de::Error> for OcpError {
    fn from(e: toml::de::Error) -> Self {
        OcpError::Toml(Box::new(e))
    }
}

impl From<toml::ser::Error> for OcpError {
    fn from(e: toml::ser::Error) -> Self {
        OcpError::TomlSer(Box::new(e))
    }
}

/// Why a reference track is unusable (`s` is the node's arc length, m).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// The mesh spacing is not a positive length.
    #[error("mesh must be a positive length, got {mesh}")]
    Mesh {
        /// The spacing given, m.
        mesh: f64,
    },
    /// The track is shorter than two mesh intervals.
    #[error("track of {length} m is shorter than two mesh intervals of {mesh} m")]
    TooShort {
        /// Its length, m.
        length: f64,
        /// The mesh spacing, m.
        mesh: f64,
    },
    /// The series differ in length or have fewer than 3 nodes.
    #[error("curvature, slope and speed need the same length of at least 3 nodes, got {curvature}, {slope}, {speed}")]
    Lengths {
        /// Curvature nodes.
        curvature: usize,
        /// Slope nodes.
        slope: usize,
        /// Speed nodes.
        speed: usize,
    },
    /// A reference value is NaN or infinite.
    #[error("non-finite reference at node {node} (s = {s} m)")]
    NonFinite {
        /// The node.
        node: usize,
        /// Its arc length, m.
        s: f64,
    },
    /// A radius under 1 m.
    #[error("curvature {curvature} 1/m at node {node} (s = {s} m): radius under 1 m")]
    Curvature {
        /// The curvature, 1/m.
        curvature: f64,
        /// The node.
        node: usize,
        /// Its arc length, m.
        s: f64,
    },
    /// A slope of 0.5 rad or more.
    #[error("slope {slope} rad at node {node} (s = {s} m) is not a road")]
    Slope {
        /// The slope, rad.
        slope: f64,
        /// The node.
        node: usize,
        /// Its arc length, m.
        s: f64,
    },
    /// A negative reference speed.
    #[error("negative speed {speed} m/s at node {node} (s = {s} m)")]
    NegativeSpeed {
        /// The speed, m/s.
        speed: f64,
        /// The node.
        node: usize,
        /// Its arc length, m.
        s: f64,
    },
    /// The initial guess has no states.
    #[error("empty guess")]
    EmptyGuess,
}

/// How the iteration stopped making progress.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Divergence {
    /// No damping made the warm start's rollout finite.
    #[error("the warm start could not be rolled out")]
    WarmStart,
    /// The Riccati sweep stayed indefinite under the largest damping.
    #[error("Riccati sweep not positive definite")]
    Indefinite,
    /// No step length decreased the cost under the largest damping.
    #[error("line search failed at iteration {iteration} (cost {cost:.6e})")]
    LineSearch {
        /// The iteration.
        iteration: usize,
        /// The cost there.
        cost: f64,
    },
    /// A continuation had no stage to run.
    #[error("no solver stage ran")]
    NoStage,
    /// A curvature homotopy had no stage to run.
    #[error("no homotopy stage ran")]
    NoHomotopyStage,
    /// The solved roll left the steady balance by more than
    /// [`balance::MAX_BALANCE_DEPARTURE`]: the mirrored minimum.
    #[error("the roll left the steady balance by {departure_deg:.0} deg (the machine leaning out of the turn)")]
    OffBalance {
        /// The largest departure, deg.
        departure_deg: f64,
    },
    /// A window of a windowed solve fell back (the first such window).
    #[error("window {start:.0}-{end:.0} m: {reason}")]
    Window {
        /// Its start, m.
        start: f64,
        /// Its end, m.
        end: f64,
        /// Why it fell back (its [`window::WindowStats::fallback`]).
        reason: String,
    },
}
