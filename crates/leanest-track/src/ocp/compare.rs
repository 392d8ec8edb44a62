//! The Rust solver against a general NLP solver (CasADi with IPOPT,
//! `tools/ocp_ipopt.py`) on the same discretised problem ([`super::dump`]).
//!
//! [`run_ipopt`] writes a problem set, runs the script on it and reads
//! its answer; [`compare`] gives, per problem and IPOPT start (warm: the
//! Rust solver's warm start; cold: on the path at the reference speed,
//! upright, zero controls), both costs and their relative difference, the
//! largest roll and speed differences along the track, iterations, times
//! and their ratio and both exit statuses; [`table`] prints them.
//! [`with_from_ipopt`] adds ours re-solved from IPOPT's answer: where the
//! two end in different local minima, whether each is a minimum the
//! other solver stays in.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde::{Deserialize, Serialize};

use super::dump::{ProblemDump, ProblemSet, Trajectory};
use super::model::{PHI, V};
use super::problem::Track;
use super::OcpError;

/// A single corner 300 m long for the comparison: 100 m straight, a 25 m
/// clothoid into a 50 m arc of radius 25 m (to the right), a 25 m clothoid
/// out and 100 m straight, the speed dropping from 12 to 8 m/s through the
/// corner (0.26 g), level.
pub fn corner_300m(mesh: f64) -> Result<Track, OcpError> {
    Track::sample(300.0, mesh, |s| {
        let ramp = ((s - 100.0) / 25.0).clamp(0.0, 1.0) - ((s - 175.0) / 25.0).clamp(0.0, 1.0);
        (ramp / 25.0, 0.0, 12.0 - 4.0 * ramp)
    })
}

/// The check of the Rust solution by the script.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CostCheck {
    /// The Rust cost in the dump.
    pub rust_cost: Option<f64>,
    /// The NLP's objective at the Rust solution.
    pub python_cost: Option<f64>,
    /// `|python - rust| / |rust|`.
    pub rel_diff: Option<f64>,
    /// Largest violation of the NLP's dynamics at the Rust solution.
    pub max_defect: Option<f64>,
    /// The NLP's objective at the warm start.
    pub warm_start_cost: Option<f64>,
    /// Why there was no check (no Rust solution).
    pub skipped: Option<String>,
}

/// One IPOPT run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IpoptRun {
    /// IPOPT's return status.
    pub status: String,
    /// Whether IPOPT reports success.
    pub success: bool,
    /// IPOPT iterations.
    pub iterations: i64,
    /// The problem's cost at IPOPT's solution (null when not finite).
    pub cost: Option<f64>,
    /// IPOPT's objective there (with `--formulation slack` the slacks'
    /// share, equal to the penalties at a solution).
    pub nlp_objective: Option<f64>,
    /// Largest dynamics violation at its solution.
    pub max_defect: Option<f64>,
    /// Wall time of the IPOPT call alone, s.
    pub solve_s: f64,
    /// IPOPT's own wall time, s (when it reports one).
    pub ipopt_wall_s: Option<f64>,
    /// Building the NLP and the solver, s (shared by the starts).
    pub setup_s: f64,
    /// `setup_s + solve_s`.
    pub total_s: f64,
    /// Objective at the start.
    pub start_cost: Option<f64>,
    /// IPOPT's solution.
    pub solution: Trajectory,
}

/// The script's answer on one problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IpoptProblem {
    /// The problem's name.
    pub name: String,
    /// Its index in the set.
    pub index: usize,
    /// Mesh nodes.
    pub nodes: usize,
    /// The cost check at the Rust solution.
    pub check: CostCheck,
    /// The runs by start (`warm`, `cold`).
    #[serde(default)]
    pub runs: BTreeMap<String, IpoptRun>,
}

/// The script's output file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IpoptOutput {
    /// `leanest-ocp-ipopt/1`.
    pub format: String,
    /// CasADi's version.
    pub casadi: String,
    /// Per problem.
    pub problems: Vec<IpoptProblem>,
}

/// The Python interpreter: `$LEANEST_PYTHON`, else `python3`.
pub fn python() -> String {
    std::env::var("LEANEST_PYTHON").unwrap_or_else(|_| "python3".into())
}

/// `tools/ocp_ipopt.py` of this source tree.
pub fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tools/ocp_ipopt.py")
}

