//! Checks shared by the simulator's physics and population test binaries.

use leanest_core::kinematics::{attitude_rates, wrap_pi, Attitude, Body};
use leanest_sim::ride::SimulatedRide;

fn col<'a>(r: &'a SimulatedRide, name: &str) -> &'a [f64] {
    r.column(name).unwrap_or_else(|| panic!("column {name}"))
}

/// The attitude that RK4 integration of the error-free body rates
/// (`gyro_*_ref`) through the attitude kinematics reaches, against the true
/// attitude (`roll_ref`, `pitch_ref`, `yaw_ref`): the worst difference, rad.
///
/// RK4 with step `2h` uses samples `k, k+1, k+2` as its stage points. The
/// simulator's rates are central differences of the attitude on its fine
/// grid, whose `O(dt_fine^2)` errors telescope along the integration, so
/// only RK4's `O(h^4)` remains: far below 0.05 deg at 100 Hz and above.
pub fn attitude_error(r: &SimulatedRide) -> f64 {
    let (t, wx, wy, wz) = (
        col(r, "t"),
        col(r, "gyro_x_ref"),
        col(r, "gyro_y_ref"),
        col(r, "gyro_z_ref"),
    );
    let (roll, pitch, yaw) = (col(r, "roll_ref"), col(r, "pitch_ref"), col(r, "yaw_ref"));
    let w = |k: usize| Body {
        x: wx[k],
        y: wy[k],
        z: wz[k],
    };
    let f = |a: [f64; 3], w: Body| {
        let r = attitude_rates(
            Attitude {
                roll: a[0],
                pitch: a[1],
                yaw: a[2],
            },
            w,
        );
        [r.roll, r.pitch, r.yaw]
    };
    let add =
        |a: [f64; 3], d: [f64; 3], h: f64| [a[0] + h * d[0], a[1] + h * d[1], a[2] + h * d[2]];
    let mut a = [roll[0], pitch[0], yaw[0]];
    let (mut worst, mut k) = (0.0f64, 0);
    while k + 2 < t.len() {
        let h = t[k + 2] - t[k];
        let k1 = f(a, w(k));
        let k2 = f(add(a, k1, h / 2.0), w(k + 1));
        let k3 = f(add(a, k2, h / 2.0), w(k + 1));
        let k4 = f(add(a, k3, h), w(k + 2));
        for i in 0..3 {
            a[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        k += 2;
        let err = [a[0] - roll[k], a[1] - pitch[k], wrap_pi(a[2] - yaw[k])];
        worst = err.iter().fold(worst, |m, e| m.max(e.abs()));
    }
    worst
}
