//! From the longitudinal motion to the full attitude: lean from the balance,
//! pitch from slope and suspension, yaw from the no-side-slip condition, and
//! body rates from the exact kinematics.
//!
//! ## Lean
//! The reference point (tyre contact) moves along the road with acceleration
//! `p'' = a d + v^2 d'` (see [`crate::road`]). The specific force there is
//! `f = p'' - g e_down`. A thin-disc two-wheeler is in balance when `f` lies in
//! its symmetry plane, i.e. has no component along the body `y` axis
//! `y_b = Rz(psi) (0, cos phi, sin phi)`:
//!
//! ```text
//! tan(phi0) = f_lat / (g - a_down)      (centripetal over gravity plus vertical acceleration)
//! ```
//!
//! with `f_lat` the component of `p''` along the horizontal `(-sin psi, cos psi, 0)`.
//! A toroidal tyre of crown radius `ct` puts the contact point off the
//! symmetry plane; with CoG height `h` the bike must lean further by
//! (docs/methods.md section 1.6, extended to a banked road of bank `chi` by measuring the
//! contact geometry from the road normal):
//!
//! ```text
//! dphi = asin( ct * sin(phi0 - chi) / (h - ct) )
//! ```
//!
//! The rider leads the lean (countersteering tips the machine before the path
//! bends) by `lean_lead` seconds, the lean is smoothed by a Gaussian (a real
//! machine cannot step its lean) and the rider adds a small roll oscillation.
//! In a steady corner the lead and the smoothing change nothing, so the
//! balance holds exactly there (the tests check it).
//!
//! The balance holds for the combined centre of mass of machine and rider,
//! `phi_c`. A rider who leans the upper body by `beta` relative to the
//! machine (hang-off, lean-in; negative: lean-out) moves that centre, so the
//! machine itself leans `phi = phi_c - share * beta` (a small-angle moment
//! balance about the contact line, see [`RiderConfig::body_lean_share`]).
//! The gyros read the machine; the `roll_cog_ref` truth column is `phi_c`.
//! The tyre correction is kept on `phi_c` (the lean of the combined CoG
//! over the contact patch), an approximation when the rider hangs off.
//!
//! ## Pitch and yaw
//! The velocity stays along the road tangent `d` (no side slip): `d . y_b = 0`
//! gives `sin(psi_h - psi) = tan(phi) tan(sigma)`. The body `x` axis is then
//! aligned with `d` by `sin(theta_v) = sin(sigma) / cos(phi)`, and the
//! suspension adds a pitch `theta_s` (nose down under braking), a damped
//! second-order response to `a`: `theta_s'' = w^2 (k a/g - theta_s) - 2 zeta w theta_s'`.
//! Pitch about body `y` keeps `d` in the body x-z plane, so side slip stays zero.
//!
//! ## Rates
//! Attitude rates are central differences on the fine grid (errors
//! `O(dt^2)`, telescoping when integrated, so no drift), body rates follow from
//! the exact kinematics (`leanest_core::kinematics::body_rates`), and the body
//! angular acceleration is the central difference of the body rates.

use crate::drive::Drive;
use crate::road::Road;
use crate::truth::TruthSample;
use crate::vehicle::{RiderConfig, VehicleConfig};
use leanest_core::kinematics::{body_rates, wrap_pi, Attitude, AttitudeRates, Body, Ned};
use leanest_core::G;
use rand::Rng;

/// Thin-disc balance lean and the tyre-corrected lean for a given specific force.
///
/// `f_lat` lateral acceleration (positive right) in the horizontal plane,
/// `a_down` vertical acceleration (positive down), `bank` the road bank.
/// Returns `(phi0, phi)`.
pub fn balance_lean(f_lat: f64, a_down: f64, bank: f64, vehicle: &VehicleConfig) -> (f64, f64) {
    let phi0 = (f_lat / (G - a_down)).atan();
    (phi0, phi0 + tyre_correction(phi0, bank, vehicle))
}

/// Extra lean a toroidal tyre needs: `asin(ct sin(phi0 - chi) / (h - ct))`.
pub fn tyre_correction(phi0: f64, bank: f64, vehicle: &VehicleConfig) -> f64 {
    let (ct, h) = (vehicle.tyre_radius, vehicle.cog_height);
    if ct <= 0.0 || h <= ct {
        return 0.0;
    }
    (ct * (phi0 - bank).sin() / (h - ct))
        .clamp(-1.0, 1.0)
        .asin()
}

