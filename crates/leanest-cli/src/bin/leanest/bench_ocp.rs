//! `leanest bench ocp --against ipopt`: the optimal-control solver against
//! CasADi + IPOPT (`tools/ocp_ipopt.py`) on the same discretised problems
//! (`leanest_track::ocp::{dump, compare}` hold the logic; this builds the
//! problems: a 300 m corner, the first 1 km of the simulated criterium, the
//! first 5 km of the simulated descent, the hardest windows of the real
//! rides).

use std::path::PathBuf;

use crate::progress::Ui;
use anyhow::{bail, Context, Result};
use leanest_eval::bench::gps::simulated_course_fit;
use leanest_io::ride::read_ride;
use leanest_sim::config::SimConfig;
use leanest_track::clothoid::{CourseFitConfig, FitMethod};
use leanest_track::ocp::compare::{self, corner_300m, Row};
use leanest_track::ocp::dump::{capture, ProblemDump};
use leanest_track::ocp::pipeline::{estimate, estimate_with_courses, Courses, GpsMethod};
use leanest_track::ocp::Params;
use leanest_track::ride::{Ride, RideRecord};

/// The general solver compared against.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum Against {
    /// CasADi with IPOPT and MUMPS (`pip install casadi`).
    Ipopt,
}

/// Options of `leanest bench ocp`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The solver to compare against.
    #[arg(long, value_enum, default_value = "ipopt")]
    pub against: Against,
    /// Print JSON instead of a markdown table.
    #[arg(long)]
    pub json: bool,
    /// Where the problem dumps and IPOPT's answers go.
    #[arg(long, default_value = "target/bench-ocp")]
    pub out_dir: PathBuf,
    /// Folder of real rides (FIT, GPX, TCX) whose hardest windows are added.
    #[arg(long, default_value = "../shared/data/rides")]
    pub data: PathBuf,
    /// Also the problems of these dump files (`estimate gps --dump-problem`).
    #[arg(long, value_delimiter = ',')]
    pub add: Vec<PathBuf>,
    /// Only the problems whose name contains one of these.
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// IPOPT's starts: warm (the Rust solver's warm start), cold, rust
    /// (the Rust solution).
    #[arg(long, default_value = "warm,cold")]
    pub starts: String,
    /// IPOPT's iteration limit.
    #[arg(long, default_value_t = 3000)]
    pub max_iter: usize,
    /// The Rust solver's stopping tolerance for the comparison (the
    /// default 1e-3 stops where a step predicts under 0.1 % of J).
    #[arg(long, default_value_t = 1e-3)]
    pub tolerance: f64,
    /// The second Rust solve (columns "tight") finishes the first's
    /// Gauss-Newton solve with second-order (DDP) steps until one
    /// predicts under this fraction of J (`solver.newton_tolerance`).
    #[arg(long, default_value_t = 1e-10)]
    pub tight_tolerance: f64,
    /// Finish the compared Rust solve with second-order (DDP) steps to
    /// this tolerance (`solver.newton_tolerance`; 0, the default, is the
    /// shipped Gauss-Newton stop). With `--starts rust`, IPOPT then
    /// starts from that solution: whether both call it a minimum.
    #[arg(long, default_value_t = 0.0)]
    pub newton_tolerance: f64,
    /// IPOPT's wall-time limit per start, s: a run that reaches it ends
    /// with the status `Maximum_WallTime_Exceeded` and its last iterate,
    /// so every row is produced (0: no limit).
    #[arg(long, default_value_t = 600.0)]
    pub max_wall_s: f64,
    /// IPOPT's `bound_push` and `bound_frac` (and its slacks'). Its
    /// default 1e-2 moves a start at a solution (`--starts rust`) by up
    /// to 1e-2 in every penalty slack; 1e-10 keeps it there.
    #[arg(long)]
    pub bound_push: Option<f64>,
    /// IPOPT's initial barrier parameter (its default 0.1 when not
    /// given). Started at a solution (`--starts rust`), 1e-9 keeps the
    /// barrier from pushing the iterate off it before the first step.
    #[arg(long)]
    pub mu_init: Option<f64>,
    /// Rust solves per problem; the fastest is timed.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
    /// Seed of the simulated rides.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Solve ours (and "ours tight") with the lateral-weight continuation
    /// as a third path, the lower answer kept (`ocp/relaxed.rs`; several
    /// times the iterations, not what the GPS pipeline runs). The rows'
    /// `rust_status` then ends in " (relaxed)".
    #[arg(long)]
    pub relaxed: bool,
}

