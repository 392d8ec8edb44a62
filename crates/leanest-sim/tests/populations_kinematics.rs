//! Populations (issue 20): every family is kinematically consistent.

mod common;
mod populations_common;

use common::attitude_error;
use leanest_core::kinematics::{body_to_world, Attitude, Body};
use leanest_core::G;
use leanest_sim::population::{FAMILIES, TUNE_SEEDS};
use leanest_sim::ride::SimulatedRide;
use leanest_sim::road::Road;
use populations_common::col;

// ---------------------------------------------------------------- kinematics

/// Where the road's tangent has a kink in its second derivative, and how
/// big: `(s, J)` with `J` the jump of `|d''|`, from the curvature knots (the
/// jump of `kappa'` between clothoid segments), the slope's smoothstep knots
/// (`sigma'' = +-6 delta / L^2` at a segment's ends) and both ends of the
/// unevenness' fade-in (`w''` steps by `6 / fade^2` times the sum).
fn tangent_kinks(road: &Road) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let rate = |w: &[(f64, f64)]| {
        if w[1].0 > w[0].0 {
            (w[1].1 - w[0].1) / (w[1].0 - w[0].0)
        } else {
            0.0
        }
    };
    let k = road.curvature_profile().knots();
    for i in 0..k.len() {
        let left = if i >= 1 { rate(&k[i - 1..=i]) } else { 0.0 };
        let right = if i + 1 < k.len() {
            rate(&k[i..=i + 1])
        } else {
            0.0
        };
        out.push((k[i].0, (right - left).abs()));
    }
    let sk = road.slope_profile().knots();
    let curv = |w: &[(f64, f64)]| {
        let l = w[1].0 - w[0].0;
        if l > 0.0 {
            6.0 * (w[1].1 - w[0].1).abs() / (l * l)
        } else {
            0.0
        }
    };
    for i in 0..sk.len() {
        let left = if i >= 1 { curv(&sk[i - 1..=i]) } else { 0.0 };
        let right = if i + 1 < sk.len() {
            curv(&sk[i..=i + 1])
        } else {
            0.0
        };
        out.push((sk[i].0, left + right));
    }
    if let Some(u) = road.unevenness() {
        let sum: f64 = u.waves.iter().map(|w| 2.0 * w.1).sum();
        let j = 6.0 / (u.fade * u.fade) * sum;
        out.push((u.start, j));
        out.push((u.start + u.fade, j));
    }
    out
}