/// Why the IPOPT side could not be run or read.
#[derive(Debug, thiserror::Error)]
pub enum IpoptError {
    /// The interpreter could not be started.
    #[error("cannot run {python}: {source}")]
    Python {
        /// The interpreter tried.
        python: String,
        /// What the system said.
        source: std::io::Error,
    },
    /// The interpreter runs but cannot import casadi.
    #[error("{python} cannot import casadi (pip install casadi): {stderr}")]
    NoCasadi {
        /// The interpreter tried.
        python: String,
        /// Its error output.
        stderr: String,
    },
    /// The script exited with a status other than 0 or 1.
    #[error("{script} failed ({status}): {stderr}")]
    Script {
        /// The script run.
        script: PathBuf,
        /// Its exit status.
        status: std::process::ExitStatus,
        /// Its error output.
        stderr: String,
    },
    /// A dump or answer file could not be written or read.
    #[error("{path}: {source}")]
    File {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A dump could not be serialised, or the answer is not the JSON the
    /// script writes.
    #[error("{path}: {source}")]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's or serialiser's error.
        source: serde_json::Error,
    },
}

/// CasADi's version when the interpreter imports it.
pub fn casadi_available() -> Result<String, IpoptError> {
    let out = Command::new(python())
        .args(["-c", "import casadi; print(casadi.__version__)"])
        .output()
        .map_err(|source| IpoptError::Python {
            python: python(),
            source,
        })?;
    if out.status.success() {
        Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
    } else {
        Err(IpoptError::NoCasadi {
            python: python(),
            stderr: String::from_utf8_lossy(&out.stderr).trim().to_string(),
        })
    }
}

/// Write `problems` to `dump`, run the script on it with `args` (e.g.
/// `["--check"]`, or `["--starts", "warm,cold"]`), its answer to `out`, and
/// read that. The script's exit status 1 (a failed cost check) is not an
/// error here: the answer carries the check.
pub fn run_ipopt(
    problems: &[ProblemDump],
    dump: &Path,
    out: &Path,
    args: &[&str],
) -> Result<IpoptOutput, IpoptError> {
    let set = ProblemSet::new(problems.to_vec());
    let text = serde_json::to_string(&set).map_err(|source| IpoptError::Json {
        path: dump.to_path_buf(),
        source,
    })?;
    std::fs::write(dump, text).map_err(|source| IpoptError::File {
        path: dump.to_path_buf(),
        source,
    })?;
    let res = Command::new(python())
        .arg(script())
        .arg(dump)
        .arg("-o")
        .arg(out)
        .args(args)
        .output()
        .map_err(|source| IpoptError::Python {
            python: python(),
            source,
        })?;
    if !res.status.success() && res.status.code() != Some(1) {
        return Err(IpoptError::Script {
            script: script(),
            status: res.status,
            stderr: String::from_utf8_lossy(&res.stderr).into_owned(),
        });
    }
    let text = std::fs::read_to_string(out).map_err(|source| IpoptError::File {
        path: out.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|source| IpoptError::Json {
        path: out.to_path_buf(),
        source,
    })
}

/// One problem and IPOPT start against the Rust solver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Problem name.
    pub problem: String,
    /// Track length, m.
    pub length_m: f64,
    /// Mesh nodes.
    pub nodes: usize,
    /// IPOPT's start (`warm`, `cold`).
    pub start: String,
    /// The Rust solver's status.
    pub rust_status: String,
    /// Its Gauss-Newton iterations.
    pub rust_iterations: usize,
    /// Its solve time, s.
    pub rust_s: f64,
    /// Its cost.
    pub rust_cost: f64,
    /// IPOPT's status.
    pub ipopt_status: String,
    /// IPOPT's iterations.
    pub ipopt_iterations: i64,
    /// IPOPT's solve time without the NLP's setup, s.
    pub ipopt_solve_s: f64,
    /// IPOPT's setup and solve time, s.
    pub ipopt_total_s: f64,
    /// IPOPT's cost (its objective).
    pub ipopt_cost: f64,
    /// Largest violation of the dynamics at IPOPT's answer (its cost
    /// means little where this is not small).
    pub ipopt_max_defect: f64,
    /// The Rust solver's cost function at IPOPT's solution.
    pub ipopt_cost_by_rust: f64,
    /// `(ipopt - rust) / |rust|`: negative when IPOPT found a lower cost.
    pub rel_cost_diff: f64,
    /// Largest |roll difference| along the track, deg.
    pub max_roll_diff_deg: f64,
    /// Largest |speed difference| along the track, m/s.
    pub max_speed_diff: f64,
    /// `ipopt_solve_s / rust_s`.
    pub time_ratio: f64,
    /// The script's cost at the Rust solution against the Rust cost.
    pub cost_check_rel: f64,
    /// The Rust solver run to a tight tolerance ([`with_tight`]): status.
    pub tight_status: String,
    /// Its iterations.
    pub tight_iterations: usize,
    /// Its cost.
    pub tight_cost: f64,
    /// Its solve time, s.
    pub tight_s: f64,
    /// `(ipopt - tight) / |tight|`.
    pub rel_cost_diff_tight: f64,
    /// Ours re-solved from IPOPT's answer as its guess ([`with_from_ipopt`]):
    /// status.
    pub from_ipopt_status: String,
    /// Its cost: IPOPT's where IPOPT's answer is a minimum ours stays in.
    pub from_ipopt_cost: f64,
    /// `(from_ipopt - ipopt) / |ipopt|`.
    pub rel_cost_diff_from_ipopt: f64,
}

