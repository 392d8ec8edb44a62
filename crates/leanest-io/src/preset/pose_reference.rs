//! Road slope and bank reference from a camera's pose (ECEF position,
//! velocity and device-to-ECEF quaternion, as comma's post-processed
//! localizer writes them).
//!
//! 1. World frame: NED at the first pose, `R_n` from [`LocalNed::rotation`];
//!    the device attitude is `R_d = R_n R(q)` (device to NED), velocity
//!    `v = R_n v_ecef`.
//! 2. The device is not aligned with the car: `M` (rows: body axes in device
//!    coordinates, `v_body = M v_dev`). Forward and its pitch and yaw ARE
//!    observable: a car moves along its body `x` (no vertical slip; sideslip
//!    averages out on a drive), so `x_b = normalize(sum_k u_k)` with
//!    `u_k = R_d^T v / |v|` over the poses above 2 m/s. This is the same as
//!    choosing the pitch offset at which the pose's pitch matches the slope
//!    of the altitude profile, `sin(sigma) = d(alt)/ds = -v_d / |v|`, on
//!    average over the drive. The roll about `x_b` is NOT observable (a
//!    rolled camera and a banked road look alike): it is set so that the
//!    mean bank over the drive equals [`ReferenceOptions::mean_bank`], the
//!    caller's stated assumption.
//! 3. Body attitude `R_b = R_d M^T`. The body sits on its suspension:
//!    pitch `theta_s = k_p a_x` (squat under acceleration, dive under
//!    braking) and road roll `rho = -k_r a_y` (outwards in a turn), with
//!    `a` the pose's acceleration (central difference of `v`) in body axes
//!    and typical gradients `k_p`, `k_r`. The road frame is
//!    `R_r = R_b Ry(theta_s)^T Rx(rho)^T` (suspension roll about the road's
//!    forward, then pitch).
//! 4. In the project's `R = Rz(yaw) Rx(roll) Ry(pitch)`, `R[2][1] = sin(roll)`
//!    and `R[2][0] = -cos(roll) sin(pitch)`, so bank `chi = asin(R_r[2][1])`
//!    and slope (elevation of the road's forward axis, as the simulator
//!    defines it: `sin(sigma) = cos(chi) sin(pitch)`) `sigma = asin(-R_r[2][0])`.
//!
//! Cross-check: `slope_alt = asin(d alt / ds)` from the positions alone
//! (differences over +-`ALT_WINDOW` s).

use leanest_core::geodesy::{from_ecef, Ecef, LocalNed};

use super::vec3::{apply, cross, dot, mul, transpose, unit, M3, V3};

/// Half-window of the altitude-profile cross-check, s.
pub const ALT_WINDOW: f64 = 1.0;
/// Half-window of the acceleration's central difference, s (the suspension
/// does not follow faster than its ~1-2 Hz pitch and roll modes).
pub const ACC_WINDOW: f64 = 0.25;

/// One pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Time, s.
    pub t: f64,
    /// ECEF position, m.
    pub ecef: V3,
    /// Quaternion `[w, x, y, z]`, device to ECEF.
    pub quat: [f64; 4],
    /// ECEF velocity, m/s.
    pub vel: V3,
}

/// Assumptions the reference rests on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceOptions {
    /// Mean road bank over the drive, rad (not observable; see module docs).
    pub mean_bank: f64,
    /// Suspension pitch per longitudinal acceleration, rad per m/s^2.
    pub pitch_gradient: f64,
    /// Suspension roll per lateral acceleration, rad per m/s^2.
    pub roll_gradient: f64,
}

/// The reference at every pose.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadReference {
    /// Pose times, s.
    pub t: Vec<f64>,
    /// Road slope, rad (> 0 uphill).
    pub slope: Vec<f64>,
    /// Road bank, rad (> 0 right side low).
    pub bank: Vec<f64>,
    /// Slope from the altitude profile alone, rad (NaN near the ends).
    pub slope_alt: Vec<f64>,
    /// Device-to-body rotation found, rows = body axes in device axes.
    pub mount: M3,
    /// The device's pitch, yaw and roll relative to the body, rad: `M`
    /// as `Rz(yaw) Rx(roll) Ry(pitch)`.
    pub mount_pitch_yaw_roll: V3,
}

