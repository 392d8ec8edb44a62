//! The rider's speed plan: the fastest speed profile along each leg of the
//! course (between stops) within the target speeds, the lean limit and the
//! acceleration and braking limits.
//!
//! On a grid of `DS` m: the cornering limit `v^2 |kappa| <= g tan(phi0_max)`
//! (`phi0_max` the thin-disc lean that the tyre turns into `lean_max`),
//! then a backward pass `v_i^2 <= v_{i+1}^2 + 2 b ds` (brake in time) and a
//! forward pass `v_{i+1}^2 <= v_i^2 + 2 a ds` (accelerate no harder than the
//! engine can). Both limits shrink with the grip used in the corner, as on a
//! friction ellipse: `a_avail = a_max * sqrt(1 - (a_lat / a_lat_max)^2)`,
//! floored at 10 % so a plan always exists. A rider who trail-brakes less
//! (`trail_braking < 1`) brakes on a blend of that ellipse and the friction
//! diamond `1 - a_lat / a_lat_max`, so brakes earlier and more upright.

use crate::road::Course;
use crate::vehicle::VehicleConfig;
use leanest_core::G;

/// Plan grid step, m.
pub const DS: f64 = 0.5;

/// The speed plan of one leg `[s0, s1]`.
#[derive(Debug, Clone)]
pub struct Leg {
    /// Start, m.
    pub s0: f64,
    /// End, m.
    pub s1: f64,
    /// Whether the leg ends in a stop.
    pub ends_in_stop: bool,
    /// Dwell at the end, s.
    pub dwell: f64,
    v: Vec<f64>,
}

impl Leg {
    /// Planned speed and the plan's own acceleration `d(v^2/2)/ds` at `s`.
    pub fn at(&self, s: f64) -> (f64, f64) {
        let x = ((s - self.s0) / DS).clamp(0.0, (self.v.len() - 1) as f64);
        let i = (x.floor() as usize).min(self.v.len().saturating_sub(2));
        let f = x - i as f64;
        let (v0, v1) = (self.v[i], self.v[(i + 1).min(self.v.len() - 1)]);
        (v0 + f * (v1 - v0), (v1 * v1 - v0 * v0) / (2.0 * DS))
    }
}

/// The thin-disc balance lean `phi0` at which the tyre-corrected lean reaches
/// `lean_max_deg`: solves `phi0 + dphi(phi0) = lean_max` by fixed-point
/// iteration (`dphi` varies slowly, so it contracts).
pub fn thin_disc_lean_limit(vehicle: &VehicleConfig) -> f64 {
    let max = vehicle.lean_max_deg.to_radians();
    let mut phi0 = max;
    for _ in 0..50 {
        phi0 = max - crate::motion::tyre_correction(phi0, 0.0, vehicle);
    }
    phi0
}

/// Plan every leg of `course`.
pub fn plan(course: &Course, vehicle: &VehicleConfig) -> Vec<Leg> {
    let road = &course.road;
    let a_lat_max = G * thin_disc_lean_limit(vehicle).tan();
    let mut ends: Vec<(f64, bool, f64)> = course.stops.iter().map(|&(s, d)| (s, true, d)).collect();
    if ends.last().is_none_or(|e| e.0 < road.length()) {
        ends.push((road.length(), false, 0.0));
    }
    let mut legs = Vec::with_capacity(ends.len());
    let mut s0 = 0.0;
    for (i, &(s1, stop, dwell)) in ends.iter().enumerate() {
        let n = (((s1 - s0) / DS).ceil() as usize).max(1) + 1;
        let at = |j: usize| (s0 + j as f64 * DS).min(s1);
        let grip = |v: f64, j: usize| {
            let lat = v * v * road.curvature(at(j)).abs() / a_lat_max;
            (1.0 - lat * lat).max(0.01).sqrt()
        };
        let mut v: Vec<f64> = (0..n)
            .map(|j| {
                let k = road.curvature(at(j)).abs();
                let corner = if k > 1e-9 {
                    (a_lat_max / k).sqrt()
                } else {
                    f64::INFINITY
                };
                course.target_speed(at(j)).min(corner)
            })
            .collect();
        if i > 0 {
            v[0] = 0.0; // starting again after a stop
        }
        if stop {
            v[n - 1] = 0.0;
        }
        let t = vehicle.trail_braking.clamp(0.0, 1.0);
        let brake_grip = |v: f64, j: usize| {
            if t == 1.0 {
                return grip(v, j);
            }
            let lat = (v * v * road.curvature(at(j)).abs() / a_lat_max).min(1.0);
            ((1.0 - t) * (1.0 - lat) + t * (1.0 - lat * lat).sqrt()).max(0.1)
        };
        for j in (0..n - 1).rev() {
            let b = vehicle.brake_max * brake_grip(v[j + 1], j + 1);
            v[j] = v[j].min((v[j + 1] * v[j + 1] + 2.0 * b * DS).sqrt());
        }
        for j in 0..n - 1 {
            let a = vehicle.accel_max * grip(v[j], j);
            v[j + 1] = v[j + 1].min((v[j] * v[j] + 2.0 * a * DS).sqrt());
        }
        legs.push(Leg {
            s0,
            s1,
            ends_in_stop: stop,
            dwell,
            v,
        });
        s0 = s1;
    }
    legs
}
