//! The car's motion on a road: longitudinal dynamics with four rotating
//! wheels, side slip (see [`super::lateral`]) and the sprung body's roll and
//! pitch on the suspension. The car's reference point follows the road's
//! centre line (the driver steers to hold it); the body yaws `beta` off the
//! path, and rolls and pitches relative to the road.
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
//! **Suspension.** The sprung mass `Ms` (centre of gravity `h` above the
//! road) is a pendulum about a roll axis and a pitch axis on the road
//! (CommonRoad's roll-axis heights are 0) through the reference point `O`.
//! With `f_O` the specific force at `O` in body axes and `f_P` the same
//! before the body roll (axes of `R_road Rz(-beta) Ry(theta)`, see
//! [`super::body`]), moments about each axis give
//!
//! ```text
//! (Jxx + Ms h^2) rho''   + Cr rho'   + Kr rho   = -Ms h f_O,y
//! (Jyy + Ms h^2) theta'' + Cp theta' + Kp theta =  Ms h f_P,x
//! ```
//!
//! (the d'Alembert force `-Ms f` at `(0, 0, -h)`; gravity inside `f` tips
//! the body further, so the steady gradients are `Ms h / (K - Ms g h)` per
//! unit specific force: [`CarParams::set_roll_gradient`]). Without side slip
//! and pitch, `f_O,y = a_lat cos(phi) - v^2 sigma_s sin(phi) - g cos(sigma)
//! sin(phi)` with `phi = chi + rho` and `a_lat = v^2 kappa cos(sigma)`
//! ([`lateral_specific_force`]), and the accelerometer's
//! `ay = f_O,y + h rho''` makes `Jxx rho'' + Cr rho' + Kr rho = -Ms h ay`
//! exact (the equation of `leanest_core::observer::bank`); side slip, pitch
//! and the centripetal term `-h wy wz` now break it by a little, as on a
//! real car. The springs are referred to the road frame under the car, and
//! that frame's own angular acceleration (`v^2 chi_c''`, `v^2 sigma_ss`) is
//! not fed back into them: it is small next to the specific-force terms,
//! and the wheelbase-averaged bank ([`super::body`]) keeps its rate
//! continuous. Integrated by semi-implicit Euler (natural frequencies
//! ~ 10-16 rad/s, far below 1/dt).

use super::body::{kinematics, Relative};
use super::lateral::{self, Slip};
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
    /// Body pitch `theta` relative to the road, rad, nose up.
    pub theta: f64,
    /// `theta'`, rad/s.
    pub theta_rate: f64,
    /// `theta''` at the last step, rad/s^2.
    pub theta_accel: f64,
    /// Side slip.
    pub slip: Slip,
    /// Total tyre force at the last step, N.
    pub fx: f64,
    /// Wheel torques applied at the last step, N m.
    pub torque: [f64; 4],
}

impl CarState {
    /// The body's pose relative to the road.
    pub fn relative(&self) -> Relative {
        Relative {
            beta: self.slip.beta,
            beta_rate: self.slip.rate,
            theta: self.theta,
            theta_rate: self.theta_rate,
            rho: self.rho,
            rho_rate: self.rho_rate,
        }
    }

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
            theta: 0.0,
            theta_rate: 0.0,
            theta_accel: 0.0,
            slip: Slip::default(),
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

/// Specific force `f_y` of a non-rolling body at absolute roll `phi`, without
/// side slip or pitch (module docs).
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
    let (sigma, _, _, _, kappa) = road_at(road, x.s);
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
    // Suspension and side slip from the state at the start of the step.
    let k = kinematics(p, road, x.s, v, accel, &x.relative());
    let h = p.sprung_cg_height;
    let ms_h = p.sprung_mass * h;
    let jr = p.roll_inertia + ms_h * h;
    let rho_acc = (-ms_h * k.f_o[1] - p.roll_damping * x.rho_rate - p.roll_stiffness * x.rho) / jr;
    let jp = p.pitch_inertia + ms_h * h;
    let theta_acc =
        (ms_h * k.f_pitched[0] - p.pitch_damping * x.theta_rate - p.pitch_stiffness * x.theta) / jp;
    let ds = 0.05;
    let kappa_s = (road.curvature(x.s + ds) - road.curvature(x.s - ds)) / (2.0 * ds);
    lateral::step(p, &mut x.slip, v, accel, kappa, kappa_s, [front, rear], dt);
    x.v = (x.v + dt * accel).max(0.0);
    x.s += dt * x.v;
    x.rho_accel = rho_acc;
    x.rho_rate += dt * x.rho_accel;
    x.rho += dt * x.rho_rate;
    x.theta_accel = theta_acc;
    x.theta_rate += dt * x.theta_accel;
    x.theta += dt * x.theta_rate;
    x.t += dt;
}
