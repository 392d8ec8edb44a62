//! Roll and road-plane accelerations from a GPS ride (Zignoli 2025): one
//! entry point, [`estimate`], which chooses the curvature source itself.
//! A ride whose receiver logged its Doppler course gets the course fit
//! (about half the curvature error of the position fit); any other ride
//! the position fit.
//!
//! The vehicle comes from a preset ([`VEHICLES`]) or a TOML file of model
//! parameters ([`vehicle_params`]); the course-fit settings from a TOML
//! file ([`read_course_fit`]).

use std::path::{Path, PathBuf};

use leanest_track::clothoid::{CourseFitConfig, FitMethod};
use leanest_track::ocp::pipeline::{
    estimate as estimate_positions, estimate_with_courses, Courses,
};
use leanest_track::ocp::{OcpError, Params};
use leanest_track::ride::Ride;
use leanest_track::vehicle::{from_file_text, preset};
use thiserror::Error;

pub use crate::gps_log::{to_log, ESTIMATE_COLUMNS};
pub use leanest_track::ocp::pipeline::{Estimate, GpsMethod, PipelineError};
pub use leanest_track::vehicle::VEHICLES;

/// The vehicle [`GpsOptions::default`] models.
pub const DEFAULT_VEHICLE: &str = "road-bike";

/// Everything that decides a GPS estimate besides the ride itself.
#[derive(Debug, Clone, PartialEq)]
pub struct GpsOptions {
    /// The optimal-control tracker or the steady-state baseline.
    pub method: GpsMethod,
    /// How the positions are fitted (used when the ride has no course).
    pub fit: FitMethod,
    /// Mesh spacing of the optimal control, m.
    pub mesh: f64,
    /// The vehicle and rider model.
    pub params: Params,
    /// The course fit's settings (used when the ride logged its course).
    pub course_fit: CourseFitConfig,
}

impl Default for GpsOptions {
    /// The tracker on a road bike with a 0.5 m mesh, the default fits.
    fn default() -> Self {
        GpsOptions {
            method: GpsMethod::Ocp,
            fit: FitMethod::default(),
            // Chosen on the home scenarios before the tune/test split; not yet re-checked on tune.
            mesh: 0.5,
            params: preset(DEFAULT_VEHICLE).unwrap_or_default(),
            course_fit: CourseFitConfig::default(),
        }
    }
}

impl GpsOptions {
    /// Check the model parameters: one check over all of them, since a
    /// pair such as a fat tyre on a taller CoG is valid only together. (The
    /// tracker checks the mesh against each segment it solves; the steady
    /// baseline does not use it.)
    pub fn validate(&self) -> Result<(), GpsError> {
        self.params.validate().map_err(GpsError::Params)
    }
}

/// Why a GPS estimate, or reading its settings, failed.
#[derive(Debug, Error)]
pub enum GpsError {
    /// The model parameters are not usable.
    #[error(transparent)]
    Params(OcpError),
    /// The pipeline failed on the ride.
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
    /// A settings file could not be read.
    #[error("reading {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A course-fit file does not parse (unknown keys are errors).
    #[error("{}", path.display())]
    CourseFit {
        /// The file.
        path: PathBuf,
        /// What the parser said.
        source: toml::de::Error,
    },
    /// Neither a vehicle preset nor an existing file.
    #[error("--vehicle {spec}: no such preset ({}) and no such file", VEHICLES.join(", "))]
    UnknownVehicle {
        /// What was asked for.
        spec: String,
    },
    /// A vehicle file whose parameters do not parse or are not usable.
    #[error("--vehicle {spec}")]
    Vehicle {
        /// The file.
        spec: String,
        /// What was wrong.
        source: OcpError,
    },
}

/// Estimate roll over `ride`; see [`estimate_with_progress`].
pub fn estimate(ride: &Ride, opts: &GpsOptions) -> Result<Estimate, GpsError> {
    estimate_with_progress(ride, opts, &mut |_, _| {})
}

/// Estimate roll over `ride` with `opts`, by the course fit when the ride
/// logged the receiver's course, else by the position fit.
/// `progress(iterations, share)` is called as the optimal control goes,
/// with the Gauss-Newton iterations so far and the share of the moving
/// distance solved (0 to 1). A solve that hits the iteration limit is
/// returned with `convergence.converged == false` and a warning.
pub fn estimate_with_progress(
    ride: &Ride,
    opts: &GpsOptions,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Estimate, GpsError> {
    opts.validate()?;
    Ok(estimate_validated(ride, opts, progress)?)
}

/// [`estimate_with_progress`] without its options check, for a caller
/// that checked them once for several rides (the IMU reference of
/// `leanest_eval::gps_reference::validate` runs it on its shifted ride).
/// The tracker still checks the model parameters it solves with.
pub fn estimate_validated(
    ride: &Ride,
    opts: &GpsOptions,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Estimate, PipelineError> {
    // The Doppler course, where the receiver logged it, gives about half
    // the curvature error of the position fit (README, GPS status).
    let course = ride.courses();
    if course.iter().any(|c| c.is_finite()) {
        let courses = Courses {
            course: &course,
            config: opts.course_fit,
        };
        estimate_with_courses(
            ride,
            courses,
            opts.method,
            opts.fit,
            opts.mesh,
            &opts.params,
            progress,
        )
    } else {
        estimate_positions(
            ride,
            opts.method,
            opts.fit,
            opts.mesh,
            &opts.params,
            progress,
        )
    }
}

/// The course-fit settings of `path` (unset keys keep their defaults,
/// unknown ones are an error: a typo must not silently keep a default).
pub fn read_course_fit(path: &Path) -> Result<CourseFitConfig, GpsError> {
    let text = std::fs::read_to_string(path).map_err(|source| GpsError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    toml::from_str(&text).map_err(|source| GpsError::CourseFit {
        path: path.to_path_buf(),
        source,
    })
}

/// The parameters of a vehicle: a preset's name ([`VEHICLES`]) or a
/// vehicle file (TOML of model parameters, optionally `base = "PRESET"`).
pub fn vehicle_params(spec: &str) -> Result<Params, GpsError> {
    if let Some(p) = preset(spec) {
        return Ok(p);
    }
    let path = Path::new(spec);
    if !path.exists() {
        return Err(GpsError::UnknownVehicle {
            spec: spec.to_string(),
        });
    }
    let text = std::fs::read_to_string(path).map_err(|source| GpsError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    from_file_text(&text).map_err(|source| GpsError::Vehicle {
        spec: spec.to_string(),
        source,
    })
}
