//! The windowed solve ([`leanest_track::ocp::window`]): it reproduces the
//! whole-ride optimum, converges on long rides, and its time per km.

use leanest_track::ocp::integrate::step;
use leanest_track::ocp::model::{Control, State, ALPHA, DELTA, N, PHI, PHI_DOT, POWER, V};
use leanest_track::ocp::window::{solve_windowed, WindowedSolve};
use leanest_track::ocp::{solve, Params, Solution, Track};

fn whole(track: &Track, p: &Params) -> Solution {
    let mut p = *p;
    p.solver.window = 0.0;
    solve(track, &p, &mut |_, _| {}).unwrap_or_else(|e| panic!("whole ride: {e}"))
}

fn windowed(track: &Track, p: &Params) -> WindowedSolve {
    solve_windowed(track, p, &mut |_, _| {}).unwrap_or_else(|e| panic!("windowed: {e}"))
}

fn rms_diff(a: &[f64], b: &[f64]) -> f64 {
    let ss: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    (ss / a.len() as f64).sqrt()
}

/// On 3 km of the synthetic road (three windows) the stitched solution is
/// the whole-ride optimum up to the solvers' tolerance: the truncation
/// error `exp(-D / l)` (module docs; D = 200 m, l tens of metres) is below
/// 1e-3 of the signal, so what remains is that each solve stops when a
/// further step would gain under 0.1 % of the cost. The roll is the
/// estimate, 0.1 deg RMS is a tenth of the roll RMSE differences that
/// matter on the simulated rides (docs/methods.md section 2), and the corners lean 10-40
/// deg. The stitched trajectory is a feasible whole-ride trajectory, so its
/// cost cannot be below the optimum, which the whole-ride iterate is within
/// its tolerance (1e-3 J) of; and it is above by no more than that tolerance
/// per window plus the truncation.
///
/// The no-pedalling rule is moved out of reach (80 deg): with it the
/// problem is nonconvex (the power bound depends on the roll) and the two
/// solves may settle in different local minima at a corner, which is no
/// windowing error (measured: at ~1410 m the roll differs by up to 20 deg,
/// and the windowed cost is the lower, 178.9 against 184.6).
#[test]
fn windowed_matches_the_whole_ride() {
    let track = Track::synthetic(3000.0, 0.5).unwrap();
    let p = Params {
        no_pedal_roll: 80f64.to_radians(),
        ..Params::default()
    };
    let w = windowed(&track, &p);
    assert_eq!(w.windows.len(), 3);
    let one = whole(&track, &p);
    let win = &w.solution;
    assert!(win.convergence.converged && one.convergence.converged);
    assert_eq!(win.roll.len(), one.roll.len());
    let roll = rms_diff(&win.roll, &one.roll).to_degrees();
    let roll_max = win
        .roll
        .iter()
        .zip(&one.roll)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        .to_degrees();
    let speed = rms_diff(&win.speed, &one.speed);
    let (jw, j1) = (win.convergence.cost, one.convergence.cost);
    println!(
        "roll diff RMS {roll:.4} deg, max {roll_max:.4} deg; speed diff RMS {speed:.4} m/s; \
         J windowed {jw:.6} whole {j1:.6} (ratio {:.6}); iterations {} vs {}",
        jw / j1,
        win.convergence.iterations,
        one.convergence.iterations
    );
    assert!(roll < 0.1, "roll differs by {roll} deg RMS");
    let tol = p.solver.tolerance;
    assert!(jw >= j1 * (1.0 - 2.0 * tol), "J {jw} < {j1}");
    assert!(jw <= j1 * (1.0 + 4.0 * tol), "J {jw} >> {j1}");
}

