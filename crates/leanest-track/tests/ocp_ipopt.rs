//! The Rust solver's problem as CasADi states it (`tools/ocp_ipopt.py`):
//! the NLP's cost at the Rust solution is the Rust cost to 1e-9, and on
//! the 300 m corner IPOPT reaches the same optimum. Skipped, with the
//! reason printed, when the Python interpreter cannot import casadi,
//! unless CI said it installed it (`.ci/run` sets
//! `LEANEST_EXPECT_CASADI=1` under `CI=true`): then they fail.

use leanest_track::ocp::compare::{casadi_available, compare, corner_300m, run_ipopt};
use leanest_track::ocp::dump::ProblemDump;
use leanest_track::ocp::model::PHI;
use leanest_track::ocp::Params;

fn corner() -> ProblemDump {
    let track = corner_300m(0.5).expect("track");
    let mut d = ProblemDump::from_track("corner 300 m", &track, &Params::default());
    d.solve().expect("solve");
    d
}

/// Whether casadi can be used; prints why not, and panics if CI installed
/// it and it still cannot be imported.
fn casadi_or_skip() -> bool {
    match casadi_available() {
        Ok(_) => true,
        Err(why) => {
            let ci = std::env::var("CI").is_ok_and(|v| v == "true");
            let expected = std::env::var("LEANEST_EXPECT_CASADI").is_ok_and(|v| v == "1");
            assert!(
                !(ci && expected),
                "CI installed casadi, yet it cannot be used: {why}"
            );
            println!("skipped: {why}");
            false
        }
    }
}

fn tmp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("leanest-ocp-ipopt-{}-{name}", std::process::id()))
}

#[test]
fn python_cost_is_the_rust_cost() {
    if !casadi_or_skip() {
        return;
    }
    // A rider on a grade, off the path and pedalling hard enough that the
    // penalties are active: every term of the cost is exercised.
    let track = leanest_track::ocp::Track::sample(150.0, 0.5, |s| {
        (if s > 50.0 { -0.04 } else { 0.0 }, 0.03, 11.0)
    })
    .expect("track");
    let mut hilly = ProblemDump::from_track("grade", &track, &Params::default());
    hilly.solve().expect("solve");
    let problems = vec![corner(), hilly];
    let out = run_ipopt(
        &problems,
        &tmp("check.json"),
        &tmp("check-out.json"),
        &["--check"],
    )
    .expect("script");
    assert_eq!(out.problems.len(), 2);
    for (d, r) in problems.iter().zip(&out.problems) {
        let rust = d.rust.as_ref().expect("solved");
        assert!(rust.converged, "{}: {}", d.name, rust.status);
        let c = &r.check;
        let rel = c.rel_diff.expect("checked");
        println!(
            "{}: rust {} python {:?} rel {rel:.2e} defect {:?}",
            d.name, rust.cost, c.python_cost, c.max_defect
        );
        assert!(rel <= 1e-9, "{}: {c:?}", d.name);
        assert!(c.max_defect.expect("defect") <= 1e-9, "{}: {c:?}", d.name);
        // And at the warm start, which is not the solution.
        let ws = c.warm_start_cost.expect("warm");
        let rws = d.cost(&d.warm_start);
        assert!(
            (ws - rws).abs() <= 1e-9 * rws.abs(),
            "{}: warm start {ws} vs {rws}",
            d.name
        );
    }
}

/// IPOPT on the 300 m corner from the Rust solver's warm start, a short
/// run (CI's budget): whatever iterate it reaches, its objective there is
/// the Rust cost function's value (the two costs agree off the solution
/// too), its dynamics hold, and the comparison row is complete. Whether it
/// reaches the optimum is `bench ocp`'s question (README).
#[test]
fn ipopt_runs_on_the_corner_and_its_cost_is_ours() {
    if !casadi_or_skip() {
        return;
    }
    let d = corner();
    let out = run_ipopt(
        std::slice::from_ref(&d),
        &tmp("corner.json"),
        &tmp("corner-out.json"),
        &["--starts", "warm", "--max-iter", "60"],
    )
    .expect("script");
    let rows = compare(&d, &out.problems[0]);
    assert_eq!(rows.len(), 1);
    let r = &rows[0];
    println!("{r:?}");
    assert!(r.ipopt_cost.is_finite() && r.ipopt_iterations > 0, "{r:?}");
    let rel = (r.ipopt_cost - r.ipopt_cost_by_rust).abs() / r.ipopt_cost.abs();
    assert!(
        rel <= 1e-9,
        "IPOPT's objective {} vs ours {} at its iterate",
        r.ipopt_cost,
        r.ipopt_cost_by_rust
    );
    assert!(r.cost_check_rel <= 1e-9, "{r:?}");
    assert!(
        r.max_roll_diff_deg.is_finite() && r.max_speed_diff.is_finite(),
        "{r:?}"
    );
}

