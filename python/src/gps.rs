//! Road-cyclist roll from GPS: the [`Ride`] class (`read_ride`,
//! `read_ride_bytes`) and `estimate_gps`, with the options of `leanest
//! estimate gps` (without `--reference`).

use std::path::PathBuf;

use leanest::gps::{GpsMethod, GpsOptions};
use leanest::io::log::Metadata;
use leanest::track::clothoid::{CourseFitConfig, FitMethod};
use leanest::track::vehicle::with_overrides;
use leanest_pipeline::gps as pipe;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::columns::{attrs, frame, log_from_dict, Frame};
use crate::errors::{fail, guard, protect, Context};

/// A ride: its cleaned fixes and what was repaired on the way.
#[pyclass(module = "leanest", frozen)]
pub struct Ride {
    pub(crate) ride: leanest::io::ride::Ride,
}

const RIDE_COLUMNS: [&str; 11] = [
    "t",
    "lat",
    "lon",
    "alt",
    "speed",
    "distance",
    "power",
    "cadence",
    "heart_rate",
    "course",
    "roll_ref",
];

#[pymethods]
impl Ride {
    /// A ride from columns `t` (s), `lat`, `lon` (deg) and optionally
    /// `alt`, `speed`, `course`, ... (a leanest log's ride columns), cleaned
    /// as the CLI cleans a canonical CSV ride.
    #[staticmethod]
    #[pyo3(signature = (columns, source="DataFrame"))]
    fn from_columns(columns: Bound<'_, PyDict>, source: &str) -> PyResult<Ride> {
        guard(|| {
            let log = log_from_dict(source, &columns)?;
            let mut bytes = Vec::new();
            log.write_to(&mut bytes)?;
            let name = format!("{source}.csv");
            Ok(Ride {
                ride: leanest::io::ride::read_ride_bytes(&name, &bytes)?,
            })
        })
    }

    /// Where the ride came from.
    #[getter]
    fn source(&self) -> &str {
        &self.ride.source
    }

    /// The first fix's time in the file's own clock, s (Unix time for FIT/GPX/TCX).
    #[getter]
    fn time_origin(&self) -> f64 {
        self.ride.time_origin
    }

    /// Every repair made while reading, in words.
    #[getter]
    fn repairs(&self) -> Vec<String> {
        self.ride.repairs.iter().map(|r| r.to_string()).collect()
    }

    fn __len__(&self) -> usize {
        self.ride.records.len()
    }

    fn __repr__(&self) -> String {
        let dur = self.ride.records.last().map_or(0.0, |r| r.t);
        format!(
            "Ride('{}', {} fixes over {:.0} s, {} repairs)",
            self.ride.source,
            self.ride.records.len(),
            dur,
            self.ride.repairs.len()
        )
    }

    /// The fixes as a pandas DataFrame: t (s, from 0), lat, lon (deg),
    /// alt (m), speed (m/s), distance (m), power (W), cadence, heart_rate,
    /// course (rad), roll_ref (rad); NaN where the file logged nothing.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let cols = self.columns(py)?;
        py.import("leanest")?.getattr("_frame")?.call1((cols,))
    }

    /// The fixes as columns: names, float64 arrays (NaN: not logged), attrs.
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Frame<'py>> {
        let r = &self.ride.records;
        let o = |f: &dyn Fn(&leanest::io::ride::RideRecord) -> Option<f64>| -> Vec<f64> {
            r.iter().map(|x| f(x).unwrap_or(f64::NAN)).collect()
        };
        let cols = vec![
            o(&|x| Some(x.t)),
            o(&|x| Some(x.lat_deg)),
            o(&|x| Some(x.lon_deg)),
            o(&|x| x.alt),
            o(&|x| x.speed),
            o(&|x| x.distance),
            o(&|x| x.power),
            o(&|x| x.cadence),
            o(&|x| x.heart_rate),
            o(&|x| x.course),
            o(&|x| x.roll_ref),
        ];
        let meta = Metadata::new().source(self.ride.source.clone());
        let a = attrs(py, &meta, &RIDE_COLUMNS)?;
        a.set_item("time_origin", self.ride.time_origin)?;
        a.set_item("repairs", self.repairs())?;
        let names = RIDE_COLUMNS.iter().map(|s| s.to_string()).collect();
        Ok(frame(py, names, cols, a))
    }
}

/// A ride file (FIT, GPX, TCX, canonical CSV, SA, VBO).
#[pyfunction]
pub fn read_ride(py: Python<'_>, path: PathBuf) -> PyResult<Ride> {
    guard(|| {
        py.detach(|| {
            protect(|| {
                Ok(Ride {
                    ride: leanest::io::ride::read_ride(&path)?,
                })
            })
        })
    })
}

