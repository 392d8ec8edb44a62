//! The rotation from a phone's axes (x right, y up the screen, z out of the
//! screen) to the vehicle's body axes FRD, given or estimated from the ride.
//!
//! Estimation, for a phone fixed to a two-wheeler (or any vehicle whose
//! specific force stays in its plane of symmetry):
//! 1. down: `z_b = -mean(f) / |mean(f)|`. Over a ride the specific force of
//!    a leaning two-wheeler points along its body `-z` at every instant of a
//!    coordinated turn, and the mean kinematic acceleration of a ride that
//!    starts and ends at rest is near zero, so the mean is along `-z_b`.
//! 2. forward axis: the roll rate dominates the pitch rate of a two-wheeler,
//!    so the principal axis of the low-passed angular rate projected on the
//!    plane normal to `z_b` is `±x_b` (2x2 covariance `S`, principal angle
//!    `θ = ½ atan2(2 S_12, S_11 - S_22)`).
//! 3. its sign: forward is where the specific force points when GNSS speed
//!    grows: `x_b · Σ f_h(t) dv/dt > 0`.
//! 4. `y_b = z_b × x_b` (right-handed FRD).
//!
//! Checks reported, not enforced: the angle between step 2's axis and the
//! direction `Σ f_h dv/dt` alone, and the correlation of the body yaw rate
//! with the GNSS course rate, which is positive only if the accelerometer
//! sign convention (hence `z_b`) is right.

use super::PresetError;

/// Rotation phone -> body: row `i` is body axis `i` (x forward, y right,
/// z down) in phone coordinates, so `v_body = R v_phone`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Mount {
    /// `R`, rows = body axes in phone coordinates.
    pub rows: [[f64; 3]; 3],
}

/// How the mounting was found and how well the data agree with it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MountEstimate {
    /// Nearest signed phone axes for body x, y, z (e.g. `-y,-x,-z`).
    pub nearest_axes: String,
    /// Angle between the mounting and that nearest axis permutation, deg.
    pub off_axis_deg: f64,
    /// Ratio of the two principal rate variances of step 2 (large: a clear
    /// roll axis); `None` when the mounting was given.
    pub roll_axis_ratio: Option<f64>,
    /// Angle between the roll-axis forward and the acceleration-only
    /// forward `Σ f_h dv/dt`, deg.
    pub forward_check_deg: Option<f64>,
    /// Correlation of body yaw rate and GNSS course rate above 2 m/s.
    pub yaw_course_correlation: Option<f64>,
    /// True when the rotation came from `--mount` rather than the data.
    pub given: bool,
}

use super::vec3::{add, cross, dot, scale, unit, V3};

const AXES: [&str; 3] = ["x", "y", "z"];

impl Mount {
    /// Parse three signed phone axes for body x, y, z, e.g. `-y,-x,-z`
    /// (phone screen up, top of the phone towards the rider). The result
    /// must be a proper rotation (determinant +1).
    pub fn from_axes(text: &str) -> Result<Self, PresetError> {
        let bad = |reason: &str| PresetError::MountSpec {
            text: text.to_string(),
            reason: reason.to_string(),
        };
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if parts.len() != 3 {
            return Err(bad("expected three comma-separated axes"));
        }
        let mut rows = [[0.0; 3]; 3];
        for (row, p) in rows.iter_mut().zip(&parts) {
            let (sign, name) = match p.strip_prefix('-') {
                Some(n) => (-1.0, n),
                None => (1.0, p.strip_prefix('+').unwrap_or(p)),
            };
            let Some(k) = AXES.iter().position(|a| a.eq_ignore_ascii_case(name)) else {
                return Err(bad(&format!(
                    "'{p}' is not one of x, y, z with an optional sign"
                )));
            };
            row[k] = sign;
        }
        let det = dot(rows[0], cross(rows[1], rows[2]));
        if (det - 1.0).abs() > 1e-9 {
            return Err(bad(if det.abs() < 0.5 {
                "an axis is used twice"
            } else {
                "that is a mirror image (left-handed); flip the sign of one axis"
            }));
        }
        Ok(Self { rows })
    }

