//! Which local minimum the OCP solver reaches on a dumped problem, and from
//! which path (diagnostic for issue 17; not part of any bench).
//!
//! ```text
//! cargo run --release -p leanest-track --example ocp_basin -- \
//!     DUMP.json [IPOPT.json] [FROM_M TO_M] [CHAIN ...]
//! ```
//!
//! solves the first problem of the dump (`bench ocp` writes
//! `OUT_DIR/problem-0.json`) from its warm start, once as it stands and
//! once along each chain of parameter changes (each stage warm-started
//! from the last, then a re-solve at the dump's own parameters from the
//! chain's answer). It prints the costs, the cost per 100 m with its speed
//! and lateral terms' shares (the stage cost with that term's scale
//! infinite drops it), and the speed, roll and lateral offset every 10 m
//! between FROM_M and TO_M, beside IPOPT's answer (the `warm` run of a
//! `tools/ocp_ipopt.py -o` file) when given.
//!
//! A chain is `;`-separated stages of `,`-separated `key=value`: `pen`
//! (penalty rho), `lat`, `spd`, `steer` (the weights' scales), `band` and
//! `roll` (the cap's width and roll, deg), `vscale` (the warm start's
//! speed times this), `tol`, `ntol` (the Gauss-Newton and Newton stops),
//! `direct`, `maxit` (iteration limits), `cf` (cap-free start, 0/1).
//! `OCP_BASIN_STAGES=1` also prints every stage's answer;
//! `OCP_BASIN_RELAXED=1` also solves the dump as
//! `ProblemDump::solve_relaxed` does (today's starts and the lateral-weight
//! continuation, the lower kept; `ocp/relaxed.rs`);
//! `OCP_BASIN_OUT=FILE` writes the last chain's re-solved problem as a
//! dump whose Rust solution IPOPT can start from (`--starts rust`).

use leanest_track::ocp::compare::IpoptOutput;
use leanest_track::ocp::cost::stage;
use leanest_track::ocp::dump::{ProblemDump, ProblemSet, Trajectory};
use leanest_track::ocp::model::{N, PHI, V};
use leanest_track::ocp::work::{measure, Work};

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// One chain stage's `key=value` changes applied to `d`.
fn apply(d: &mut ProblemDump, stage: &str) -> Res<()> {
    for kv in stage.split(',').filter(|s| !s.is_empty()) {
        let (k, v) = kv
            .split_once('=')
            .ok_or_else(|| format!("stage {stage:?}: {kv:?} is not key=value"))?;
        let v: f64 = v
            .parse()
            .map_err(|e| format!("stage {stage:?}: {kv:?}: {e}"))?;
        let w = &mut d.params.weights;
        match k {
            "pen" => w.penalty = v,
            "lat" => w.lateral = v,
            "spd" => w.speed = v,
            "steer" => w.steer_rate = v,
            "band" => d.params.no_pedal_width = v.to_radians(),
            "tol" => d.params.solver.tolerance = v,
            "direct" => d.params.solver.direct_iterations = v as usize,
            "maxit" => d.params.solver.max_iterations = v as usize,
            "cf" => d.params.solver.cap_free_start = v != 0.0,
            "ntol" => {
                d.params.solver.newton_tolerance = v;
                d.params.solver.newton_iterations = 1000;
            }
            "roll" => d.params.no_pedal_roll = v.to_radians(),
            "vscale" => {
                for x in d.warm_start.xs.iter_mut().skip(1) {
                    x[V] *= v;
                }
            }
            _ => return Err(format!("stage {stage:?}: unknown key {k:?}").into()),
        }
    }
    Ok(())
}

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

/// The `warm` run's answer of the first problem of an IPOPT output file.
fn read_ipopt(path: &str) -> Res<Trajectory> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let o: IpoptOutput = serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))?;
    let run = o
        .problems
        .first()
        .and_then(|p| p.runs.get("warm"))
        .ok_or_else(|| format!("{path}: no warm run"))?;
    Ok(run.solution.clone())
}

/// The solver work of one solve, on one line: solves started (diverged),
/// sweeps and rollouts with their node counts and seconds.
fn work_line(w: &Work) -> String {
    format!(
        "solves {} ({} diverged), sweeps {} ({} nodes, {:.2} s), rollouts {} ({} nodes, {:.2} s)",
        w.solves,
        w.diverged,
        w.sweeps,
        w.sweep_nodes,
        w.sweep_time.as_secs_f64(),
        w.rollouts,
        w.rollout_nodes,
        w.rollout_time.as_secs_f64()
    )
}

/// At most `n` characters of `s`.
fn clip(s: &str, n: usize) -> String {
    s.chars().take(n).collect()
}