/// `row` with ours re-solved from IPOPT's answer (`solved`, a dump whose
/// warm start was that answer). Two solvers that end in different local
/// minima of one problem each stay in the other's: the difference is
/// then their paths', not a stop short of a minimum (a stop short would
/// show as ours going on to a lower cost from IPOPT's answer, or IPOPT's
/// cost below ours from it).
pub fn with_from_ipopt(row: &mut Row, solved: &super::dump::RustSolve) {
    row.from_ipopt_status = solved.status.clone();
    row.from_ipopt_cost = solved.cost;
    row.rel_cost_diff_from_ipopt = (solved.cost - row.ipopt_cost) / row.ipopt_cost.abs();
}

/// `rows` with the Rust solver's outcome at a tight tolerance.
pub fn with_tight(rows: &mut [Row], tight: &super::dump::RustSolve) {
    for r in rows {
        r.tight_status = tight.status.clone();
        r.tight_iterations = tight.iterations;
        r.tight_cost = tight.cost;
        r.tight_s = tight.solve_s;
        r.rel_cost_diff_tight = (r.ipopt_cost - tight.cost) / tight.cost.abs();
    }
}

/// The rows of one problem (one per IPOPT start).
pub fn compare(dump: &ProblemDump, ipopt: &IpoptProblem) -> Vec<Row> {
    let nan = f64::NAN;
    let rust = dump.rust.as_ref();
    let rust_sol = rust.and_then(|r| r.solution.as_ref());
    let rust_cost = rust.map_or(nan, |r| r.cost);
    let rust_s = rust.map_or(nan, |r| r.solve_s);
    ipopt
        .runs
        .iter()
        .map(|(start, run)| {
            let diff = |i: usize| {
                rust_sol.map_or(nan, |s| {
                    s.xs.iter()
                        .zip(&run.solution.xs)
                        .map(|(a, b)| (a[i] - b[i]).abs())
                        .fold(0.0, f64::max)
                })
            };
            Row {
                problem: dump.name.clone(),
                length_m: dump.mesh * (dump.curvature.len() - 1) as f64,
                nodes: dump.curvature.len(),
                start: start.clone(),
                rust_status: rust.map_or("not run".into(), |r| r.status.clone()),
                rust_iterations: rust.map_or(0, |r| r.iterations),
                rust_s,
                rust_cost,
                ipopt_status: run.status.clone(),
                ipopt_iterations: run.iterations,
                ipopt_solve_s: run.solve_s,
                ipopt_total_s: run.total_s,
                ipopt_cost: run.cost.unwrap_or(nan),
                ipopt_max_defect: run.max_defect.unwrap_or(nan),
                ipopt_cost_by_rust: dump.cost(&run.solution),
                rel_cost_diff: (run.cost.unwrap_or(nan) - rust_cost) / rust_cost.abs(),
                max_roll_diff_deg: diff(PHI).to_degrees(),
                max_speed_diff: diff(V),
                time_ratio: run.solve_s / rust_s,
                cost_check_rel: ipopt.check.rel_diff.unwrap_or(nan),
                tight_status: String::new(),
                tight_iterations: 0,
                tight_cost: nan,
                tight_s: nan,
                rel_cost_diff_tight: nan,
                from_ipopt_status: String::new(),
                from_ipopt_cost: nan,
                rel_cost_diff_from_ipopt: nan,
            }
        })
        .collect()
}

