//! The rider's ranges and the rider drawn on a machine (sources in the
//! parent module's docs).

use super::machines::Machine;
use super::Span;
use crate::vehicle::RiderConfig;
use rand::Rng;

/// The rider's ranges (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiderRanges {
    /// Lean lead, s.
    pub lean_lead: Span,
    /// Lean smoothing (Gaussian sigma), s.
    pub lean_smoothing: Span,
    /// Rider mass, kg.
    pub mass: Span,
    /// Motorcycle rider roll oscillation, degrees.
    pub roll_oscillation_deg: Span,
    /// Bicycle pedalling sway, degrees.
    pub pedalling_sway_deg: Span,
    /// Cadence, revolutions per minute.
    pub cadence_rpm: Span,
    /// Fraction of the available braking the rider uses.
    pub brake_use: Span,
    /// Fraction of the available lean the rider uses.
    pub lean_use: Span,
    /// Trail braking (see [`VehicleConfig::trail_braking`](crate::vehicle::VehicleConfig::trail_braking)).
    pub trail_braking: Span,
    /// Target-speed factor.
    pub pace: Span,
    /// Speed-tracking gain, 1/s.
    pub speed_gain: Span,
    /// Throttle lag, s.
    pub accel_lag: Span,
}

/// The rider's ranges.
pub const RIDER: RiderRanges = RiderRanges {
    lean_lead: Span::new(0.0, 0.3),
    lean_smoothing: Span::new(0.02, 0.2),
    mass: Span::new(55.0, 100.0),
    roll_oscillation_deg: Span::new(0.0, 0.6),
    pedalling_sway_deg: Span::new(0.3, 1.5),
    cadence_rpm: Span::new(70.0, 100.0),
    brake_use: Span::new(0.7, 1.0),
    lean_use: Span::new(0.8, 1.0),
    trail_braking: Span::new(0.0, 1.0),
    pace: Span::new(0.85, 1.1),
    speed_gain: Span::new(1.5, 3.0),
    accel_lag: Span::new(0.15, 0.3),
};

pub(super) fn draw_rider(rng: &mut impl Rng, m: &Machine) -> RiderConfig {
    let mut r = RiderConfig {
        lean_lead: RIDER.lean_lead.draw(rng),
        lean_smoothing: RIDER.lean_smoothing.draw(rng),
        speed_gain: RIDER.speed_gain.draw(rng),
        accel_lag: RIDER.accel_lag.draw(rng),
        body_lean_deg: m.class.ranges().body_lean_deg.draw(rng),
        body_lean_share: m.body_lean_share,
        ..RiderConfig::default()
    };
    if m.class.is_bicycle() {
        // Pedalling: the bicycle sways once per crank revolution.
        let f = RIDER.cadence_rpm.draw(rng) / 60.0;
        r.roll_oscillation_deg = RIDER.pedalling_sway_deg.draw(rng);
        r.roll_oscillation_fmin = f;
        r.roll_oscillation_fmax = f;
    } else {
        r.roll_oscillation_deg = RIDER.roll_oscillation_deg.draw(rng);
    }
    r
}
