//! The one error type of the Whipple-Carvallo model.

use thiserror::Error;

/// Everything that can go wrong when building or analysing the benchmark
/// bicycle. Each variant names the parameter (by its symbol in Meijaard et
/// al. 2007, Table 1, which is also its TOML key) and says what to do.
#[derive(Debug, Error)]
pub enum WhippleError {
    /// The TOML text did not parse, or named a key that is not a parameter.
    #[error("bicycle parameters: {0} (keys are the symbols of Meijaard et al. 2007, Table 1: w, c, lambda, g, rR, mR, IRxx, ...)")]
    Toml(#[from] toml::de::Error),

    /// A parameter is NaN or infinite.
    #[error("bicycle parameter {name} is {value}; give a finite number")]
    NotFinite {
        /// Parameter symbol.
        name: &'static str,
        /// The offending value.
        value: f64,
    },

    /// A parameter that must be strictly positive (mass, radius, wheelbase,
    /// gravity) is zero or negative.
    #[error("bicycle parameter {name} = {value} must be > 0")]
    NotPositive {
        /// Parameter symbol.
        name: &'static str,
        /// The offending value.
        value: f64,
    },

    /// The steer-axis tilt is outside the open interval (-pi/2, pi/2), so the
    /// steer axis does not point down towards the road.
    #[error("steer axis tilt lambda = {value} rad must lie in (-pi/2, pi/2)")]
    SteerAxisTilt {
        /// The offending value, rad.
        value: f64,
    },

    /// An inertia matrix is not positive semidefinite: some rotation would
    /// have negative kinetic energy.
    #[error("inertia of the {body} is not positive semidefinite: {detail}")]
    InertiaNotPositive {
        /// Which body ("rear wheel", "rear body", "front frame", "front wheel").
        body: &'static str,
        /// The violated condition, with the parameter symbols and values.
        detail: String,
    },

    /// Principal moments violate the triangle inequality `I1 + I2 >= I3`,
    /// which every real rigid body satisfies (mass cannot sit at negative
    /// squared distance).
    #[error("inertia of the {body} is not that of a real body: {detail}")]
    InertiaNotRealisable {
        /// Which body.
        body: &'static str,
        /// The violated inequality with values.
        detail: String,
    },

    /// The 2x2 mass matrix is not positive definite, so the equations of
    /// motion cannot be solved for the accelerations.
    #[error(
        "mass matrix M = {m:?} is not positive definite; check the inertias and the steer geometry"
    )]
    SingularMassMatrix {
        /// The computed mass matrix.
        m: [[f64; 2]; 2],
    },

    /// The eigenvalues at some speed do not have the benchmark's structure
    /// (at most one complex pair), so weave, capsize and castering cannot be
    /// told apart.
    #[error("at v = {speed} m/s the eigenvalues form two complex pairs; modes cannot be named")]
    ModeStructure {
        /// Forward speed, m/s.
        speed: f64,
    },

    /// A stability boundary was not found in the searched speed range.
    #[error("no {boundary} speed found in 0..={v_max} m/s")]
    NoBoundary {
        /// "weave" or "capsize".
        boundary: &'static str,
        /// Upper end of the searched range, m/s.
        v_max: f64,
    },
}
