//! A segment's initial state: the balance at its first fix, so a ride that
//! opens inside a corner is not tipped from upright by a countersteer at
//! the steering bound (README "Real recordings", Grattan `acc_lat`).

use leanest_track::ocp::{solve, Params, Track};
use leanest_track::vehicle::motorcycle;

/// A motorcycle segment that opens at 27 m/s inside a steady 110 m corner
/// (0.68 g, Grattan's first fix) keeps `acc_lat` at the corner's `v^2 k`
/// over its first 20 m.
///
/// The start is the model's steady turn (`n = alpha = phi_dot = 0`,
/// `delta_n = k L / delta_max`, `g phi = v^2 delta_n delta_max / L`, the
/// power that holds the speed): an equilibrium of the dynamics on which
/// every stage cost is zero. Only the upright end 300 m on asks for
/// anything else, and the pendulum's unstable mode (`sqrt(m g h / Ix)` =
/// 3.5 rad/s for this preset) carries that back over 11 s as `exp(-39)`. So the solve
/// stays on the equilibrium to its own stopping tolerance, and 0.01 g is
/// loose. From upright the model had to tip the pendulum to 34 deg by
/// countersteering: the steer ran to its bound, `acc_lat` to the preset's
/// 1.75 g, on the far side of zero first.
#[test]
fn a_segment_opening_in_a_corner_starts_at_its_balance() {
    let (v, k) = (27.0, 1.0 / 110.0);
    let p = motorcycle();
    let t = Track::sample(300.0, 1.0, |_| (k, 0.0, v)).unwrap();
    let sol = solve(&t, &p, &mut |_, _| {}).expect("solved");
    let steady = v * v * k;
    let phi0 = steady / p.gravity;
    assert!(
        (sol.roll[0] - phi0).abs() < 1e-12,
        "{} vs {phi0}",
        sol.roll[0]
    );
    assert_eq!(sol.roll_rate[0], 0.0);
    for (s, ay) in sol
        .s
        .iter()
        .zip(&sol.acc_lat)
        .take_while(|(s, _)| **s <= 20.0)
    {
        assert!(
            (ay - steady).abs() < 0.01 * p.gravity,
            "acc_lat {:.3} g at {s} m against {:.3} g",
            ay / p.gravity,
            steady / p.gravity
        );
    }
}

/// After a stop the balance is upright: a segment that starts straight at
/// walking pace starts exactly as before (no roll, no roll rate, no steer,
/// on the path), and one that pulls away into a tight turn leans by only
/// `v^2 k / g`.
#[test]
fn a_start_after_a_stop_is_upright() {
    let p = Params::default();
    let straight = Track::sample(100.0, 0.5, |s| (0.0, 0.0, 2.0 + 0.05 * s)).unwrap();
    let sol = solve(&straight, &p, &mut |_, _| {}).expect("solved");
    assert_eq!(
        (
            sol.n[0],
            sol.alpha[0],
            sol.roll[0],
            sol.roll_rate[0],
            sol.steer[0]
        ),
        (0.0, 0.0, 0.0, 0.0, 0.0)
    );
    // Pulling out of a junction: 2 m/s on a 10 m radius, 2.3 deg.
    let (v, k) = (2.0, 0.1);
    let turn = Track::sample(100.0, 0.5, |_| (k, 0.0, v)).unwrap();
    let sol = solve(&turn, &p, &mut |_, _| {}).expect("solved");
    assert!((sol.roll[0] - v * v * k / p.gravity).abs() < 1e-12);
    assert!(sol.roll[0].atan().to_degrees() < 2.5);
}