/// The first window of `scenario` (seed `seed`) solved in windows of
/// `km` with no overlap: the first `km` of the ride as the pipeline states it.
fn simulated(scenario: &str, seed: u64, km: f64) -> Result<ProblemDump> {
    let sc = leanest_sim::scenario::find(scenario).context("unknown scenario")?;
    let cfg = SimConfig::for_scenario(sc);
    let sim = leanest_sim::ride::simulate(sc, &cfg, seed, 10.0, &mut |_| {})?;
    let col = |n: &str| sim.column(n).with_context(|| format!("no column {n}"));
    let (t, lat, lon, alt, gs, course) = (
        col("t")?,
        col("lat")?,
        col("lon")?,
        col("alt")?,
        col("gnss_speed")?,
        col("course")?,
    );
    let rows: Vec<usize> = (0..t.len())
        .filter(|&i| lat[i].is_finite() && lon[i].is_finite())
        .collect();
    let raw = rows
        .iter()
        .map(|&i| RideRecord {
            alt: alt[i].is_finite().then_some(alt[i]),
            speed: gs[i].is_finite().then_some(gs[i]),
            ..RideRecord::at(t[i], lat[i], lon[i])
        })
        .collect();
    let ride = Ride::from_records(scenario, raw, vec![])?;
    let course: Vec<f64> = rows.iter().map(|&i| course[i]).collect();
    let mut p = Params::default();
    p.solver.window = 1000.0 * km;
    p.solver.window_overlap = 0.0;
    let courses = Courses {
        course: &course,
        config: simulated_course_fit(&cfg, &CourseFitConfig::default()),
    };
    let (est, problems) = capture(|| {
        estimate_with_courses(
            &ride,
            courses,
            GpsMethod::Ocp,
            FitMethod::default(),
            0.5,
            &p,
            &mut |_, _| {},
        )
    });
    est?;
    let mut d = problems
        .into_iter()
        .next()
        .context("the pipeline solved no window")?;
    let got = d.mesh * (d.curvature.len() - 1) as f64;
    if got > 1000.0 * km + 1.0 {
        bail!("{scenario}: first window {got:.0} m, over {km} km");
    }
    // A ride (or its first segment) shorter than `km` is taken whole.
    d.name = format!("{scenario} seed {seed}, first {:.2} km", got / 1000.0);
    Ok(d)
}

/// Every window of every ride in `dir`, solved as `estimate gps` does.
fn real_windows(dir: &std::path::Path, ui: &Ui, json: bool) -> Result<Vec<ProblemDump>> {
    let mut out = Vec::new();
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let e = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            ["fit", "gpx", "tcx"].contains(&e.to_ascii_lowercase().as_str())
        })
        .collect();
    files.sort();
    for f in files {
        let Ok(ride) = read_ride(&f) else {
            ui.tell(&format!("{}: not readable, skipped", f.display()), json);
            continue;
        };
        let p = Params::default();
        let course = ride.courses();
        let (est, problems) = capture(|| {
            if course.iter().any(|c| c.is_finite()) {
                let courses = Courses {
                    course: &course,
                    config: CourseFitConfig::default(),
                };
                estimate_with_courses(
                    &ride,
                    courses,
                    GpsMethod::Ocp,
                    FitMethod::default(),
                    0.5,
                    &p,
                    &mut |_, _| {},
                )
            } else {
                estimate(
                    &ride,
                    GpsMethod::Ocp,
                    FitMethod::default(),
                    0.5,
                    &p,
                    &mut |_, _| {},
                )
            }
        });
        if let Err(e) = est {
            ui.tell(&format!("{}: {e}, skipped", f.display()), json);
            continue;
        }
        let name = f
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned());
        for mut d in problems {
            d.name = format!("{name} {}", d.name);
            out.push(d);
        }
    }
    Ok(out)
}