    /// `v_body = R v_phone`.
    pub fn to_body(&self, v: V3) -> V3 {
        [
            dot(self.rows[0], v),
            dot(self.rows[1], v),
            dot(self.rows[2], v),
        ]
    }

    /// Nearest signed-axes text and the largest angle, deg, between a body
    /// axis and its nearest phone axis.
    pub fn nearest_axes(&self) -> (String, f64) {
        let mut names = Vec::new();
        let mut worst: f64 = 0.0;
        for r in &self.rows {
            let k = (0..3)
                .max_by(|&a, &b| r[a].abs().total_cmp(&r[b].abs()))
                .unwrap_or(0);
            let sign = if r[k] < 0.0 { "-" } else { "" };
            names.push(format!("{sign}{}", AXES[k]));
            worst = worst.max(r[k].abs().min(1.0).acos().to_degrees());
        }
        (names.join(","), worst)
    }

    /// The estimate record of a given (not estimated) mounting.
    pub fn given(&self) -> MountEstimate {
        let (nearest_axes, off_axis_deg) = self.nearest_axes();
        MountEstimate {
            nearest_axes,
            off_axis_deg,
            roll_axis_ratio: None,
            forward_check_deg: None,
            yaw_course_correlation: None,
            given: true,
        }
    }
}

/// First-order low-pass `y += (x - y) dt / (tau + dt)` over irregular `t`.
fn low_pass(t: &[f64], x: &[V3], tau: f64) -> Vec<V3> {
    let mut y = x.first().copied().unwrap_or([0.0; 3]);
    let mut out = Vec::with_capacity(x.len());
    for (k, &v) in x.iter().enumerate() {
        let dt = if k == 0 { 0.0 } else { t[k] - t[k - 1] };
        let a = dt / (tau + dt);
        y = add(y, scale(add(v, scale(y, -1.0)), a));
        out.push(y);
    }
    out
}

/// Central difference of `y` over `t`; NaN where a neighbour is missing.
pub(crate) fn derivative(t: &[f64], y: &[f64]) -> Vec<f64> {
    (0..y.len())
        .map(|k| {
            if k == 0 || k + 1 >= y.len() {
                return f64::NAN;
            }
            (y[k + 1] - y[k - 1]) / (t[k + 1] - t[k - 1])
        })
        .collect()
}

fn correlation(a: &[f64], b: &[f64]) -> Option<f64> {
    let pairs: Vec<(f64, f64)> = a
        .iter()
        .zip(b)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(&x, &y)| (x, y))
        .collect();
    if pairs.len() < 10 {
        return None;
    }
    let n = pairs.len() as f64;
    let (ma, mb) = pairs
        .iter()
        .fold((0.0, 0.0), |(s, r), (x, y)| (s + x / n, r + y / n));
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in &pairs {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    (saa > 0.0 && sbb > 0.0).then(|| sab / (saa * sbb).sqrt())
}

/// Down in the device's axes from the mean specific force of `f`: refused
/// unless its magnitude is about 1 g (`what` names the likely cause for
/// the user).
fn mean_down(f: &[V3], what: &str) -> Result<V3, String> {
    let n = f.len() as f64;
    let mean_f = f.iter().fold([0.0; 3], |s, &v| add(s, scale(v, 1.0 / n)));
    let g_norm = dot(mean_f, mean_f).sqrt();
    if !(0.5 * leanest_core::G..=1.5 * leanest_core::G).contains(&g_norm) {
        return Err(format!(
            "the mean specific force is {g_norm:.2} m/s^2, not about 1 g: {what}"
        ));
    }
    Ok(scale(mean_f, -1.0 / g_norm))
}