/// Yaw offset from the no-side-slip condition: `psi = psi_h - asin(tan(phi) tan(sigma))`.
fn yaw_from(heading: f64, roll: f64, slope: f64) -> f64 {
    heading - (roll.tan() * slope.tan()).clamp(-1.0, 1.0).asin()
}

/// The whole ride's truth on the fine grid.
#[derive(Debug, Clone)]
pub struct Motion {
    dt: f64,
    s: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    att: Vec<Attitude>,
    rates: Vec<AttitudeRates>,
    omega: Vec<Body>,
    slip_per_g: f64,
    /// Lean of the combined centre of mass minus the machine's, rad.
    cog_offset: Vec<f64>,
}

/// Central difference of `x` at `k` (one-sided at the ends).
fn diff<T: Copy>(x: &[T], k: usize, dt: f64, f: impl Fn(T) -> f64) -> f64 {
    let n = x.len();
    if n < 2 {
        return 0.0;
    }
    let (lo, hi) = (k.saturating_sub(1), (k + 1).min(n - 1));
    (f(x[hi]) - f(x[lo])) / ((hi - lo) as f64 * dt)
}

/// Gaussian smoothing of `x` with standard deviation `sigma` samples (zero phase).
fn gaussian(x: &[f64], sigma: f64) -> Vec<f64> {
    if sigma < 0.5 {
        return x.to_vec();
    }
    let half = (4.0 * sigma).ceil() as isize;
    let w: Vec<f64> = (-half..=half)
        .map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp())
        .collect();
    let n = x.len() as isize;
    (0..n)
        .map(|k| {
            let (mut acc, mut wsum) = (0.0, 0.0);
            for (j, wj) in (-half..=half).zip(&w) {
                let i = (k + j).clamp(0, n - 1);
                acc += wj * x[i as usize];
                wsum += wj;
            }
            acc / wsum
        })
        .collect()
}

impl Motion {
    /// Build the attitude history for `drive` on `road`. `rng` draws the
    /// rider's roll oscillation.
    pub fn new(
        road: &Road,
        drive: &Drive,
        vehicle: &VehicleConfig,
        rider: &RiderConfig,
        rng: &mut impl Rng,
    ) -> Motion {
        let (dt, n) = (drive.dt, drive.s.len());
        // Balance lean along the ride.
        let balance: Vec<f64> = (0..n)
            .map(|k| {
                let (s, v, a) = (drive.s[k], drive.v[k], drive.a[k]);
                let acc = Self::path_acc(road, s, v, a);
                let (heading, slope) = (road.heading(s), road.slope(s));
                let mut phi = 0.0;
                for _ in 0..4 {
                    let psi = yaw_from(heading, phi, slope);
                    let f_lat = -psi.sin() * acc.n + psi.cos() * acc.e;
                    phi = balance_lean(f_lat, acc.d, road.bank(s), vehicle).1;
                }
                phi
            })
            .collect();
        // Lead, smooth, oscillate.
        let lead = (rider.lean_lead / dt).round() as usize;
        let led: Vec<f64> = (0..n).map(|k| balance[(k + lead).min(n - 1)]).collect();
        let mut roll = gaussian(&led, rider.lean_smoothing / dt);
        let amp = rider.roll_oscillation_deg.to_radians();
        if amp > 0.0 {
            let comps: Vec<(f64, f64, f64)> = (0..3)
                .map(|_| {
                    let f = rng.random_range(
                        rider.roll_oscillation_fmin
                            ..=rider.roll_oscillation_fmax.max(rider.roll_oscillation_fmin),
                    );
                    (
                        f,
                        rng.random_range(0.0..std::f64::consts::TAU),
                        rng.random_range(0.5..1.0),
                    )
                })
                .collect();
            let norm: f64 = comps.iter().map(|c| c.2).sum();
            for (k, r) in roll.iter_mut().enumerate() {
                let t = k as f64 * dt;
                let envelope = (drive.v[k] / 5.0).min(1.0);
                let osc: f64 = comps
                    .iter()
                    .map(|&(f, ph, w)| w * (std::f64::consts::TAU * f * t + ph).sin())
                    .sum();
                *r += amp * envelope * osc / norm;
            }
        }
        // The rider's body lean relative to the machine (off by default).
        let mut cog_offset = Vec::new();
        let beta_max = rider.body_lean_deg.to_radians();
        if beta_max != 0.0 && rider.body_lean_share != 0.0 {
            // A smooth saturation: a clamp would kink the machine's roll
            // (a step in roll rate, an impulse in roll acceleration).
            let scale = 20f64.to_radians();
            cog_offset = roll
                .iter()
                .map(|&phi_c| rider.body_lean_share * beta_max * (phi_c / scale).tanh())
                .collect();
            for (r, off) in roll.iter_mut().zip(&cog_offset) {
                *r -= off;
            }
        }
        // Suspension pitch, semi-implicit Euler on the fine grid.
        let w = std::f64::consts::TAU * vehicle.pitch_freq_hz;
        let k_pitch = vehicle.pitch_per_g_deg.to_radians() / G;
        let (mut th, mut thd) = (k_pitch * drive.a[0], 0.0);
        let mut att = Vec::with_capacity(n);
        for (k, (&s, &phi)) in drive.s.iter().zip(&roll).enumerate() {
            if k > 0 {
                thd += dt
                    * (w * w * (k_pitch * drive.a[k] - th) - 2.0 * vehicle.pitch_damping * w * thd);
                th += dt * thd;
            }
            let slope = road.slope(s);
            let theta_v = (slope.sin() / phi.cos()).clamp(-1.0, 1.0).asin();
            att.push(Attitude {
                yaw: yaw_from(road.heading(s), phi, slope),
                roll: phi,
                pitch: theta_v + th,
            });
        }
        let rates: Vec<AttitudeRates> = (0..n)
            .map(|k| AttitudeRates {
                yaw: diff(&att, k, dt, |a| a.yaw),
                roll: diff(&att, k, dt, |a| a.roll),
                pitch: diff(&att, k, dt, |a| a.pitch),
            })
            .collect();
        let omega = (0..n).map(|k| body_rates(att[k], rates[k])).collect();
        Motion {
            dt,
            s: drive.s.clone(),
            v: drive.v.clone(),
            a: drive.a.clone(),
            att,
            rates,
            omega,
            slip_per_g: vehicle.slip_per_g,
            cog_offset,
        }
    }

