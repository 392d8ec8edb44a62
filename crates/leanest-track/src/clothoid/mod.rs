//! Clothoids: Fresnel-type integrals, the G1 Hermite problem (Bertolazzi &
//! Frego 2015), and clothoid splines fitted through a GPS track.
//!
//! Coordinates are `[north, east]` in metres (the local plane of
//! [`crate::plane`]); headings are rad from north towards east; positive
//! curvature turns right.

pub(crate) mod banded;
pub mod course;
pub mod curve;
mod edge_penalty;
pub mod fresnel;
pub mod g1;
pub mod gcv;
mod interpolate;
pub mod noise;
mod problem;
mod smooth;
mod speed_penalty;
mod spline;
pub mod stations;

pub use course::{CourseCurvature, CourseFitConfig};
pub use curve::Clothoid;
pub use g1::g1_hermite;
pub use noise::fix_noise;
pub use smooth::SmoothConfig;
pub use spline::{ClothoidSpline, FitMethod, LambdaSource};
pub use stations::refine_stations;

/// Why a clothoid or a clothoid spline could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ClothoidError {
    /// An input coordinate or heading is NaN or infinite.
    #[error("non-finite input to the clothoid fit")]
    NonFinite,
    /// The two end points coincide, so the G1 problem has no chord.
    #[error("the two points coincide: no G1 clothoid joins them")]
    CoincidentPoints,
    /// Newton on the G1 equation did not converge.
    #[error("G1 Newton iteration did not converge (phi0 = {phi0}, phi1 = {phi1})")]
    NoConvergence {
        /// Start angle to the chord, rad.
        phi0: f64,
        /// End angle to the chord, rad.
        phi1: f64,
    },
    /// Too few distinct points for a spline.
    #[error("need at least {needed} distinct points for the spline, got {got}")]
    TooFewPoints {
        /// Minimum.
        needed: usize,
        /// Given (after merging points closer than the minimum spacing).
        got: usize,
    },
    /// A fit parameter is out of range.
    #[error("invalid fit parameter: {0}")]
    Config(#[from] crate::error::ParamError),
    /// The per-fix series differ in length.
    #[error("stations {stations}, courses {courses}, speeds {speeds} differ in length")]
    Lengths {
        /// Stations given.
        stations: usize,
        /// Courses given.
        courses: usize,
        /// Speeds given.
        speeds: usize,
    },
    /// The smoothing fit's normal equations were not positive definite.
    #[error("smoothing fit: singular normal equations")]
    Singular,
}