/// 10 km converges window by window, each window in about the iterations
/// of a 1 km ride (by the continuation over the cap 28 whole-ride
/// iterations at 1 km, 96 at 10 km).
#[test]
fn ten_km_converges() {
    let track = Track::synthetic(10_000.0, 0.5).unwrap();
    let w = windowed(&track, &Params::default());
    assert_eq!(w.windows.len(), 10);
    assert!(w.solution.convergence.converged);
    assert!(w.windows.iter().all(|x| x.convergence.converged));
    let worst = w.worst().map_or(0, |x| x.convergence.iterations);
    let total: usize = w.windows.iter().map(|x| x.convergence.iterations).sum();
    assert_eq!(total, w.solution.convergence.iterations);
    println!("10 km: {total} iterations, worst window {worst}");
    assert!(worst < 96, "worst window {worst} iterations");
    assert_eq!(w.solution.roll.len(), track.curvature.len());
    // The stitched ride is dynamically exact across the window boundaries:
    // the next window starts from the previous one's state there.
    let state = |k: usize| {
        let s = &w.solution;
        let mut x = State::zeros();
        x[N] = s.n[k];
        x[ALPHA] = s.alpha[k];
        x[V] = s.speed[k];
        x[PHI] = s.roll[k];
        x[PHI_DOT] = s.roll_rate[k];
        x[DELTA] = s.steer[k];
        x[POWER] = s.power[k];
        x
    };
    for x in &w.windows[1..] {
        let k = (x.start / track.mesh).round() as usize;
        let u = Control::new(w.solution.steer_rate[k - 1], w.solution.power_rate[k - 1]);
        let next = step(
            &state(k - 1),
            &u,
            &track.interval(k - 1),
            &Params::default(),
        );
        let gap = (next - state(k)).abs().max();
        assert!(gap < 1e-9, "state jumps by {gap} at {} m", x.start);
    }
}

/// CPU seconds this thread has run (Linux schedstat, ns), if available.
fn cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Timing table (`cargo test --release -p leanest-track --test ocp_window
/// -- --ignored --nocapture scaling_table`; `OCP_KMS=1,3,10` picks the
/// lengths): CPU seconds and the stitched cost J per length.
#[test]
#[ignore]
fn scaling_table() {
    let mut p = Params::default();
    // OCP_WINDOW=W,D overrides the window and overlap (m) for comparisons.
    let env = std::env::var("OCP_WINDOW").unwrap_or_default();
    let wd: Vec<f64> = env.split(',').filter_map(|x| x.parse().ok()).collect();
    if let [w, d] = wd[..] {
        (p.solver.window, p.solver.window_overlap) = (w, d);
    }
    // OCP_DIRECT=N sets the direct solve's iteration budget (0: the
    // continuation only, the solver before it).
    if let Some(n) = std::env::var("OCP_DIRECT")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        p.solver.direct_iterations = n;
    }
    let kms: Vec<f64> = std::env::var("OCP_KMS")
        .unwrap_or_default()
        .split(',')
        .filter_map(|x| x.parse().ok())
        .collect();
    let kms = if kms.is_empty() {
        vec![1.0, 3.0, 10.0, 30.0, 100.0]
    } else {
        kms
    };
    println!("| km | nodes | windows | iterations | worst window | converged | CPU s | s/km | J |");
    println!("|---:|---:|---:|---:|---:|---|---:|---:|---:|");
    for km in kms {
        let track = Track::synthetic(km * 1000.0, 0.5).unwrap();
        let t0 = cpu_seconds();
        let w = windowed(&track, &p);
        let cpu = match (t0, cpu_seconds()) {
            (Some(a), Some(b)) => b - a,
            _ => f64::NAN,
        };
        let c = w.solution.convergence;
        println!(
            "| {km} | {} | {} | {} | {} | {} | {cpu:.2} | {:.3} | {:.2} |",
            track.curvature.len(),
            w.windows.len(),
            c.iterations,
            w.worst().map_or(0, |x| x.convergence.iterations),
            c.converged,
            cpu / km,
            c.cost
        );
    }
}