/// Estimate the mounting from specific force `f` (m/s^2) and angular rate
/// `w` (rad/s) in phone axes at times `t`, GNSS speed (m/s) and course
/// (rad, unwrapped) on the same times (NaN: none). See the module docs.
pub(crate) fn estimate(
    file: &str,
    t: &[f64],
    f: &[V3],
    w: &[V3],
    speed: &[f64],
    course: &[f64],
) -> Result<(Mount, MountEstimate), PresetError> {
    let fail = |reason: String| PresetError::Mount {
        file: file.to_string(),
        reason,
    };
    let down =
        mean_down(f, "the accelerometer units or the phone's fixing are wrong").map_err(fail)?;
    // A horizontal basis (e1, e2): e1 normal to down and to the phone axis
    // least aligned with it.
    let k = (0..3)
        .min_by(|&a, &b| down[a].abs().total_cmp(&down[b].abs()))
        .unwrap_or(0);
    let mut axis = [0.0; 3];
    axis[k] = 1.0;
    let e1 = unit(cross(down, axis)).ok_or_else(|| fail("degenerate gravity".into()))?;
    let e2 = cross(down, e1);

    let w_lp = low_pass(t, w, 0.1);
    let n = f.len() as f64;
    let mean_w = w_lp
        .iter()
        .fold([0.0; 3], |s, &v| add(s, scale(v, 1.0 / n)));
    let (mut s11, mut s22, mut s12) = (0.0, 0.0, 0.0);
    for &v in &w_lp {
        let d = add(v, scale(mean_w, -1.0));
        let (p, q) = (dot(d, e1), dot(d, e2));
        s11 += p * p;
        s22 += q * q;
        s12 += p * q;
    }
    let theta = 0.5 * (2.0 * s12).atan2(s11 - s22);
    let tr = s11 + s22;
    let disc = ((s11 - s22).powi(2) + 4.0 * s12 * s12).sqrt();
    let (l1, l2) = (0.5 * (tr + disc), 0.5 * (tr - disc));
    let ratio = if l2 > 0.0 { l1 / l2 } else { f64::INFINITY };
    let mut fwd = add(scale(e1, theta.cos()), scale(e2, theta.sin()));

    let f_lp = low_pass(t, f, 0.5);
    let dv = derivative(t, speed);
    let mut push = [0.0; 3];
    let mut used = 0usize;
    for (fk, &a) in f_lp.iter().zip(&dv) {
        if a.is_finite() {
            let h = add(*fk, scale(down, -dot(*fk, down)));
            push = add(push, scale(h, a));
            used += 1;
        }
    }
    let Some(acc_fwd) = unit(push).filter(|_| used > 0) else {
        return Err(fail(
            "no GNSS speed changes to tell forward from backward".into(),
        ));
    };
    if dot(fwd, acc_fwd) < 0.0 {
        fwd = scale(fwd, -1.0);
    }
    let check = dot(fwd, acc_fwd).clamp(-1.0, 1.0).acos().to_degrees();
    let right = cross(down, fwd);
    let mount = Mount {
        rows: [fwd, right, down],
    };

    let yaw: Vec<f64> = w_lp.iter().map(|&v| dot(down, v)).collect();
    let course_rate = derivative(t, course);
    let moving: Vec<f64> = yaw
        .iter()
        .zip(speed)
        .map(|(&y, &s)| if s > 2.0 { y } else { f64::NAN })
        .collect();
    let (nearest_axes, off_axis_deg) = mount.nearest_axes();
    Ok((
        mount,
        MountEstimate {
            nearest_axes,
            off_axis_deg,
            roll_axis_ratio: Some(ratio),
            forward_check_deg: Some(check),
            yaw_course_correlation: correlation(&moving, &course_rate),
            given: false,
        },
    ))
}

/// Rotation taking unit vector `a` onto unit vector `b` about `a x b`
/// (Rodrigues: `R = I + [k]x + [k]x^2 / (1 + a.b)`, `k = a x b`).
fn align(a: V3, b: V3) -> [[f64; 3]; 3] {
    let k = cross(a, b);
    let c = dot(a, b);
    let kx = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let kk: f64 = (0..3).map(|m| kx[i][m] * kx[m][j]).sum();
            r[i][j] = f64::from(u8::from(i == j)) + kx[i][j] + kk / (1.0 + c);
        }
    }
    r
}