/// The rows as a markdown table.
pub fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| problem | km | IPOPT start | ours: status, it, ms | IPOPT: status, it, solve s (total s) | J ours | J IPOPT | IPOPT defect | rel. diff | max roll diff deg | max speed diff m/s | time ratio | ours tight: it, ms, J | rel. diff to tight | ours from IPOPT's answer: status, J | its rel. diff to IPOPT |\n|---|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---|---:|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {:.2} | {} | {}, {}, {:.1} | {}, {}, {:.2} ({:.2}) | {:.9} | {:.9} | {:.0e} | {:.1e} | {:.1e} | {:.1e} | {:.0}x | {}, {}, {:.1}, {:.9} | {:.1e} | {}, {:.9} | {:.1e} |\n",
            r.problem,
            r.length_m / 1000.0,
            r.start,
            r.rust_status,
            r.rust_iterations,
            1000.0 * r.rust_s,
            r.ipopt_status,
            r.ipopt_iterations,
            r.ipopt_solve_s,
            r.ipopt_total_s,
            r.rust_cost,
            r.ipopt_cost,
            r.ipopt_max_defect,
            r.rel_cost_diff,
            r.max_roll_diff_deg,
            r.max_speed_diff,
            r.time_ratio,
            r.tight_status,
            r.tight_iterations,
            1000.0 * r.tight_s,
            r.tight_cost,
            r.rel_cost_diff_tight,
            r.from_ipopt_status,
            r.from_ipopt_cost,
            r.rel_cost_diff_from_ipopt,
        ));
    }
    s
}

/// The hardest of `windows` (each with why, at most three): one the ride's
/// solve did not converge on, if any; one ending at a stop (its last
/// node's reference speed under half the one before: such a window could
/// not be started before the warm start ignored that node); the one with
/// the slowest turn (lowest reference speed where the curvature is at
/// least 0.05 1/m, radius 20 m); the one with the tightest turn (largest
/// |curvature|).
pub fn hardest_windows<'a>(windows: &'a [ProblemDump]) -> Vec<(String, &'a ProblemDump)> {
    let failed = windows
        .iter()
        .find(|d| d.rust.as_ref().is_some_and(|r| !r.converged));
    let slowest_turn = |d: &ProblemDump| {
        d.curvature
            .iter()
            .zip(&d.speed_ref)
            .filter(|(k, _)| k.abs() >= 0.05)
            .map(|(_, v)| *v)
            .fold(f64::INFINITY, f64::min)
    };
    let tightest = |d: &ProblemDump| d.curvature.iter().fold(0.0f64, |a, k| a.max(k.abs()));
    let by = |f: &dyn Fn(&ProblemDump) -> f64| {
        windows
            .iter()
            .filter(|d| f(d).is_finite())
            .min_by(|a, b| f(a).total_cmp(&f(b)))
    };
    let mut out: Vec<(String, &'a ProblemDump)> = Vec::new();
    let mut push = |why: String, d: Option<&'a ProblemDump>| {
        if let Some(d) = d {
            if out.len() < 3 && !out.iter().any(|(_, o)| o.name == d.name) {
                out.push((why, d));
            }
        }
    };
    if let Some(d) = failed {
        let status = d.rust.as_ref().map_or("", |r| r.status.as_str());
        push(format!("failed in the ride's solve: {status}"), Some(d));
    }
    let stop_drop = |d: &ProblemDump| {
        let n = d.speed_ref.len();
        d.speed_ref[n - 1] / d.speed_ref[n - 2]
    };
    if let Some(d) = by(&stop_drop).filter(|d| stop_drop(d) < 0.5) {
        push(
            format!(
                "ends at a stop, {:.1} -> {:.1} m/s in the last interval",
                d.speed_ref[d.speed_ref.len() - 2],
                d.speed_ref[d.speed_ref.len() - 1]
            ),
            Some(d),
        );
    }
    if let Some(d) = by(&slowest_turn) {
        push(format!("slowest turn, {:.1} m/s", slowest_turn(d)), Some(d));
    }
    if let Some(d) = by(&|d| -tightest(d)) {
        push(
            format!("tightest turn, radius {:.1} m", 1.0 / tightest(d)),
            Some(d),
        );
    }
    out
}
