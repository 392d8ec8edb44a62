//! Where the sprung body is and what a strapped-down IMU on it reads.
//!
//! Frames (FRD body, NED world), all rotations body-to-world:
//!
//! ```text
//! R_road = Rz(psi_h) Ry(sigma) Rx(chi_c)    road heading, slope, bank under the car
//! R_rel  = Rz(-beta) Ry(theta) Rx(rho)      side slip, body pitch, body roll
//! R_b    = R_road R_rel                     the sprung body (the IMU)
//! ```
//!
//! `chi_c` is the road's bank averaged over the wheelbase,
//! `chi_c(s) = (1/L) int_{s - lr}^{s + lf} chi`: the chassis spans the road
//! between its axles, so a bank ramp (piecewise linear in `s`, its rate
//! stepping at each knot) turns the body at the continuous rate
//! `v (chi(s + lf) - chi(s - lr)) / L` instead of stepping its roll rate.
//! The truth `bank_ref` stays the road's own `chi(s)`.
//!
//! The reference point `O` (on the road, under the centre of gravity, on
//! the roll and pitch axes) follows the road's centre line: the driver
//! steers so that the car's path is the road (see [`super::lateral`]). The
//! velocity of `O` is along the road tangent, and the body's nose points
//! `beta` to the left of it (`beta > 0`: the velocity points right of the
//! nose).
//!
//! **Rates.** For `R = Rz(a) Ry(b) Rx(c)` the body rate is
//! `w = (c' - a' sin b, b' cos c + a' cos b sin c, a' cos b cos c - b' sin c)`;
//! for a product `A B`, `w = B^T w_A + w_B`. The road's angles change at
//! `v` times their arc-length rates (`kappa`, `sigma_s`, `chi_s`).
//!
//! **Specific force at `O`** in road axes: the path accelerates at
//! `a d + v^2 d'` with `d = R_road e_x`, `d' = R_road (w_road/v x e_x)`, so
//!
//! ```text
//! f_O,road = (a + g sin(sigma), v r_road - g cos(sigma) sin(chi), -v q_road - g cos(sigma) cos(chi))
//! ```
//!
//! and in body axes `f_O = R_rel^T f_O,road`. The IMU sits at the sprung
//! centre of gravity, `r = (0, 0, -h)` from `O` in body axes, so it reads
//! `f = f_O + alpha x r + w x (w x r)`: `alpha x r = (-h alpha_y, h alpha_x, 0)`,
//! `w x (w x r) = (-h wx wz, -h wy wz, h (wx^2 + wy^2))`.

use super::params::CarParams;
use crate::road::Road;
use leanest_core::G;

/// A 3x3 rotation, row-major.
pub type Mat3 = [[f64; 3]; 3];

/// `Rx(a)`.
pub fn rx(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

/// `Ry(a)`.
pub fn ry(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

/// `Rz(a)`.
pub fn rz(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// `A B`.
pub fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

/// `A^T v`.
pub fn tmul(a: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|j| (0..3).map(|i| a[i][j] * v[i]).sum())
}

/// `A v`.
pub fn apply(a: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| (0..3).map(|j| a[i][j] * v[j]).sum())
}

/// `a x b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Body rate of `Rz(a) Ry(b) Rx(c)` from the angles and their rates.
pub fn zyx_rates(b: f64, c: f64, da: f64, db: f64, dc: f64) -> [f64; 3] {
    let (sb, cb) = b.sin_cos();
    let (sc, cc) = c.sin_cos();
    [dc - da * sb, db * cc + da * cb * sc, da * cb * cc - db * sc]
}

/// Attitude `(roll, pitch, yaw)` of `R` in the project's `Rz Rx Ry` convention
/// (`leanest_core::kinematics`).
pub fn euler_zxy(r: &Mat3) -> (f64, f64, f64) {
    let roll = r[2][1].clamp(-1.0, 1.0).asin();
    let pitch = (-r[2][0]).atan2(r[2][2]);
    let yaw = (-r[0][1]).atan2(r[1][1]);
    (roll, pitch, yaw)
}

/// The body's pose relative to the road: `beta`, `theta`, `rho` and their rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Relative {
    /// Side slip `beta`, rad.
    pub beta: f64,
    /// `beta'`, rad/s.
    pub beta_rate: f64,
    /// Body pitch relative to the road `theta`, rad, nose up.
    pub theta: f64,
    /// `theta'`, rad/s.
    pub theta_rate: f64,
    /// Body roll relative to the road `rho`, rad, right side down.
    pub rho: f64,
    /// `rho'`, rad/s.
    pub rho_rate: f64,
}