/// Error-free accelerometers against the central second difference of the
/// mounting point's position `p + R r`, both as world-frame accelerations.
///
/// The second difference is a triangle-weighted mean of the true
/// acceleration over `[t - h, t + h]`:
/// `D2 p(t) = int (1 - |tau|/h) p''(t + tau) dtau / h`. So it lies within the
/// range that `p''` takes on the stencil. Where `p''` is monotone between
/// samples that range is spanned by the three samples, and the curvature of
/// `p''` between samples adds at most `h^2/8 |p''''|`: about 1.3e-4 m/s^2 for
/// a 2 Hz, 0.6 degree roll oscillation at a 1 m lever arm at 500 Hz, hence a
/// slack of 1e-3 m/s^2.
///
/// The road's positions come from Simpson's rule on a 1 m grid plus one
/// partial Simpson step from the last grid point, exact for cubics. In a
/// grid cell that holds a kink of jump `J` in the tangent's second
/// derivative, the partial step errs by up to `J (1 m)^3 / 324` (a truncated
/// parabola, worst with the kink a third of the way into the step), which the
/// second difference turns into up to `4 J / 324 / h^2`: samples whose
/// stencil lies within a metre of such a kink get that slack too.
///
/// Known discretisations of the simulator get their own slack, or samples
/// are left out:
///
/// - the rider's roll oscillation fades in with `min(v / 5, 1)`
///   (motion.rs): where the speed crosses 5 m/s the roll rate steps by up to
///   `amp |a| / 5`, an impulse in the mounting point's acceleration of area
///   `|r| amp |a| / 5`, which the second difference spreads as at most
///   `1/h` of it and the simulator's central-difference angular
///   acceleration as `1/(2h)`: slack `1.5 |r| amp |a| / (5 h)`;
/// - coming to rest, the drive (drive.rs) ends the last step at zero speed
///   with whatever deceleration that takes, then reports zero: the samples
///   whose stencil holds the onset of a standstill are left out;
/// - the first and last two samples, where the simulator's rates and angular
///   accelerations are one-sided differences.
///
/// Returns the worst excess over the bound and the fraction of samples
/// within 1e-3 m/s^2 of the sample itself.
fn accelerometer_excess(r: &SimulatedRide, road: &Road, lever: [f64; 3], amp: f64) -> (f64, f64) {
    let (v, al) = (col(r, "speed_ref"), col(r, "acc_long_ref"));
    let (wx, wy, wz) = (
        col(r, "gyro_x_ref"),
        col(r, "gyro_y_ref"),
        col(r, "gyro_z_ref"),
    );
    let arm = lever.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (t, pn, pe, pd) = (
        col(r, "t"),
        col(r, "pos_n_ref"),
        col(r, "pos_e_ref"),
        col(r, "pos_d_ref"),
    );
    let dist = col(r, "distance_ref");
    let (roll, pitch, yaw) = (col(r, "roll_ref"), col(r, "pitch_ref"), col(r, "yaw_ref"));
    let (ax, ay, az) = (
        col(r, "acc_x_ref"),
        col(r, "acc_y_ref"),
        col(r, "acc_z_ref"),
    );
    let kinks = tangent_kinks(road);
    let att = |k: usize| Attitude {
        roll: roll[k],
        pitch: pitch[k],
        yaw: yaw[k],
    };
    let mount = |k: usize| {
        let m = body_to_world(att(k), Body::from_array(lever));
        [pn[k] + m.n, pe[k] + m.e, pd[k] + m.d]
    };
    // The accelerometer's specific force back in the world, plus gravity.
    let acc = |k: usize| {
        let a = body_to_world(
            att(k),
            Body {
                x: ax[k],
                y: ay[k],
                z: az[k],
            },
        );
        [a.n, a.e, a.d + G]
    };
    let (mut worst, mut good) = (0.0f64, 0usize);
    for k in 2..t.len() - 2 {
        let h = t[k + 1] - t[k];
        let (s_lo, s_hi) = (dist[k - 1] - 1.0, dist[k + 1] + 1.0);
        let j: f64 = kinks
            .iter()
            .filter(|&&(s, _)| s >= s_lo && s <= s_hi)
            .map(|&(_, j)| j)
            .sum();
        let mut slack = 1e-3 + 4.0 * j / 324.0 / (h * h);
        // The simulator's angular acceleration is a central difference of
        // the body rates, off by `h^2/6 |w'''|` (w''' from five samples).
        let w3 = [wx, wy, wz]
            .iter()
            .map(|w| {
                (w[k + 2] - 2.0 * w[k + 1] + 2.0 * w[k - 1] - w[k - 2]).abs() / (2.0 * h * h * h)
            })
            .fold(0.0, f64::max);
        slack += arm * h * h / 6.0 * w3;
        // Crossing a grid point, the partial Simpson step's error
        // `-u^5 d''''/2880` (`u` metres into the cell) restarts from zero:
        // its rate jumps by `5 v |d''''| / 2880`, which the second
        // difference turns into `5 v |d''''| / (2880 h)` (`d''''` from a
        // five-point fourth difference at 0.5 m).
        if dist[k - 1].floor() != dist[k + 1].floor() {
            let s = dist[k];
            let q = 0.5;
            let d4 = [0usize, 1, 2]
                .iter()
                .map(|&i| {
                    let c = |x: f64| {
                        let d = road.tangent(x);
                        [d.n, d.e, d.d][i]
                    };
                    (c(s + 2.0 * q) - 4.0 * c(s + q) + 6.0 * c(s) - 4.0 * c(s - q) + c(s - 2.0 * q))
                        .abs()
                        / q.powi(4)
                })
                .fold(0.0, f64::max);
            slack += 5.0 * v[k] * d4 / (2880.0 * h);
        }
        let win = &v[k - 2..=k + 2];
        let (vlo, vhi) = (
            win.iter().copied().fold(f64::INFINITY, f64::min),
            win.iter().copied().fold(0.0, f64::max),
        );
        if vlo <= 5.0 && vhi >= 5.0 {
            let a = al[k - 2..=k + 2].iter().fold(0.0f64, |m, x| m.max(x.abs()));
            slack += 1.5 * arm * amp * a / (5.0 * h);
        }
        if (k - 2..=k + 2).any(|i| v[i] == 0.0) && (k - 2..=k + 2).any(|i| v[i] > 0.0) {
            continue;
        }
        let (p0, p1, p2) = (mount(k - 1), mount(k), mount(k + 1));
        let (a0, a1, a2) = (acc(k - 1), acc(k), acc(k + 1));
        let mut near = true;
        for i in 0..3 {
            let d2 = (p0[i] - 2.0 * p1[i] + p2[i]) / (h * h);
            let spread = (a0[i] - a1[i]).abs().max((a2[i] - a1[i]).abs());
            let err = (d2 - a1[i]).abs();
            worst = worst.max(err - spread - slack);
            near &= err < 1e-3;
        }
        good += near as usize;
    }
    (worst, good as f64 / (t.len() - 4) as f64)
}

#[test]
fn every_family_is_kinematically_consistent() {
    for f in FAMILIES {
        let d = f.draw(TUNE_SEEDS.start);
        let r = d
            .simulate(500.0, &mut |_| {})
            .unwrap_or_else(|e| panic!("{}: {e}", f.name));
        let att = attitude_error(&r).to_degrees();
        let (excess, near) = accelerometer_excess(
            &r,
            &d.course.road,
            d.config.sensors.mount.imu_lever_arm,
            d.config.rider.roll_oscillation_deg.to_radians(),
        );
        println!(
            "{:20} attitude {:.5} deg, accel excess {:.2e} m/s^2, {:.4} within 1e-3",
            f.name, att, excess, near
        );
        assert!(att < 0.05, "{}: attitude error {att:.4} deg", f.name);
        assert!(
            excess <= 0.0,
            "{}: accelerometer off by {excess:.3e} m/s^2 beyond the stencil bound",
            f.name
        );
        // roll_cog_ref is the machine's roll plus the body-lean share.
        let (roll, cog) = (col(&r, "roll_ref"), col(&r, "roll_cog_ref"));
        let beta = d.config.rider.body_lean_deg.to_radians() * d.config.rider.body_lean_share;
        assert!(roll
            .iter()
            .zip(cog)
            .all(|(a, b)| (b - a).abs() <= beta.abs() + 1e-12));
    }
}
