//! A stand-in for the drive torque when a car's CAN does not carry it
//! (comma2k19, most OBD loggers), from the longitudinal accelerometer.
//!
//! Every slope method but `accel` takes the wheel torque `Tf` as its known
//! input (Jaballah et al.): the speed then tells how much of `Tf` went into
//! climbing. Without `Tf` the slope is NOT observable from wheel speeds:
//! `Me v' = Tf/Re - D(v) - M g (sin sigma + Crr cos sigma)` has two
//! unknowns. Two substitutes suggest themselves:
//!
//! * `Tf = Re (M v' + D + Crr M g)` from the measured speed is circular: put
//!   into the cascade it gives `sin sigma = 0` whatever the road (the
//!   slope's share of `v'` is attributed to the engine). Refused.
//! * The accelerometer is a force sensor. On the sprung body it reads
//!   `ax_s = v' + g sin sigma` (gravity is the only force it does not
//!   feel), so the tyre force net of drag and rolling resistance is
//!   `Fx - D - Crr M g cos sigma = M ax_s`, and
//!
//!   `Tf = Re (M ax_s + D(v) + Crr M g) + 4 Jw v'/Re`
//!
//!   (the last term spins up the wheels; `v'` there, the central difference
//!   of the speed over +-[`HALF_WINDOW`] s, is 3 % of the total at most and
//!   cancels against the observer's own `v'` estimate). With it the cascade's
//!   step 3 gives `s = (ax_s - v'_hat)/g + Crr`, i.e. `sigma = asin((ax_s -
//!   v'_hat)/g)` up to `Crr (1 - cos sigma)`: the accelerometer-minus-wheel
//!   inclinometer, with the sliding-mode observer as the differentiator of
//!   the wheel speed. The sliding-mode machinery stays meaningful (finite-
//!   time convergence, chattering against accuracy, fault handling); what is
//!   lost is the paper's independence from the accelerometer: the slope now
//!   carries the accelerometer's errors (mounting pitch, suspension pitch
//!   `k_p ax`, bias) like the `accel` baseline does, and the Kalman
//!   baseline's mass state is no longer observable (the stand-in scales with
//!   the assumed mass). The bank estimators never needed the torque.

use leanest_core::observer::CarModel;

/// Half-window of the speed's central difference, s.
pub const HALF_WINDOW: f64 = 0.1;

/// The torque stand-in at every sample (module docs): `t` (s), speed (m/s)
/// and `acc_x` (m/s^2, body); NaN where an input is missing.
pub fn from_accelerometer(t: &[f64], speed: &[f64], acc_x: &[f64], model: &CarModel) -> Vec<f64> {
    let n = t.len().min(speed.len()).min(acc_x.len());
    let re = model.wheel_radius;
    let spin = 4.0 * model.wheel_inertia / re;
    let (mut lo, mut hi) = (0usize, 0usize);
    (0..n)
        .map(|k| {
            while t[k] - t[lo] > HALF_WINDOW || !speed[lo].is_finite() && lo < k {
                lo += 1;
            }
            hi = hi.max(k);
            while hi + 1 < n && t[hi + 1] - t[k] <= HALF_WINDOW && speed[hi + 1].is_finite() {
                hi += 1;
            }
            let dv = if hi > lo && t[hi] > t[lo] {
                (speed[hi] - speed[lo]) / (t[hi] - t[lo])
            } else {
                0.0
            };
            let v = speed[k];
            let force = model.mass * acc_x[k]
                + model.drag(v)
                + model.rolling_resistance * model.mass * leanest_core::G;
            re * force + spin * dv
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_climb_gives_the_torque_that_holds_speed() {
        let m = leanest_sim::car::CarParams::bmw_320i().model();
        let slope: f64 = 0.05;
        let g = leanest_core::G;
        let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
        let v = vec![20.0; 100];
        let ax = vec![g * slope.sin(); 100];
        let tq = from_accelerometer(&t, &v, &ax, &m);
        let want =
            m.wheel_radius * (m.drag(20.0) + m.mass * g * (slope.sin() + m.rolling_resistance));
        assert!(
            tq.iter().all(|x| (x - want).abs() < 1e-9 * want),
            "{} vs {want}",
            tq[50]
        );
    }
}
