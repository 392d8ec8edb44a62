//! Our OCP solver alone on dumped problems, timed (issue 17's speed, with
//! no IPOPT run; diagnostic, not part of any bench).
//!
//! ```text
//! cargo run --release -p leanest-track --example ocp_time -- [--relaxed] [--repeat N] DUMP.json ...
//! ```
//!
//! solves the first problem of each dump (`bench ocp` writes
//! `OUT_DIR/problem-I.json`) from its warm start `N` times (default 5), as
//! `bench ocp` does (`ProblemDump::solve`, or `solve_relaxed` with
//! `--relaxed`), and prints one line per problem: status, iterations, the
//! cost to 13 digits, the wall time's minimum, median and maximum over the
//! repeats, and the first solve's work (sweeps and rollouts with their
//! time, `ocp::work`). Every repeat must give the same cost and iterations
//! (the solver is deterministic); a repeat that does not is reported.

use leanest_track::ocp::dump::{ProblemDump, ProblemSet};
use leanest_track::ocp::work::measure;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// The first problem of a dump file.
fn read_dump(path: &str) -> Res<ProblemDump> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let set: ProblemSet = serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))?;
    Ok(set
        .problems
        .into_iter()
        .next()
        .ok_or_else(|| format!("{path}: no problem"))?)
}

fn main() -> Res<()> {
    let usage = "usage: ocp_time [--relaxed] [--repeat N] DUMP.json ...";
    let mut relaxed = false;
    let mut repeat = 5usize;
    let mut files = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--relaxed" => relaxed = true,
            "--repeat" => {
                let n = args.next().ok_or(usage)?;
                repeat = n.parse().map_err(|e| format!("--repeat {n:?}: {e}"))?;
                if repeat == 0 {
                    return Err("--repeat must be at least 1".into());
                }
            }
            _ => files.push(a),
        }
    }
    if files.is_empty() {
        return Err(usage.into());
    }
    println!(
        "| problem | status | it | J | wall ms min / median / max | sweeps (ms) | rollouts (ms) |"
    );
    println!("|---|---|---:|---:|---|---|---|");
    for f in &files {
        let mut d = read_dump(f)?;
        let mut walls = Vec::with_capacity(repeat);
        let mut first = None;
        for _ in 0..repeat {
            let (res, w) = measure(|| {
                if relaxed {
                    d.solve_relaxed()
                } else {
                    d.solve()
                }
            });
            res?;
            let r = d.rust.as_ref().ok_or("no solve stored")?;
            walls.push(r.solve_s * 1e3);
            let key = (r.status.clone(), r.iterations, r.cost.to_bits());
            match &first {
                None => first = Some((key, w)),
                Some((k, _)) if *k != key => {
                    eprintln!("{}: a repeat differs: {key:?} vs {k:?}", d.name)
                }
                Some(_) => {}
            }
        }
        walls.sort_by(f64::total_cmp);
        let ((status, it, cost), w) = first.ok_or("no repeat")?;
        println!(
            "| {} | {status} | {it} | {:.12e} | {:.1} / {:.1} / {:.1} | {} ({:.1}) | {} ({:.1}) |",
            d.name,
            f64::from_bits(cost),
            walls[0],
            walls[walls.len() / 2],
            walls[walls.len() - 1],
            w.sweeps,
            w.sweep_time.as_secs_f64() * 1e3,
            w.rollouts,
            w.rollout_time.as_secs_f64() * 1e3,
        );
    }
    Ok(())
}