/// The stitching error against the overlap D (module docs: it decays like
/// `exp(-D / l)` until the solvers' tolerance floors it), printed
/// (`-- --ignored --nocapture overlap_decay`).
#[test]
#[ignore]
fn overlap_decay() {
    let track = Track::synthetic(3000.0, 0.5).unwrap();
    let mut p = Params {
        no_pedal_roll: 80f64.to_radians(),
        ..Params::default()
    };
    p.solver.tolerance = 1e-6;
    // OCP_WINDOW=W sets the window (m).
    if let Some(w) = std::env::var("OCP_WINDOW")
        .ok()
        .and_then(|v| v.parse().ok())
    {
        p.solver.window = w;
    }
    let one = whole(&track, &p);
    println!("| overlap m | roll diff RMS deg | roll diff max deg | speed diff RMS m/s |");
    println!("|---:|---:|---:|---:|");
    for d in [0.0, 10.0, 25.0, 50.0, 100.0, 150.0, 200.0] {
        p.solver.window_overlap = d;
        let w = windowed(&track, &p).solution;
        let max = w
            .roll
            .iter()
            .zip(&one.roll)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!(
            "| {d} | {:.5} | {:.5} | {:.5} |",
            rms_diff(&w.roll, &one.roll).to_degrees(),
            max.to_degrees(),
            rms_diff(&w.speed, &one.speed)
        );
    }
}

/// The solution against a stored one (`OCP_REF=DIR`), or stored
/// (`OCP_DUMP=DIR`): the final cost J and the roll on the 3 and 10 km
/// synthetic roads (`-- --ignored --nocapture equivalence`), to check that a
/// change to the solver keeps the optimum (J within 1e-3 relative, the roll
/// within a few hundredths of a degree RMS: what the 1e-3 tolerance allows).
#[test]
#[ignore]
fn equivalence() {
    let dump = std::env::var("OCP_DUMP").ok();
    let reference = std::env::var("OCP_REF").ok();
    for km in [3.0, 10.0] {
        let track = Track::synthetic(km * 1000.0, 0.5).unwrap();
        let w = windowed(&track, &Params::default());
        let s = &w.solution;
        let name = format!("ocp-{km}km.txt");
        if let Some(dir) = &dump {
            let mut text = format!("{:.17e}\n", s.convergence.cost);
            for r in &s.roll {
                text.push_str(&format!("{r:.17e}\n"));
            }
            std::fs::write(std::path::Path::new(dir).join(&name), text).unwrap();
        }
        let Some(dir) = &reference else {
            println!("{km} km: J {:.6}", s.convergence.cost);
            continue;
        };
        let text = std::fs::read_to_string(std::path::Path::new(dir).join(&name)).unwrap();
        let vals: Vec<f64> = text.lines().map(|l| l.parse().unwrap()).collect();
        let (j_ref, roll_ref) = (vals[0], &vals[1..]);
        let rms = rms_diff(&s.roll, roll_ref).to_degrees();
        let max = s
            .roll
            .iter()
            .zip(roll_ref)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            .to_degrees();
        println!(
            "{km} km: J {:.6} ref {j_ref:.6} (rel {:+.2e}); roll diff RMS {rms:.4} deg, max {max:.4} deg; iterations {}",
            s.convergence.cost,
            s.convergence.cost / j_ref - 1.0,
            s.convergence.iterations
        );
    }
}

/// A stalled direct solve falls back to the continuation from the same
/// guess: with one direct iteration allowed (too few on 1 km of the
/// synthetic road, which needs about a dozen) the answer is the
/// continuation's alone (`direct_iterations = 0`), node for node, and
/// costs that one iteration more (from the one start: the cap-free
/// second start would stall once more).
#[test]
fn stalled_direct_solve_falls_back_to_the_continuation() {
    let track = Track::synthetic(1000.0, 0.5).unwrap();
    let with = |direct_iterations: usize| {
        let mut p = Params::default();
        p.solver.direct_iterations = direct_iterations;
        p.solver.cap_free_start = false;
        windowed(&track, &p).solution
    };
    let (cont, stalled, direct) = (with(0), with(1), with(40));
    assert!(cont.convergence.converged && stalled.convergence.converged);
    assert_eq!(stalled.roll, cont.roll);
    assert_eq!(stalled.power, cont.power);
    assert_eq!(
        stalled.convergence.iterations,
        cont.convergence.iterations + 1
    );
    // The direct solve converges here, in fewer iterations.
    assert!(direct.convergence.converged);
    assert!(direct.convergence.iterations < cont.convergence.iterations);
}