/// Run the benchmark.
pub fn run(args: Args, ui: Ui) -> Result<()> {
    let Against::Ipopt = args.against;
    let casadi = compare::casadi_available()?;
    std::fs::create_dir_all(&args.out_dir)?;
    let mut problems = vec![ProblemDump::from_track(
        "corner 300 m",
        &corner_300m(0.5)?,
        &Params::default(),
    )];
    problems.push(simulated("bicycle-criterium", args.seed, 1.0)?);
    problems.push(simulated("bicycle-descent", args.seed, 5.0)?);
    if args.data.is_dir() {
        let windows = real_windows(&args.data, &ui, args.json)?;
        let picked = compare::hardest_windows(&windows);
        for (why, d) in picked {
            let mut d = d.clone();
            d.name = format!("{} ({why})", d.name);
            problems.push(d);
        }
    } else {
        ui.tell(
            &format!("no rides in {}: real windows skipped", args.data.display()),
            args.json,
        );
    }
    for f in &args.add {
        let text =
            std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))?;
        let set: leanest_track::ocp::dump::ProblemSet =
            serde_json::from_str(&text).with_context(|| format!("{}", f.display()))?;
        let file = f
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned());
        problems.extend(set.problems.into_iter().map(|mut d| {
            d.name = format!("{file} {}", d.name);
            d
        }));
    }
    problems
        .retain(|d| args.only.is_empty() || args.only.iter().any(|o| d.name.contains(o.as_str())));
    let mut rows: Vec<Row> = Vec::new();
    for (i, d) in problems.iter_mut().enumerate() {
        d.params.solver.tolerance = args.tolerance;
        d.params.solver.newton_tolerance = args.newton_tolerance;
        d.params.solver.newton_iterations = d.params.solver.newton_iterations.max(1000);
        d.params.solver.max_iterations = d.params.solver.max_iterations.max(1000);
        // The fastest of `repeat` solves (the machine may be shared).
        let mut best: Option<f64> = None;
        for _ in 0..args.repeat.max(1) {
            if args.relaxed {
                d.solve_relaxed()?;
            } else {
                d.solve()?;
            }
            let t = d.rust.as_ref().context("solved")?.solve_s;
            best = Some(best.map_or(t, |b: f64| b.min(t)));
        }
        if let (Some(r), Some(b)) = (d.rust.as_mut(), best) {
            r.solve_s = b;
        }
        let r = d.rust.as_ref().context("solved")?;
        ui.tell(
            &format!(
                "{}: ours {} in {} iterations, J = {:.10}, {:.3} s; IPOPT (casadi {casadi})...",
                d.name, r.status, r.iterations, r.cost, r.solve_s
            ),
            args.json,
        );
        let dump = args.out_dir.join(format!("problem-{i}.json"));
        let out = args.out_dir.join(format!("ipopt-{i}.json"));
        let max_iter = args.max_iter.to_string();
        let mu_init = args.mu_init.map(|m| m.to_string());
        let bound_push = args.bound_push.map(|m| m.to_string());
        let max_wall = args.max_wall_s.to_string();
        let mut script_args = vec!["--starts", &args.starts, "--max-iter", &max_iter];
        if let Some(m) = &mu_init {
            script_args.extend(["--mu-init", m.as_str()]);
        }
        if let Some(b) = &bound_push {
            script_args.extend(["--bound-push", b.as_str()]);
        }
        if args.max_wall_s > 0.0 {
            script_args.extend(["--max-wall-time", max_wall.as_str()]);
        }
        let answer = compare::run_ipopt(std::slice::from_ref(d), &dump, &out, &script_args)?;
        let a = answer.problems.first().context("no answer")?;
        let mut got = compare::compare(d, a);
        // The same problem finished with second-order steps to a tight
        // tolerance: how far the shipped stopping test stops from the
        // local minimum it is in.
        let mut tight = d.clone();
        tight.params.solver.newton_tolerance = args.tight_tolerance;
        tight.params.solver.newton_iterations = 1000;
        if args.relaxed {
            tight.solve_relaxed()?;
        } else {
            tight.solve()?;
        }
        compare::with_tight(&mut got, tight.rust.as_ref().context("solved")?);
        // Ours from each of IPOPT's answers: whether that answer is a
        // minimum ours stays in (the compared solve's settings, always the
        // plain solve: from IPOPT's answer the continuation is not run).
        for row in &mut got {
            let Some(run) = a.runs.get(&row.start) else {
                continue;
            };
            let mut from = d.clone();
            from.warm_start = run.solution.clone();
            // A bad answer (IPOPT stopped at its wall-time cap, say) must
            // not cost the other rows: its failure is this row's status.
            match from.solve() {
                Ok(()) => compare::with_from_ipopt(row, from.rust.as_ref().context("solved")?),
                Err(e) => row.from_ipopt_status = format!("failed: {e:#}"),
            }
        }
        rows.extend(got);
    }
    // The rows say how ours was solved, so a relaxed run's table and JSON
    // are not taken for the default's.
    if args.relaxed {
        for row in &mut rows {
            row.rust_status.push_str(" (relaxed)");
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        print!("{}", compare::table(&rows));
    }
    Ok(())
}
