//! The car's motion on a road: longitudinal dynamics with four rotating
//! wheels, and body roll on the suspension. The car follows the road's
//! centre line exactly (no sideslip, no steering dynamics): lateral
//! acceleration comes from the road's curvature.
//!
//! Body (total mass `M`, road slope `sigma`):
//!
//! ```text
//! M v' = sum Fx_i - 0.5 rho Cx A v^2 - M g sin(sigma) - Crr M g cos(sigma)
//! ```
//!
//! Wheels: `Jw omega_i' = T_i - Re Fx_i`, `Fx_i = Fz_i f(k_i)` (magic
//! formula), integrated by a linearly implicit Euler step
//! `omega+ = omega + dt (T - Re Fx) / (Jw + dt Re dFx/domega)` because the
//! tyre makes the wheel stiff (`Re^2 dFx/dk / (Jw v)` is hundreds of 1/s).
//! A brake cannot turn a wheel backwards: it locks at 0. Loads: static axle
//! split plus longitudinal transfer `M v' h_cg / L`.
//!
//! Roll: with `R = Rz(psi) Ry(sigma) Rx(phi)` (heading, then slope about the
//! horizontal lateral axis, then roll about the road tangent),
//! `phi = chi + rho` (bank plus suspension roll). The specific force at the
//! sprung-mass centre of gravity, if it did not roll relative to the road, is
//!
//! ```text
//! f_y = a_lat cos(phi) - v^2 sigma_s sin(phi) - g cos(sigma) sin(phi),   a_lat = v^2 kappa cos(sigma)
//! ```
//!
//! (`sigma_s = d sigma/ds`: a crest or dip accelerates the car vertically).
//! The sprung mass is a pendulum about a roll axis on the road (CommonRoad's
//! roll-axis heights are 0):
//!
//! ```text
//! (Jxx + Ms h^2) rho'' + Cr rho' + Kr rho = -Ms h f_y
//! ```
//!
//! and the accelerometer at the centre of gravity reads `ay_s = f_y + h rho''`,
//! so `Jxx rho'' + Cr rho' + Kr rho = -Ms h ay_s` holds exactly (the
//! equation of `leanest_core::observer::bank`). Integrated by semi-implicit
//! Euler (natural frequency `sqrt(Kr/Jxx)` ~ 16 rad/s, far below 1/dt).

use super::params::{CarParams, DrivenAxle};
use super::tyre::{force_ratio, slip};
use crate::road::Road;
use leanest_core::G;

/// The car's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarState {
    /// Time, s.
    pub t: f64,
    /// Distance along the road, m.
    pub s: f64,
    /// Speed, m/s.
    pub v: f64,
    /// Acceleration at the last step, m/s^2.
    pub accel: f64,
    /// Wheel speeds FL, FR, RL, RR, rad/s.
    pub omega: [f64; 4],
    /// Suspension roll `rho` relative to the road, rad, positive right.
    pub rho: f64,
    /// `rho'`, rad/s.
    pub rho_rate: f64,
    /// `rho''` at the last step, rad/s^2.
    pub rho_accel: f64,
    /// Total tyre force at the last step, N.
    pub fx: f64,
    /// Wheel torques applied at the last step, N m.
    pub torque: [f64; 4],
}

impl CarState {
    /// Rolling without slip at speed `v`, level, unrolled.
    pub fn rolling(p: &CarParams, v: f64) -> Self {
        CarState {
            t: 0.0,
            s: 0.0,
            v,
            accel: 0.0,
            omega: [v / p.wheel_radius; 4],
            rho: 0.0,
            rho_rate: 0.0,
            rho_accel: 0.0,
            fx: 0.0,
            torque: [0.0; 4],
        }
    }
}

/// Road geometry at the car: `(sigma, sigma_s, chi, chi_s, kappa)`.
pub fn road_at(road: &Road, s: f64) -> (f64, f64, f64, f64, f64) {
    let h = 0.05;
    let chi_s = (road.bank(s + h) - road.bank(s - h)) / (2.0 * h);
    (
        road.slope(s),
        road.slope_rate(s),
        road.bank(s),
        chi_s,
        road.curvature(s),
    )
}

/// Specific force `f_y` of a non-rolling body at absolute roll `phi` (module docs).
pub fn lateral_specific_force(v: f64, kappa: f64, sigma: f64, sigma_s: f64, phi: f64) -> f64 {
    let a_lat = v * v * kappa * sigma.cos();
    a_lat * phi.cos() - v * v * sigma_s * phi.sin() - G * sigma.cos() * phi.sin()
}

/// Split a total wheel torque (drive positive, brake negative) over the wheels.
pub fn distribute(p: &CarParams, total: f64) -> [f64; 4] {
    if total >= 0.0 {
        match p.driven {
            DrivenAxle::Front => [total / 2.0, total / 2.0, 0.0, 0.0],
            DrivenAxle::Rear => [0.0, 0.0, total / 2.0, total / 2.0],
            DrivenAxle::All => [total / 4.0; 4],
        }
    } else {
        let f = p.brake_front_share * total / 2.0;
        let r = (1.0 - p.brake_front_share) * total / 2.0;
        [f, f, r, r]
    }
}

/// Advance the state by `dt` with wheel torques `torque`.
pub fn step(p: &CarParams, road: &Road, x: &mut CarState, torque: [f64; 4], dt: f64) {
    let (sigma, sigma_s, chi, _chi_s, kappa) = road_at(road, x.s);
    let re = p.wheel_radius;
    let wb = p.cg_to_front + p.cg_to_rear;
    let weight = p.mass * G * sigma.cos();
    let transfer = p.mass * x.accel * p.cg_height / wb;
    let front = (weight * p.cg_to_rear / wb - transfer).max(0.0) / 2.0;
    let rear = (weight * p.cg_to_front / wb + transfer).max(0.0) / 2.0;
    let fz = [front, front, rear, rear];
    let v = x.v.max(0.0);
    let mut fx_total = 0.0;
    for i in 0..4 {
        let k = slip(x.omega[i], re, v);
        let (f, df) = force_ratio(&p.tyre, k);
        let fx = fz[i] * f;
        let dfx_domega = fz[i] * df * re / v.max(super::tyre::V_SLIP);
        let mut w =
            x.omega[i] + dt * (torque[i] - re * fx) / (p.wheel_inertia + dt * re * dfx_domega);
        if torque[i] <= 0.0 && w < 0.0 {
            w = 0.0;
        }
        x.omega[i] = w;
        // The force at the new wheel speed (implicit in the wheel step).
        fx_total += fz[i] * force_ratio(&p.tyre, slip(w, re, v)).0;
    }
    let rolling = p.rolling_resistance * weight * (v / 0.1).tanh();
    let drag = 0.5 * p.air_density * p.drag_area * v * v;
    let accel = (fx_total - drag - p.mass * G * sigma.sin() - rolling) / p.mass;
    x.accel = accel;
    x.fx = fx_total;
    x.torque = torque;
    x.v = (x.v + dt * accel).max(0.0);
    x.s += dt * x.v;
    // Roll.
    let h = p.sprung_cg_height;
    let phi = chi + x.rho;
    let fy = lateral_specific_force(v, kappa, sigma, sigma_s, phi);
    let j = p.roll_inertia + p.sprung_mass * h * h;
    let rho_acc =
        (-p.sprung_mass * h * fy - p.roll_damping * x.rho_rate - p.roll_stiffness * x.rho) / j;
    x.rho_accel = rho_acc;
    x.rho_rate += dt * rho_acc;
    x.rho += dt * x.rho_rate;
    x.t += dt;
}
