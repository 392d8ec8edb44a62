//! Side slip from a linear single-track (bicycle) model with load-sensitive
//! cornering stiffness, for a driver who keeps the car on the road.
//!
//! **Model.** Axles at `lf` ahead of and `lr` behind the centre of gravity,
//! wheelbase `L`, yaw inertia `Iz`, body lateral velocity `v beta` (y right),
//! yaw rate `r`. Slip angles `alpha_f = delta - beta - lf r / v`,
//! `alpha_r = -beta + lr r / v`; lateral forces `F = C alpha` per axle. The
//! driver steers so that the centre of gravity follows the road (curvature
//! `kappa`): the path's heading is the body's plus `beta`, so
//!
//! ```text
//! r = v kappa - beta'                          (yaw rate differs from v kappa in transients)
//! M v^2 kappa = Ff + Fr,   Iz r' = lf Ff - lr Fr
//! ```
//!
//! Eliminating the steer `delta` (it sets `Ff`, whatever that is):
//! `Fr = (M lf v^2 kappa - Iz r') / L`, and with `Fr = Cr (lr r / v - beta)`
//!
//! ```text
//! (Iz/L) beta'' + (Cr lr / v) beta' + Cr beta = Cr lr kappa - M lf v^2 kappa / L + (Iz/L) (v kappa)'
//! ```
//!
//! a damped oscillator (`sqrt(Cr L / Iz)` ~ 10 rad/s) whose steady state is
//! the textbook `beta = lr kappa - M lf v^2 kappa / (L Cr)`: positive (nose
//! out) at low speed, negative above `sqrt(lr L Cr / (M lf))`. The rear
//! axle's stiffness sets the slip; the front one sets only the steer,
//! `delta = beta + lf r / v + Ff / Cf` (reported as truth). Longitudinal
//! and lateral tyre forces do not interact (no friction ellipse) and the
//! model is linear: it holds below about 0.4 g; the car families' tightest
//! banked curves reach 0.7 g, where a linear tyre overstates the rear's grip
//! and so understates the slip.
//!
//! **Tyre load sensitivity.** Per wheel `C(Fz) = c1 Fz - c2 Fz^2`. An axle
//! with load `2 F` and lateral transfer `dF` (one wheel `F + dF`, the other
//! `F - dF`) has `C = 2 (c1 F - c2 F^2) - 2 c2 dF^2`: load transfer lowers it.
//! Lateral transfer on an axle is its share of the roll stiffness times
//! `M a_y h / T` (track `T`); longitudinal transfer `M a h / L` moves load
//! from the rear to the front under braking. So braking in a corner
//! softens the rear and the slip grows: the balance moves with the load.
//!
//! Integrated linearly implicitly in the damping (`Cr lr / v` grows as the
//! speed falls; `v` is floored at 1 m/s there).

use super::params::CarParams;

/// Cornering stiffness of one wheel at load `fz`, N/rad (never negative).
pub fn wheel_stiffness(p: &CarParams, fz: f64) -> f64 {
    let fz = fz.max(0.0);
    (p.cornering_c1 * fz - p.cornering_c2 * fz * fz).max(0.0)
}

/// Cornering stiffness of an axle whose wheels carry `wheel_load` each on
/// average with lateral transfer `transfer`, N/rad.
pub fn axle_stiffness(p: &CarParams, wheel_load: f64, transfer: f64) -> f64 {
    wheel_stiffness(p, wheel_load + transfer) + wheel_stiffness(p, wheel_load - transfer)
}

/// Lateral load transfer per axle `[front, rear]`, N, at lateral
/// acceleration `a_y` (module docs).
pub fn lateral_transfer(p: &CarParams, a_y: f64) -> [f64; 2] {
    let total = p.mass * a_y * p.cg_height;
    [
        p.roll_front_share * total / p.track[0],
        (1.0 - p.roll_front_share) * total / p.track[1],
    ]
}

/// Side-slip state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Slip {
    /// `beta`, rad.
    pub beta: f64,
    /// `beta'`, rad/s.
    pub rate: f64,
    /// `beta''` of the last step, rad/s^2.
    pub accel: f64,
    /// Front and rear axle cornering stiffness of the last step, N/rad.
    pub stiffness: [f64; 2],
    /// Steer angle that holds the path, rad (truth).
    pub steer: f64,
}

/// Advance the slip by `dt` at speed `v`, acceleration `a`, curvature
/// `kappa` and its arc-length rate `kappa_s`, with wheel loads
/// `[front, rear]` (per wheel, after longitudinal transfer).
#[allow(clippy::too_many_arguments)]
pub fn step(
    p: &CarParams,
    x: &mut Slip,
    v: f64,
    a: f64,
    kappa: f64,
    kappa_s: f64,
    loads: [f64; 2],
    dt: f64,
) {
    let (lf, lr) = (p.cg_to_front, p.cg_to_rear);
    let wb = lf + lr;
    let a_y = v * v * kappa;
    let dfz = lateral_transfer(p, a_y);
    let cf = axle_stiffness(p, loads[0], dfz[0]);
    let cr = axle_stiffness(p, loads[1], dfz[1]);
    let vv = v.max(1.0);
    let k = wb / p.yaw_inertia;
    let force = cr * lr * kappa - p.mass * lf * v * v * kappa / wb
        + p.yaw_inertia / wb * (a * kappa + v * v * kappa_s);
    let rate = (x.rate + dt * k * (force - cr * x.beta)) / (1.0 + dt * k * cr * lr / vv);
    x.accel = (rate - x.rate) / dt;
    x.rate = rate;
    x.beta += dt * rate;
    x.stiffness = [cf, cr];
    let r = v * kappa - x.rate;
    let fr = cr * (lr * r / vv - x.beta);
    let ff = p.mass * a_y - fr;
    x.steer = x.beta + lf * r / vv + if cf > 0.0 { ff / cf } else { 0.0 };
}