/// The body's kinematics at one instant (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// `R_b`.
    pub attitude: Mat3,
    /// Body angular rate, rad/s.
    pub rate: [f64; 3],
    /// Specific force at `O` in the axes of `R_road Rz(-beta) Ry(theta)`
    /// (before the body roll): what drives the pitch, m/s^2.
    pub f_pitched: [f64; 3],
    /// Specific force at `O` in body axes: what drives the roll, m/s^2.
    pub f_o: [f64; 3],
    /// Body rate of the road frame `R_road`, rad/s.
    pub road_rate: [f64; 3],
}

/// The road under the car at `s`: `(sigma, chi_c, chi_c')` (module docs),
/// `chi_c'` per metre.
pub fn road_under(p: &CarParams, road: &Road, s: f64) -> (f64, f64, f64) {
    let (lf, lr) = (p.cg_to_front, p.cg_to_rear);
    let wb = lf + lr;
    let b = road.bank_profile();
    let chi = (b.integral(s + lf) - b.integral(s - lr)) / wb;
    let chi_s = (b.value(s + lf) - b.value(s - lr)) / wb;
    (road.slope(s), chi, chi_s)
}

/// Body rate of the road frame under the car at `s`, speed `v`.
pub fn road_rate(p: &CarParams, road: &Road, s: f64, v: f64) -> [f64; 3] {
    let (sigma, chi, chi_s) = road_under(p, road, s);
    zyx_rates(
        sigma,
        chi,
        v * road.curvature(s),
        v * road.slope_rate(s),
        v * chi_s,
    )
}

/// Kinematics of the body at distance `s`, speed `v`, path acceleration `a`.
pub fn kinematics(
    p: &CarParams,
    road: &Road,
    s: f64,
    v: f64,
    a: f64,
    rel: &Relative,
) -> Kinematics {
    let (sigma, chi, _) = road_under(p, road, s);
    let psi = road.heading(s);
    let w_road = road_rate(p, road, s, v);
    let r_road = mul(&mul(&rz(psi), &ry(sigma)), &rx(chi));
    let yaw = rz(-rel.beta);
    let r_rel = mul(&mul(&yaw, &ry(rel.theta)), &rx(rel.rho));
    let w_rel = zyx_rates(
        rel.theta,
        rel.rho,
        -rel.beta_rate,
        rel.theta_rate,
        rel.rho_rate,
    );
    let wb = tmul(&r_rel, w_road);
    let rate = [wb[0] + w_rel[0], wb[1] + w_rel[1], wb[2] + w_rel[2]];
    let (ss, cs) = sigma.sin_cos();
    let (sc, cc) = chi.sin_cos();
    let f_road = [
        a + G * ss,
        v * w_road[2] - G * cs * sc,
        -v * w_road[1] - G * cs * cc,
    ];
    let f_pitched = tmul(&ry(rel.theta), tmul(&yaw, f_road));
    let f_o = tmul(&rx(rel.rho), f_pitched);
    Kinematics {
        attitude: mul(&r_road, &r_rel),
        rate,
        f_pitched,
        f_o,
        road_rate: w_road,
    }
}

/// Specific force at the IMU, `h` above `O` on the body's z axis, given the
/// body's angular acceleration `alpha` (module docs).
pub fn imu_specific_force(k: &Kinematics, alpha: [f64; 3], h: f64) -> [f64; 3] {
    let r = [0.0, 0.0, -h];
    let w = k.rate;
    let t = cross(alpha, r);
    let c = cross(w, cross(w, r));
    [0, 1, 2].map(|i| k.f_o[i] + t[i] + c[i])
}