/// A ride file held in memory; `name` names it in errors and its
/// extension decides the format when the bytes do not (CSV).
#[pyfunction]
pub fn read_ride_bytes(py: Python<'_>, name: PathBuf, data: Bound<'_, PyBytes>) -> PyResult<Ride> {
    let bytes = data.as_bytes();
    guard(|| {
        py.detach(|| {
            protect(|| {
                Ok(Ride {
                    ride: leanest::io::ride::read_ride_bytes(&name, bytes)?,
                })
            })
        })
    })
}

/// Roll and road-plane accelerations over a ride (`leanest estimate gps`).
#[pyfunction]
#[pyo3(signature = (ride, *, method="ocp", vehicle="road-bike", mesh=0.5, tyre_radius=None, hang_off=None, cog_height=None, lean_lead=None, lean_smoothing=None, params=None, course_fit=None))]
#[allow(clippy::too_many_arguments)]
pub fn estimate_gps<'py>(
    py: Python<'py>,
    ride: &Ride,
    method: &str,
    vehicle: &str,
    mesh: f64,
    tyre_radius: Option<f64>,
    hang_off: Option<f64>,
    cog_height: Option<f64>,
    lean_lead: Option<f64>,
    lean_smoothing: Option<f64>,
    params: Option<PathBuf>,
    course_fit: Option<PathBuf>,
) -> PyResult<Frame<'py>> {
    let ride = &ride.ride;
    let (est, meta) = guard(|| {
        let gps_method = match method {
            "ocp" => GpsMethod::Ocp,
            "steady" => GpsMethod::Steady,
            _ => return fail(format!("method='{method}': choose ocp or steady")),
        };
        let mut p = pipe::vehicle_params(vehicle)?;
        if let Some(f) = &params {
            let text = std::fs::read_to_string(f).context(|| format!("reading {}", f.display()))?;
            p = with_overrides(&p, &text).context(|| f.display().to_string())?;
        }
        // Every override first, then one check, as the CLI does.
        let mut given = vec![format!("vehicle={vehicle}")];
        for (name, value, slot) in [
            ("tyre_radius", tyre_radius, &mut p.tyre_radius),
            ("hang_off", hang_off, &mut p.hang_off),
            ("cog_height", cog_height, &mut p.cog_height),
            ("lean_lead", lean_lead, &mut p.lean_lead),
            ("lean_smoothing", lean_smoothing, &mut p.lean_smoothing),
        ] {
            if let Some(v) = value {
                *slot = v;
                given.push(format!("{name}={v}"));
            }
        }
        if let Err(e) = p.validate() {
            return fail(format!("{}: {e}", given.join(" ")));
        }
        let cf = match &course_fit {
            Some(f) => pipe::read_course_fit(f)?,
            None => CourseFitConfig::default(),
        };
        let opts = GpsOptions {
            method: gps_method,
            fit: FitMethod::default(),
            mesh,
            params: p,
            course_fit: cf,
        };
        let est =
            py.detach(|| protect(|| Ok(pipe::estimate_validated(ride, &opts, &mut |_, _| {})?)))?;
        let meta = Metadata::new()
            .source(ride.source.clone())
            .method(method)
            .param("vehicle", vehicle)
            .param("mesh", mesh)
            .param("course_fit", format!("{cf:?}"))
            .params_of(&opts.params);
        Ok((est, meta))
    })?;
    // The CLI's layout (`gps::to_log`), so the frame matches its output.
    let log = guard(|| Ok(leanest::gps::to_log(&est, ride.time_origin, "estimate")?))?;
    let mut names: Vec<&str> = log.names().iter().map(String::as_str).collect();
    let mut cols: Vec<Vec<f64>> = log.columns().to_vec();
    // A logger's own lean comes along as `roll_ref`, as in the CLI.
    if ride.records.iter().any(|r| r.roll_ref.is_some()) {
        names.push("roll_ref");
        cols.push(
            ride.records
                .iter()
                .map(|r| r.roll_ref.unwrap_or(f64::NAN))
                .collect(),
        );
    }
    let a = attrs(py, &meta, &names)?;
    a.set_item(
        "summary_json",
        serde_json::to_string(&est.summary).unwrap_or_default(),
    )?;
    a.set_item("summary_line", est.summary.line())?;
    a.set_item("warnings", est.warnings.clone())?;
    let repairs: Vec<String> = ride.repairs.iter().map(|r| r.to_string()).collect();
    a.set_item("repairs", repairs)?;
    let names = names.into_iter().map(String::from).collect();
    Ok(frame(py, names, cols, a))
}