/// Estimate the mounting of an IMU in a car from specific force `f` and
/// angular rate `w` (device axes) at times `t`, the car's own speed `speed`
/// (m/s, CAN or wheels), the GNSS altitude `alt` (m) on the same times (NaN
/// where none) and the mean road bank assumed over the drive, `bank` (rad).
///
/// A car is not a two-wheeler: it pitches on hills more than it rolls, so
/// the roll-axis step of [`estimate`] would find the pitch axis. And its
/// mean specific force is not along its `-z`: over a drive it is tilted by
/// the drive's mean slope and by the mean acceleration. Both are measured:
///
/// 1. forward: the horizontal part of `sum f dv/dt` (the specific force
///    grows along `+x_b` when the speed does);
/// 2. the speed-weighted mean specific force over the span with altitude,
///    `F = sum v f dt / sum v dt`, has in the body frame exactly
///    `F_x = (d(v^2/2) + g d(alt)) / ds` (`v f_x = v v' + g v sin(sigma)`,
///    and `v sin(sigma) = alt'`), `F_y = sum v (v r) dt / ds - g sin(chi)`
///    (`f_y = v r - g cos(sigma) sin(phi)`, phi ~ chi on average, its
///    suspension share being proportional to the mean lateral acceleration),
///    `F_z = -sqrt(|F|^2 - F_x^2 - F_y^2)`;
/// 3. the frame of steps 1 and 4 of [`estimate`] is turned by the smallest
///    rotation that takes its `F` onto that target.
///
/// The mean bank is NOT observable from these sensors (a rolled device and a
/// banked road read the same); the caller states its assumption.
pub(crate) fn estimate_car(
    file: &str,
    t: &[f64],
    f: &[V3],
    w: &[V3],
    speed: &[f64],
    alt: &[f64],
    bank: f64,
) -> Result<(Mount, MountEstimate), PresetError> {
    let fail = |reason: String| PresetError::Mount {
        file: file.to_string(),
        reason,
    };
    let down0 = mean_down(f, "the accelerometer units are wrong").map_err(fail)?;
    let f_lp = low_pass(t, f, 0.5);
    let dv = derivative(t, speed);
    let mut push = [0.0; 3];
    for (fk, &a) in f_lp.iter().zip(&dv) {
        if a.is_finite() {
            push = add(push, scale(add(*fk, scale(down0, -dot(*fk, down0))), a));
        }
    }
    let fwd0 = unit(push).ok_or_else(|| fail("no speed changes to find forward by".into()))?;
    let m0 = [fwd0, cross(down0, fwd0), down0];
    let body = |r: &[[f64; 3]; 3], v: V3| [dot(r[0], v), dot(r[1], v), dot(r[2], v)];

    let with_alt: Vec<usize> = (0..t.len()).filter(|&k| alt[k].is_finite()).collect();
    let (Some(&i0), Some(&i1)) = (with_alt.first(), with_alt.last()) else {
        return Err(fail(
            "no GNSS altitude to level the drive's mean slope by".into(),
        ));
    };
    let (mut sf, mut ds, mut svr) = ([0.0; 3], 0.0, 0.0);
    for k in i0..=i1 {
        let dt = 0.5 * (t[(k + 1).min(i1)] - t[k.max(i0 + 1) - 1]);
        let v = speed[k];
        if !(v.is_finite() && dt > 0.0 && f[k].iter().all(|x| x.is_finite())) {
            continue;
        }
        sf = add(sf, scale(f[k], v * dt));
        ds += v * dt;
        svr += v * v * dot(w[k], down0) * dt;
    }
    let (v0, v1) = (speed[i0], speed[i1]);
    if !(ds > 1.0 && v0.is_finite() && v1.is_finite()) {
        return Err(fail(format!(
            "the car moved {ds:.1} m while GNSS altitude was logged: too little to level by"
        )));
    }
    let big_f = body(&m0, scale(sf, 1.0 / ds));
    let g = leanest_core::G;
    let fx = (0.5 * (v1 * v1 - v0 * v0) + g * (alt[i1] - alt[i0])) / ds;
    let fy = svr / ds - g * bank.sin();
    let norm2 = dot(big_f, big_f);
    let fz2 = norm2 - fx * fx - fy * fy;
    if fz2 <= 0.0 {
        return Err(fail(
            "the mean acceleration is not consistent with gravity".into(),
        ));
    }
    let target = scale([fx, fy, -fz2.sqrt()], 1.0 / norm2.sqrt());
    let turn = align(scale(big_f, 1.0 / norm2.sqrt()), target);
    // Rows of `turn * m0`: the new body axes in device coordinates.
    let mut rows = [[0.0; 3]; 3];
    for (i, row) in rows.iter_mut().enumerate() {
        for j in 0..3 {
            *row = add(*row, scale(m0[j], turn[i][j]));
        }
    }
    let mount = Mount { rows };
    let check = dot(rows[0], fwd0).clamp(-1.0, 1.0).acos().to_degrees();
    let (nearest_axes, off_axis_deg) = mount.nearest_axes();
    Ok((
        mount,
        MountEstimate {
            nearest_axes,
            off_axis_deg,
            roll_axis_ratio: None,
            forward_check_deg: Some(check),
            yaw_course_correlation: None,
            given: false,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn car_mount_levels_a_pitched_device_on_a_known_climb() {
        // Device pitched 4 deg nose down on a steady 3 % climb at constant
        // speed, straight, no bank: the drive's mean slope must not end up
        // in the mounting.
        let (slope, pitch): (f64, f64) = (0.03f64.atan(), -4f64.to_radians());
        let g = leanest_core::G;
        let theta = slope - pitch; // device nose-up angle above the car's x, seen from the car
        let n = 2000;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
        let v: Vec<f64> = t.iter().map(|&x| 10.0 + 0.5 * (x * 1.3).sin()).collect();
        let dv = derivative(&t, &v);
        let alt: Vec<f64> = (0..n)
            .map(|k| {
                let s: f64 = (0..k).map(|i| v[i] * 0.01).sum();
                s * slope.sin()
            })
            .collect();
        // Body specific force, then into a device frame rotated by `pitch`
        // about body y: v_dev = Ry(-pitch) v_body... with x_dev tilted down.
        let (c, sn) = (pitch.cos(), pitch.sin());
        let f: Vec<V3> = dv
            .iter()
            .map(|&a| {
                let a = if a.is_finite() { a } else { 0.0 };
                let fb = [a + g * slope.sin(), 0.0, -g * slope.cos()];
                [c * fb[0] + sn * fb[2], fb[1], -sn * fb[0] + c * fb[2]]
            })
            .collect();
        let w = vec![[0.0; 3]; n];
        let (m, _) = estimate_car("synthetic", &t, &f, &w, &v, &alt, 0.0).expect("mount");
        let x_dev = [c, 0.0, -sn];
        let err = dot(m.rows[0], x_dev).clamp(-1.0, 1.0).acos().to_degrees();
        assert!(err < 0.05, "forward off by {err} deg (theta {theta})");
    }

    #[test]
    fn axes_text_round_trips_and_rejects_mirrors() {
        let m = Mount::from_axes("-y,-x,-z").expect("a rotation");
        assert_eq!(m.to_body([1.0, 2.0, 3.0]), [-2.0, -1.0, -3.0]);
        assert_eq!(m.nearest_axes(), ("-y,-x,-z".to_string(), 0.0));
        assert!(Mount::from_axes("y,x,z").is_err(), "mirror");
        assert!(Mount::from_axes("x,x,z").is_err(), "repeated axis");
        assert!(Mount::from_axes("x,y").is_err());
        assert!(Mount::from_axes("x,y,w").is_err());
    }
}
