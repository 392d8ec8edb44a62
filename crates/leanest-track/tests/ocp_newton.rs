//! The Newton finish of the OCP solver (ocp::solver, step 3): on the
//! 300 m corner it ends at a stationary point of the cost, below where
//! Gauss-Newton alone stops.

use leanest_track::ocp::compare::corner_300m;
use leanest_track::ocp::{solve, Params};

#[test]
fn newton_finishes_at_a_stationary_point() {
    let track = corner_300m(0.5).expect("track");
    let mut p = Params::default();
    p.solver.newton_tolerance = 1e-10;
    // One start: from the steady and the cap-free start the two solves
    // may keep different minima (ocp::starts), and this compares the
    // stops of one path.
    p.solver.cap_free_start = false;
    let mut costs = Vec::new();
    let sol = solve(&track, &p, &mut |it, j| costs.push((it, j))).expect("solved");
    let c = sol.convergence;
    println!("{c:?}");
    assert!(c.converged);
    assert!(c.predicted_decrease <= 1e-10 * c.cost, "{c:?}");
    let gn_only = Params {
        solver: leanest_track::ocp::SolverSettings {
            newton_tolerance: 0.0,
            ..p.solver
        },
        ..p
    };
    let g = solve(&track, &gn_only, &mut |_, _| {})
        .expect("solved")
        .convergence;
    println!("GN only: {g:?}");
    // Gauss-Newton stops where its step predicts under 1e-3 J; the
    // second-order steps go on down to the stationary point.
    assert!(c.cost <= g.cost, "{} vs {}", c.cost, g.cost);
    assert!(c.kkt_residual <= 1e-3 * g.kkt_residual, "{c:?} vs {g:?}");
    // Within the second-order step budget (the stop was the test, not it).
    assert!(c.iterations < g.iterations + p.solver.newton_iterations);
}