/// Rotation of a unit quaternion `[w, x, y, z]` (normalised here).
pub fn quat_to_matrix(q: [f64; 4]) -> M3 {
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    let [w, x, y, z] = q.map(|c| c / n);
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

/// `Rx(a)`, the project's roll rotation.
pub fn rx(a: f64) -> M3 {
    let (s, c) = a.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}
/// `Ry(a)`, the project's pitch rotation.
pub fn ry(a: f64) -> M3 {
    let (s, c) = a.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}
/// `Rz(a)`, the project's yaw rotation.
pub fn rz(a: f64) -> M3 {
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// Mount rows for forward `x` (device axes) turned by `gamma` about it.
fn mount_for(x: V3, gamma: f64) -> Option<M3> {
    let z0 = [0.0, 0.0, 1.0];
    let z1 = unit([
        z0[0] - x[2] * x[0],
        z0[1] - x[2] * x[1],
        z0[2] - x[2] * x[2],
    ])?;
    let y1 = cross(z1, x);
    let (s, c) = gamma.sin_cos();
    let y = [
        c * y1[0] + s * z1[0],
        c * y1[1] + s * z1[1],
        c * y1[2] + s * z1[2],
    ];
    Some([x, y, cross(x, y)])
}

/// Central difference of `y` over `t` within +-`half` s (NaN at the ends).
fn central(t: &[f64], y: &[V3], half: f64) -> Vec<V3> {
    let n = t.len();
    let (mut lo, mut hi) = (0usize, 0usize);
    (0..n)
        .map(|k| {
            while t[k] - t[lo] > half {
                lo += 1;
            }
            hi = hi.max(k);
            while hi + 1 < n && t[hi + 1] - t[k] <= half {
                hi += 1;
            }
            let dt = t[hi] - t[lo];
            if lo == k || hi == k || dt <= 0.0 {
                return [f64::NAN; 3];
            }
            [0, 1, 2].map(|j| (y[hi][j] - y[lo][j]) / dt)
        })
        .collect()
}

/// Why no road reference can be derived from a pose stream.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ReferenceError {
    /// No poses at all.
    #[error("no poses")]
    NoPoses,
    /// A position, orientation or velocity is NaN or infinite.
    #[error("a pose has a non-finite value")]
    NonFinite,
    /// The car never moves fast enough to tell forward.
    #[error("the car never moves faster than 2 m/s: forward is unknown")]
    NeverMoves,
    /// A moving pose's velocity has no direction.
    #[error("zero velocity")]
    ZeroVelocity,
    /// The moving directions cancel out.
    #[error("no forward direction")]
    NoForward,
    /// Forward lies along the device's z axis.
    #[error("forward is along the device's z axis")]
    ForwardAlongZ,
}

/// Road slope and bank reference from `poses` (see module docs).
pub fn road_reference(
    poses: &[Pose],
    opts: &ReferenceOptions,
) -> Result<RoadReference, ReferenceError> {
    let first = poses.first().ok_or(ReferenceError::NoPoses)?;
    let [x0, y0, z0] = first.ecef;
    let plane = LocalNed::new(from_ecef(Ecef {
        x: x0,
        y: y0,
        z: z0,
    }));
    let rn = plane.rotation();
    let t: Vec<f64> = poses.iter().map(|p| p.t).collect();
    let rd: Vec<M3> = poses
        .iter()
        .map(|p| mul(&rn, &quat_to_matrix(p.quat)))
        .collect();
    let vel: Vec<V3> = poses.iter().map(|p| apply(&rn, p.vel)).collect();
    let pos: Vec<V3> = poses
        .iter()
        .map(|p| apply(&rn, [0, 1, 2].map(|j| p.ecef[j] - first.ecef[j])))
        .collect();
    if poses.iter().any(|p| {
        !(p.ecef
            .iter()
            .chain(&p.quat)
            .chain(&p.vel)
            .all(|x| x.is_finite()))
    }) {
        return Err(ReferenceError::NonFinite);
    }

    let mut sum = [0.0; 3];
    let mut moving = 0usize;
    for (r, v) in rd.iter().zip(&vel) {
        if dot(*v, *v).sqrt() > 2.0 {
            let u = apply(&transpose(r), *v);
            let u = unit(u).ok_or(ReferenceError::ZeroVelocity)?;
            sum = [sum[0] + u[0], sum[1] + u[1], sum[2] + u[2]];
            moving += 1;
        }
    }
    if moving == 0 {
        return Err(ReferenceError::NeverMoves);
    }
    let x = unit(sum).ok_or(ReferenceError::NoForward)?;
    let acc = central(&t, &vel, ACC_WINDOW);

    let series = |m: &M3| -> (Vec<f64>, Vec<f64>) {
        let mt = transpose(m);
        let mut slope = Vec::with_capacity(t.len());
        let mut bank = Vec::with_capacity(t.len());
        for (r, a) in rd.iter().zip(&acc) {
            let rb = mul(r, &mt);
            let ab = apply(&transpose(&rb), *a);
            let (ax, ay) = if ab[0].is_finite() {
                (ab[0], ab[1])
            } else {
                (0.0, 0.0)
            };
            let theta_s = opts.pitch_gradient * ax;
            let rho = -opts.roll_gradient * ay;
            let rr = mul(&mul(&rb, &transpose(&ry(theta_s))), &transpose(&rx(rho)));
            slope.push((-rr[2][0]).clamp(-1.0, 1.0).asin());
            bank.push(rr[2][1].clamp(-1.0, 1.0).asin());
        }
        (slope, bank)
    };
    // Body y = Rx(gamma) applied to the device-levelled y: the body is the
    // device turned +gamma, so bank ~ device roll + gamma, linear enough for
    // a fixed-point iteration to converge in a few steps.
    let mut gamma = 0.0;
    let mut out = None;
    for _ in 0..50 {
        let m = mount_for(x, gamma).ok_or(ReferenceError::ForwardAlongZ)?;
        let (slope, bank) = series(&m);
        let mean = bank.iter().sum::<f64>() / bank.len() as f64;
        let step = mean - opts.mean_bank;
        out = Some((m, slope, bank));
        if step.abs() < 1e-13 {
            break;
        }
        gamma -= step;
    }
    let Some((mount, slope, bank)) = out else {
        unreachable!("the loop runs at least once");
    };

    let dist: Vec<f64> = std::iter::once(0.0)
        .chain(pos.windows(2).scan(0.0, |s, w| {
            let d = [0, 1, 2].map(|j| w[1][j] - w[0][j]);
            *s += dot(d, d).sqrt();
            Some(*s)
        }))
        .collect();
    let alt: Vec<V3> = pos
        .iter()
        .zip(&dist)
        .map(|(p, &s)| [-p[2], s, 0.0])
        .collect();
    let rates = central(&t, &alt, ALT_WINDOW);
    let slope_alt = rates
        .iter()
        .map(|r| {
            if r[1] > 0.5 {
                (r[0] / r[1]).clamp(-1.0, 1.0).asin()
            } else {
                f64::NAN
            }
        })
        .collect();
    // The device's attitude relative to the body is `M` itself
    // (`v_body = M v_dev`), decomposed in the project's order.
    let pitch = (-mount[2][0]).atan2(mount[2][2]);
    let yaw = (-mount[0][1]).atan2(mount[1][1]);
    let roll = mount[2][1].clamp(-1.0, 1.0).asin();
    Ok(RoadReference {
        t,
        slope,
        bank,
        slope_alt,
        mount,
        mount_pitch_yaw_roll: [pitch, yaw, roll],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_of_a_yaw_is_rz() {
        let a: f64 = 0.3;
        let q = [(a / 2.0).cos(), 0.0, 0.0, (a / 2.0).sin()];
        let r = quat_to_matrix(q);
        let z = rz(a);
        for i in 0..3 {
            for j in 0..3 {
                assert!((r[i][j] - z[i][j]).abs() < 1e-15);
            }
        }
    }
}
