//! Logs, the simulator and the referee: `read_log`, `simulate`,
//! `scenarios` and `evaluate`, as `leanest` CLI's `inspect`, `simulate`
//! and `evaluate` see them.

use std::path::PathBuf;

use leanest::eval::evaluate::{evaluate as score, EvalOptions};
use leanest::io::log::{ColumnMapping, Log, Metadata};
use leanest::sim::config::SimConfig;
use leanest::sim::scenario::{self, SCENARIOS};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::columns::{attrs, log_frame, Frame};
use crate::errors::{fail, guard, protect, Context, Failure};
use crate::imu_batch::input_log;

/// A column mapping: `None` (the canonical names), a TOML file's path, or
/// a dict `{"gyro_x": "gx:deg/s", ...}` (the CLI's `--map COL=SRC:UNIT`).
pub fn mapping_from(mapping: Option<&Bound<'_, PyAny>>) -> Result<ColumnMapping, Failure> {
    let Some(m) = mapping else {
        return Ok(ColumnMapping::identity());
    };
    if let Ok(d) = m.cast::<PyDict>() {
        let mut flags = Vec::with_capacity(d.len());
        for (k, v) in d.iter() {
            flags.push(format!("{}={}", k.str()?, v.str()?));
        }
        return Ok(ColumnMapping::identity().with_flags(&flags)?);
    }
    let path: PathBuf = m.extract().or_else(|_| {
        fail(format!(
            "mapping={m}: expected a TOML file's path or a dict {{'gyro_x': 'gx:deg/s'}}"
        ))
    })?;
    ColumnMapping::from_toml_path(&path).context(|| format!("reading mapping {}", path.display()))
}

/// A log file (canonical CSV or Parquet, or a foreign export through a preset).
#[pyfunction]
#[pyo3(signature = (path, preset=None, mapping=None, mount=None))]
pub fn read_log<'py>(
    py: Python<'py>,
    path: PathBuf,
    preset: Option<&str>,
    mapping: Option<Bound<'py, PyAny>>,
    mount: Option<&str>,
) -> PyResult<Frame<'py>> {
    let mut report = String::new();
    let (log, source) = guard(|| {
        input_log(
            None,
            Some(path),
            preset,
            mount,
            mapping.as_ref(),
            &mut report,
        )
    })?;
    let meta = Metadata::new().source(source);
    let a = attrs(py, &meta, log.names())?;
    a.set_item("report", report)?;
    Ok(log_frame(py, log, a))
}

/// The names and one-line descriptions of every scenario (`simulate --list`).
#[pyfunction]
pub fn scenarios() -> Vec<(&'static str, &'static str)> {
    SCENARIOS
        .iter()
        .map(|s| (s.name, s.description))
        .chain(
            leanest::sim::car::CAR_SCENARIOS
                .iter()
                .map(|s| (s.name, s.description)),
        )
        .collect()
}

/// A simulated ride with its truth (`leanest simulate`).
#[pyfunction]
#[pyo3(signature = (scenario, seed=1, rate=100.0, params=None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &str,
    seed: u64,
    rate: f64,
    params: Option<String>,
) -> PyResult<Frame<'py>> {
    let (log, summary) = guard(|| {
        py.detach(|| {
            protect(|| {
                if let Some(car) = leanest::sim::car::find(scenario) {
                    let ride = leanest::sim::car::simulate_named(
                        car.name,
                        params.as_deref(),
                        seed,
                        rate,
                        &mut |_| {},
                    )
                    .context(|| format!("simulating {}", car.name))?;
                    let log = Log::from_columns(scenario, ride.names, ride.columns)?;
                    return Ok((log, None));
                }
                let Some(sc) = scenario::find(scenario) else {
                    let names: Vec<&str> = scenarios().into_iter().map(|s| s.0).collect();
                    return fail(format!(
                        "no scenario named '{scenario}'; choose one of: {}",
                        names.join(", ")
                    ));
                };
                let mut cfg = SimConfig::for_scenario(sc);
                if let Some(text) = &params {
                    cfg = cfg.with_overrides(text).context(|| "in params".into())?;
                }
                let ride = leanest::sim::ride::simulate(sc, &cfg, seed, rate, &mut |_| {})
                    .context(|| format!("simulating {}", sc.name))?;
                let summary = serde_json::to_string(&leanest::eval::demo::RideSummary::of(&ride))?;
                let log = Log::from_columns(scenario, ride.names, ride.columns)?;
                Ok((log, Some(summary)))
            })
        })
    })?;
    let meta = Metadata::new()
        .source(scenario)
        .param("seed", seed)
        .param("rate", rate);
    let a = attrs(py, &meta, log.names())?;
    a.set_item("scenario", scenario)?;
    a.set_item("seed", seed)?;
    a.set_item("summary_json", summary)?;
    Ok(log_frame(py, log, a))
}

/// The metrics of `leanest evaluate --json`, as JSON text.
#[pyfunction]
#[pyo3(signature = (est, truth, warmup=0.0, est_name="estimates", truth_name="truth"))]
pub fn evaluate(
    py: Python<'_>,
    est: Bound<'_, PyDict>,
    truth: Bound<'_, PyDict>,
    warmup: f64,
    est_name: &str,
    truth_name: &str,
) -> PyResult<String> {
    guard(|| {
        let est = crate::columns::log_from_dict(est_name, &est)
            .context(|| "reading the estimates".into())?;
        let truth = crate::columns::log_from_dict(truth_name, &truth)
            .context(|| "reading the truth".into())?;
        py.detach(|| {
            protect(|| {
                let e = score(&est, &truth, &EvalOptions { warmup })?;
                Ok(serde_json::to_string(&e)?)
            })
        })
    })
}
