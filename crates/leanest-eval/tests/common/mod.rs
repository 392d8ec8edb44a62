//! Helpers shared by the IMU integration tests.

use leanest_sim::ride::SimulatedRide;

/// RMSE (rad) of `est` rows `(t, roll, _)` against `roll_ref` after 10 s.
pub fn rmse_after_warmup(r: &SimulatedRide, est: &[[f64; 3]]) -> f64 {
    let (t, truth) = (r.column("t").unwrap(), r.column("roll_ref").unwrap());
    let t0 = t[0] + 10.0;
    let (mut sum, mut n) = (0.0, 0usize);
    for (e, (&tk, &phi)) in est.iter().zip(t.iter().zip(truth)) {
        assert_eq!(e[0], tk);
        if tk >= t0 {
            sum += (e[1] - phi).powi(2);
            n += 1;
        }
    }
    (sum / n as f64).sqrt()
}
