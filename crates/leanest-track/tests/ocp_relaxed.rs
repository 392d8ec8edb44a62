//! The lateral-weight continuation (`ocp/relaxed.rs`) on a real window:
//! never above the default solve, and a converged minimum of the same
//! problem.

use leanest_track::ocp::dump::ProblemSet;

/// On the Edge 500 slowest turn (`tests/data/edge500_slowest_turn.json`)
/// the continuation's answer converges at the dump's own parameters, its
/// cost is no higher than the default solve's (it keeps the lower of the
/// two), and it spent more iterations (the relaxed stages come on top).
#[test]
fn the_relaxed_solve_keeps_the_lower_minimum_of_a_real_window() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/edge500_slowest_turn.json");
    let text = std::fs::read_to_string(&path).expect("fixture");
    let set: ProblemSet = serde_json::from_str(&text).expect("dump");
    let mut d = set.problems.into_iter().next().expect("one problem");
    d.solve().expect("solve");
    let today = d.rust.clone().expect("solved");
    d.solve_relaxed().expect("relaxed");
    let relaxed = d.rust.clone().expect("solved");
    assert!(today.converged, "{}", today.status);
    assert!(relaxed.converged, "{}", relaxed.status);
    assert!(
        relaxed.cost <= today.cost,
        "{} > {}",
        relaxed.cost,
        today.cost
    );
    assert!(relaxed.iterations > today.iterations);
    // The kept answer's cost is the problem's cost of its trajectory.
    let sol = relaxed.solution.as_ref().expect("trajectory");
    let j = d.cost(sol);
    assert!(
        (j - relaxed.cost).abs() <= 1e-12 * j.abs().max(1.0),
        "{j} {}",
        relaxed.cost
    );
}