    /// Lean of the combined centre of mass of machine and rider at fine
    /// sample `k`, rad: the machine's roll plus the rider's body-lean share
    /// (equal to the machine's roll when the rider leans with it).
    pub fn roll_cog(&self, k: usize) -> f64 {
        self.att[k].roll + self.cog_offset.get(k).copied().unwrap_or(0.0)
    }

    /// Acceleration of the reference point, `a d + v^2 d'`.
    fn path_acc(road: &Road, s: f64, v: f64, a: f64) -> Ned {
        let (d, dd) = (road.tangent(s), road.tangent_rate(s));
        Ned {
            n: a * d.n + v * v * dd.n,
            e: a * d.e + v * v * dd.e,
            d: a * d.d + v * v * dd.d,
        }
    }

    /// Number of fine samples.
    pub fn len(&self) -> usize {
        self.s.len()
    }
    /// Whether the ride is empty.
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }
    /// Fine time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Duration, s.
    pub fn duration(&self) -> f64 {
        self.len().saturating_sub(1) as f64 * self.dt
    }

    /// The truth at fine sample `k`.
    pub fn sample(&self, road: &Road, k: usize) -> TruthSample {
        let (s, v, a) = (self.s[k], self.v[k], self.a[k]);
        let d = road.tangent(s);
        let att = self.att[k];
        let bank = road.bank(s);
        TruthSample {
            t: k as f64 * self.dt,
            pos: road.position(s),
            vel: Ned {
                n: v * d.n,
                e: v * d.e,
                d: v * d.d,
            },
            acc: Self::path_acc(road, s, v, a),
            att: Attitude {
                yaw: wrap_pi(att.yaw),
                ..att
            },
            att_rates: self.rates[k],
            omega: self.omega[k],
            omega_dot: Body {
                x: diff(&self.omega, k, self.dt, |w| w.x),
                y: diff(&self.omega, k, self.dt, |w| w.y),
                z: diff(&self.omega, k, self.dt, |w| w.z),
            },
            speed: v,
            accel_long: a,
            distance: s,
            curvature: road.curvature(s),
            slope: road.slope(s),
            bank,
            road_roll: att.roll - bank,
            wheel_slip: self.slip_per_g * a / G,
        }
    }
}