fn main() -> Res<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let base = read_dump(
        args.first()
            .ok_or("usage: ocp_basin DUMP.json [IPOPT.json] [FROM_M TO_M] [CHAIN ...]")?,
    )?;
    let ipopt = match args.get(1).filter(|a| a.ends_with(".json")) {
        Some(f) => Some(read_ipopt(f)?),
        None => None,
    };
    let rest: Vec<&String> = args
        .iter()
        .skip(if ipopt.is_some() { 2 } else { 1 })
        .collect();
    let from: f64 = rest.first().and_then(|s| s.parse().ok()).unwrap_or(700.0);
    let to: f64 = rest.get(1).and_then(|s| s.parse().ok()).unwrap_or(1050.0);
    let variants: Vec<&String> = rest.iter().skip(2).copied().collect();
    let mut profiles: Vec<(String, Trajectory)> = Vec::new();
    if let Some(t) = &ipopt {
        println!("ipopt warm: J = {:.9}", base.cost(t));
        profiles.push(("ipopt".into(), t.clone()));
    }
    let chains: Vec<String> = std::iter::once(String::new())
        .chain(variants.iter().map(|s| s.to_string()))
        .collect();
    for chain in &chains {
        let mut d = base.clone();
        let mut its = 0;
        let t0 = std::time::Instant::now();
        let stages: Vec<&str> = chain.split(';').filter(|s| !s.is_empty()).collect();
        for st in &stages {
            apply(&mut d, st)?;
            let (res, w) = measure(|| d.solve());
            res?;
            let r = d.rust.as_ref().ok_or("no solve")?;
            its += r.iterations;
            println!(
                "  [{chain}] stage {st}: {} J = {:.9}, {} it, {:.2} s; {}",
                r.status,
                r.cost,
                r.iterations,
                r.solve_s,
                work_line(&w)
            );
            if let Some(s) = &r.solution {
                d.warm_start = s.clone();
                if std::env::var_os("OCP_BASIN_STAGES").is_some() {
                    profiles.push((format!("<{st}>"), s.clone()));
                }
            }
        }
        let mut fin = base.clone();
        fin.warm_start = d.warm_start.clone();
        let (res, w) = measure(|| fin.solve());
        res?;
        let r = fin.rust.as_ref().ok_or("no solve")?;
        its += r.iterations;
        println!(
            "[{chain}] final: {} J = {:.9}, {} iterations ({} in it), {:.2} s ({:.2} s in it); {}",
            r.status,
            r.cost,
            its,
            r.iterations,
            t0.elapsed().as_secs_f64(),
            r.solve_s,
            work_line(&w)
        );
        if let Some(s) = &r.solution {
            profiles.push((format!("[{chain}]"), s.clone()));
        }
        // The last chain's answer as a dump with it as the Rust solution,
        // for `tools/ocp_ipopt.py --starts rust` (IPOPT started there).
        if let Ok(out) = std::env::var("OCP_BASIN_OUT") {
            let set = ProblemSet::new(vec![fin.clone()]);
            std::fs::write(&out, serde_json::to_string(&set)?)
                .map_err(|e| format!("{out}: {e}"))?;
        }
    }
    if std::env::var("OCP_BASIN_RELAXED").is_ok_and(|v| v == "1") {
        let mut d = base.clone();
        let t0 = std::time::Instant::now();
        let (res, w) = measure(|| d.solve_relaxed());
        res?;
        let r = d.rust.as_ref().ok_or("no solve")?;
        println!(
            "[relaxed] final: {} J = {:.9}, {} iterations, {:.2} s; {}",
            r.status,
            r.cost,
            r.iterations,
            t0.elapsed().as_secs_f64(),
            work_line(&w)
        );
        if let Some(s) = &r.solution {
            profiles.push(("[relaxed]".into(), s.clone()));
        }
    }
    // Cost per 100 m, and the speed and lateral terms' shares (the stage
    // cost with that term's scale infinite drops the term).
    let track = base.track();
    let bins = |t: &Trajectory, drop: &str| -> Vec<f64> {
        let mut p = base.params;
        match drop {
            "speed" => p.weights.speed = f64::INFINITY,
            "lateral" => p.weights.lateral = f64::INFINITY,
            _ => {}
        }
        let (xs, us) = t.vectors();
        let mut b = vec![0.0; (track.intervals() as f64 * track.mesh / 100.0).ceil() as usize];
        for (k, u) in us.iter().enumerate() {
            let iv = track.interval(k);
            let c = stage(&xs[k], u, &iv.start, base.speed_ref[k], iv.h, &p, false).cost;
            b[((k as f64 * track.mesh) / 100.0) as usize] += c;
        }
        b
    };
    println!("per 100 m: J (speed term, lateral term)");
    for (n, t) in &profiles {
        let (a, s, l) = (bins(t, ""), bins(t, "speed"), bins(t, "lateral"));
        print!("{:>16}", clip(n, 16));
        for i in 0..a.len() {
            print!(" {:5.2}({:4.2},{:4.2})", a[i], a[i] - s[i], a[i] - l[i]);
        }
        println!();
    }
    let h = base.mesh;
    let step = ((10.0 / h).round() as usize).max(1);
    print!("{:>7} {:>6}", "s", "vref");
    for (n, _) in &profiles {
        print!(" | {:>14}", clip(n, 14));
    }
    println!("\n{:>14} {}", "", " | v, phi deg, n".repeat(profiles.len()));
    let k0 = (from / h) as usize;
    let k1 = ((to / h) as usize).min(base.curvature.len() - 1);
    for k in (k0..=k1).step_by(step) {
        print!("{:7.0} {:6.2}", k as f64 * h, base.speed_ref[k]);
        for (_, t) in &profiles {
            let x = t.xs[k];
            print!(" | {:5.2} {:5.1} {:5.2}", x[V], x[PHI].to_degrees(), x[N]);
        }
        println!();
    }
    Ok(())
}