/// The 300 m corner solved by ours to its local minimum (the second-order
/// finish, `newton_tolerance` 1e-10) and IPOPT started there with its
/// barrier and bound push nearly off: what this checks is that IPOPT,
/// iterating from our point, finds it satisfies its KKT conditions (1e-8)
/// and stays, not that IPOPT finds this minimum from its own start (from
/// other starts the two can end in different local minima; README). A
/// neighbouring minimum is 4e-4 lower and 0.16 deg of roll away (below),
/// so the bounds are the gap this run sees with a margin of about 50x on
/// the cost (measured 2.0e-11 relative, 12 IPOPT iterations) and 20x on
/// the roll (4.4e-5 deg), far inside that neighbour.
#[test]
fn ipopt_started_at_our_corner_minimum_stays_there() {
    if !casadi_or_skip() {
        return;
    }
    let track = corner_300m(0.5).expect("track");
    let mut p = Params::default();
    p.solver.newton_tolerance = 1e-10;
    let mut d = ProblemDump::from_track("corner 300 m", &track, &p);
    d.solve().expect("solve");
    assert!(d.rust.as_ref().expect("solved").converged);
    let out = run_ipopt(
        std::slice::from_ref(&d),
        &tmp("corner-min.json"),
        &tmp("corner-min-out.json"),
        // IPOPT's default barrier start (0.1) pushes the iterate off the
        // solution it starts at (into a neighbouring minimum 0.8 % lower,
        // 1.1 deg of roll away): a start at a solution needs a small one.
        // So does its bound push (default 1e-2 on every penalty slack):
        // along the arc the rider holds the power on the no-pedalling cap,
        // 1e-6 past it, and a slack pushed 1e-2 into the interior leaves
        // for a neighbouring minimum 4e-4 lower, 0.16 deg of roll away.
        &[
            "--starts",
            "rust",
            "--max-iter",
            "200",
            "--mu-init",
            "1e-9",
            "--bound-push",
            "1e-10",
        ],
    )
    .expect("script");
    let rows = compare(&d, &out.problems[0]);
    let r = &rows[0];
    println!("{r:?}");
    assert_eq!(r.ipopt_status, "Solve_Succeeded", "{r:?}");
    assert!(r.ipopt_iterations > 0, "IPOPT did not iterate: {r:?}");
    assert!(r.rel_cost_diff.abs() <= 1e-9, "{r:?}");
    assert!(r.max_roll_diff_deg <= 1e-3, "{r:?}");
}

/// The slowest turn of the shared Edge 500 ride (window 52, the 100 m
/// through its 20-deg corner, `tests/data/edge500_slowest_turn.json`, cut
/// from `estimate gps --dump-problem` with `x_0` our solution's state
/// there), where IPOPT started at our solution used to end 4.7 % lower
/// (issue 17). Not a stop short of a minimum, but two minima of the same
/// problem, each confirmed by the other solver:
///
/// - Started at our minimum with its bounds' push small (`--bound-push`;
///   IPOPT's default 1e-2 moves every penalty slack, which start at
///   `max(0, z)`, on their bounds, by up to 1e-2), IPOPT converges where
///   it starts: cost to 1e-6 relative, roll to 0.01 deg.
/// - With the default push it leaves for a lower minimum (the rider
///   straightens up for a moment to get under the no-pedalling cap and
///   pedal sooner), and ours started from IPOPT's answer stays in it to
///   the same tolerances.
#[test]
fn both_minima_of_the_edge500_slowest_turn_are_minima_of_both() {
    if !casadi_or_skip() {
        return;
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/edge500_slowest_turn.json");
    let text = std::fs::read_to_string(&path).expect("fixture");
    let set: leanest_track::ocp::dump::ProblemSet = serde_json::from_str(&text).expect("dump");
    let mut d = set.problems.into_iter().next().expect("one problem");
    d.params.solver.newton_tolerance = 1e-10;
    d.params.solver.newton_iterations = 1000;
    d.solve().expect("solve");
    let ours = d.rust.clone().expect("solved");
    assert!(ours.converged, "{}", ours.status);
    let run = |name: &str, extra: &[&str]| {
        let mut args = vec!["--starts", "rust", "--max-iter", "300", "--mu-init", "1e-9"];
        args.extend_from_slice(extra);
        let out = run_ipopt(
            std::slice::from_ref(&d),
            &tmp(&format!("{name}.json")),
            &tmp(&format!("{name}-out.json")),
            &args,
        )
        .expect("script");
        let p = out.problems.into_iter().next().expect("answer");
        let rows = compare(&d, &p);
        (rows[0].clone(), p.runs["rust"].solution.clone())
    };
    let (kept, _) = run("e500-kept", &["--bound-push", "1e-10"]);
    println!("kept: {kept:?}");
    assert_eq!(kept.ipopt_status, "Solve_Succeeded", "{kept:?}");
    assert!(kept.rel_cost_diff.abs() <= 1e-6, "{kept:?}");
    assert!(kept.max_roll_diff_deg <= 0.01, "{kept:?}");

    let (moved, answer) = run("e500-moved", &[]);
    println!("moved: {moved:?}");
    assert_eq!(moved.ipopt_status, "Solve_Succeeded", "{moved:?}");
    // Not above ours: both are minima, IPOPT's start is ours perturbed.
    assert!(moved.rel_cost_diff <= 1e-6, "{moved:?}");
    let mut from = d.clone();
    from.warm_start = answer;
    from.solve().expect("solve");
    let back = from.rust.expect("solved");
    assert!(back.converged, "{}", back.status);
    let rel = (back.cost - moved.ipopt_cost).abs() / moved.ipopt_cost;
    assert!(
        rel <= 1e-6,
        "ours from IPOPT's answer {} vs {}",
        back.cost,
        moved.ipopt_cost
    );
    let roll = back
        .solution
        .as_ref()
        .expect("solution")
        .xs
        .iter()
        .zip(&from.warm_start.xs)
        .map(|(a, b)| (a[PHI] - b[PHI]).abs().to_degrees())
        .fold(0.0, f64::max);
    assert!(roll <= 0.01, "roll {roll} deg from IPOPT's answer");
}