/// A stretch no rider can take (a 1.1 m radius at 20 m/s, 36 g, entered
/// without a transition) makes every attempt at its window diverge; the
/// windowed solve halves that window down to `MIN_RETRY_WINDOW`, gives the
/// failing half the steady state, flags it, and solves the rest of the
/// ride, whose roll away from the stretch matches a solve of a ride
/// without it.
#[test]
fn an_impossible_stretch_falls_back_and_the_rest_is_solved() {
    use leanest_track::ocp::window::MIN_RETRY_WINDOW;
    let bad = 1450.0..1460.0;
    let ride = |with_bad: bool| {
        let mut t = Track::synthetic(3000.0, 0.5).unwrap();
        for k in 0..t.curvature.len() {
            if with_bad && bad.contains(&t.s(k)) {
                t.curvature[k] = 0.9;
                t.speed[k] = 20.0;
            }
        }
        t
    };
    let p = Params::default();
    let w = windowed(&ride(true), &p);
    let falls: Vec<_> = w.fallbacks().collect();
    assert!(!falls.is_empty(), "{:?}", w.windows);
    for f in &falls {
        assert!(
            f.keep_end - f.start <= 2.0 * MIN_RETRY_WINDOW + 1.0 && f.retries > 0,
            "{f:?}"
        );
        assert!(f.start <= bad.end && f.end >= bad.start, "{f:?}");
    }
    // The nodes flagged are those of the fallback windows, nothing else.
    let track = ride(true);
    for (k, &ok) in w.ocp.iter().enumerate() {
        let s = track.s(k);
        let in_fall = falls.iter().any(|f| s >= f.start && s < f.keep_end);
        assert_eq!(ok, !in_fall, "node {k} at {s} m");
    }
    assert!(w.into_result().is_err(), "a fallback is no full solve");
    // Away from the stretch (the windows before it, and 300 m after the
    // fallback ends, beyond the pendulum's settling length) the roll is
    // that of the ride without it.
    let w = windowed(&ride(true), &p);
    let clean = windowed(&ride(false), &p);
    let fall_end = w.fallbacks().map(|f| f.keep_end).fold(0.0, f64::max);
    let first_window_end = w.windows[0].keep_end;
    let (mut before, mut after) = (0.0f64, 0.0f64);
    for k in 0..track.curvature.len() {
        let s = track.s(k);
        let d = (w.solution.roll[k] - clean.solution.roll[k])
            .abs()
            .to_degrees();
        if s < first_window_end.min(bad.start - 300.0) {
            before = before.max(d);
        } else if s > fall_end + 300.0 && s < 2800.0 {
            after = after.max(d);
        }
    }
    println!("max roll difference: before {before:.3} deg, after {after:.3} deg");
    assert!(before < 0.1, "{before}");
    assert!(after < 0.5, "{after}");
}

/// With a window that is halved and a half that falls back, the last arc
/// length reported as reached is still the ride's end (the pipeline's
/// progress, which keeps the largest report, ends at 1).
#[test]
fn reached_reports_end_at_the_ride_end() {
    use leanest_track::ocp::window::solve_windowed_reporting;
    let mut t = Track::synthetic(1500.0, 0.5).unwrap();
    for k in 0..t.curvature.len() {
        if (700.0..710.0).contains(&t.s(k)) {
            t.curvature[k] = 0.9;
            t.speed[k] = 20.0;
        }
    }
    let mut reached = Vec::new();
    let w = solve_windowed_reporting(&t, &Params::default(), &mut |_, _| {}, &mut |s| {
        reached.push(s)
    })
    .expect("solve");
    assert!(w.fallbacks().count() > 0);
    let end = t.s(t.intervals());
    assert!(
        (reached.last().copied().unwrap_or(0.0) - end).abs() < 1e-9,
        "{reached:?}"
    );
}
