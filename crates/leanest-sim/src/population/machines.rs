//! Machine classes, their ranges and the machine drawn with its rider
//! (sources in the parent module's docs).

use super::{Span, RIDER};
use rand::Rng;

/// A class of machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MachineClass {
    /// Road bicycle.
    RoadBike,
    /// Mountain bike.
    Mtb,
    /// Sport motorcycle.
    SportMotorcycle,
    /// Touring motorcycle.
    Tourer,
    /// Scooter.
    Scooter,
}

/// A machine class's ranges (see module docs for the sources).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MachineRanges {
    /// Machine mass without rider, kg.
    pub mass: Span,
    /// Machine's own CoG height, m.
    pub cog_height: Span,
    /// Rider's CoG height on this machine, m.
    pub rider_cog_height: Span,
    /// Roll radius of gyration of machine and rider about their CoG, m.
    pub roll_gyration: Span,
    /// Pitch radius of gyration, m.
    pub pitch_gyration: Span,
    /// Tyre cross-section (crown) radius, m.
    pub tyre_radius: Span,
    /// Wheel rolling radius, m.
    pub wheel_radius: Span,
    /// Largest lean the machine's clearance allows, degrees.
    pub lean_clearance_deg: Span,
    /// Largest acceleration, m/s^2.
    pub accel_max: Span,
    /// Largest braking, m/s^2.
    pub brake_max: Span,
    /// Suspension pitch per g, degrees.
    pub pitch_per_g_deg: Span,
    /// Pitch mode frequency, Hz.
    pub pitch_freq_hz: Span,
    /// Body lean relative to the machine, degrees (lean-in positive).
    pub body_lean_deg: Span,
}

impl MachineClass {
    /// Name as printed.
    pub fn name(self) -> &'static str {
        match self {
            MachineClass::RoadBike => "road-bike",
            MachineClass::Mtb => "mtb",
            MachineClass::SportMotorcycle => "sport",
            MachineClass::Tourer => "tourer",
            MachineClass::Scooter => "scooter",
        }
    }

    /// The class's ranges.
    pub fn ranges(self) -> MachineRanges {
        let s = Span::new;
        match self {
            MachineClass::RoadBike => MachineRanges {
                mass: s(7.0, 10.0),
                cog_height: s(0.5, 0.6),
                rider_cog_height: s(1.0, 1.2),
                roll_gyration: s(0.3, 0.38),
                pitch_gyration: s(0.45, 0.6),
                tyre_radius: s(0.0125, 0.016),
                wheel_radius: s(0.33, 0.345),
                lean_clearance_deg: s(42.0, 45.0),
                accel_max: s(1.0, 2.0),
                brake_max: s(3.5, 5.0),
                pitch_per_g_deg: s(0.5, 1.0),
                pitch_freq_hz: s(2.0, 3.0),
                body_lean_deg: s(-3.0, 3.0),
            },
            MachineClass::Mtb => MachineRanges {
                mass: s(12.0, 15.0),
                cog_height: s(0.5, 0.6),
                rider_cog_height: s(0.95, 1.15),
                roll_gyration: s(0.3, 0.38),
                pitch_gyration: s(0.45, 0.6),
                tyre_radius: s(0.027, 0.032),
                wheel_radius: s(0.35, 0.37),
                lean_clearance_deg: s(42.0, 45.0),
                accel_max: s(1.0, 2.5),
                brake_max: s(3.5, 5.0),
                pitch_per_g_deg: s(1.0, 2.0),
                pitch_freq_hz: s(1.5, 2.5),
                body_lean_deg: s(-3.0, 3.0),
            },
            MachineClass::SportMotorcycle => MachineRanges {
                mass: s(180.0, 215.0),
                cog_height: s(0.5, 0.58),
                rider_cog_height: s(0.8, 0.95),
                roll_gyration: s(0.3, 0.4),
                pitch_gyration: s(0.5, 0.65),
                tyre_radius: s(0.07, 0.095),
                wheel_radius: s(0.3, 0.32),
                lean_clearance_deg: s(55.0, 58.0),
                accel_max: s(5.0, 8.0),
                brake_max: s(8.5, 10.0),
                pitch_per_g_deg: s(2.5, 4.5),
                pitch_freq_hz: s(1.3, 2.0),
                body_lean_deg: s(0.0, 15.0),
            },
            MachineClass::Tourer => MachineRanges {
                mass: s(280.0, 380.0),
                cog_height: s(0.55, 0.65),
                rider_cog_height: s(0.85, 1.0),
                roll_gyration: s(0.32, 0.42),
                pitch_gyration: s(0.55, 0.7),
                tyre_radius: s(0.07, 0.09),
                wheel_radius: s(0.31, 0.33),
                lean_clearance_deg: s(40.0, 45.0),
                accel_max: s(3.5, 5.5),
                brake_max: s(7.0, 9.0),
                pitch_per_g_deg: s(2.5, 4.0),
                pitch_freq_hz: s(1.2, 1.8),
                body_lean_deg: s(0.0, 8.0),
            },
            MachineClass::Scooter => MachineRanges {
                mass: s(110.0, 180.0),
                cog_height: s(0.4, 0.5),
                rider_cog_height: s(0.85, 1.0),
                roll_gyration: s(0.28, 0.36),
                pitch_gyration: s(0.45, 0.6),
                tyre_radius: s(0.055, 0.065),
                wheel_radius: s(0.24, 0.29),
                lean_clearance_deg: s(38.0, 42.0),
                accel_max: s(2.0, 3.5),
                brake_max: s(5.0, 7.5),
                pitch_per_g_deg: s(3.0, 5.0),
                pitch_freq_hz: s(1.3, 2.0),
                body_lean_deg: s(-5.0, 5.0),
            },
        }
    }

    pub(super) fn is_bicycle(self) -> bool {
        matches!(self, MachineClass::RoadBike | MachineClass::Mtb)
    }
}

/// One drawn machine with its rider.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Machine {
    /// The class it was drawn from.
    pub class: MachineClass,
    /// Machine mass, kg.
    pub mass: f64,
    /// Rider mass, kg.
    pub rider_mass: f64,
    /// Machine's own CoG height, m.
    pub machine_cog_height: f64,
    /// Rider's CoG height, m.
    pub rider_cog_height: f64,
    /// CoG height of machine and rider together, m (what the motion uses).
    pub cog_height: f64,
    /// Roll inertia of machine and rider about their CoG, kg m^2.
    pub roll_inertia: f64,
    /// Pitch inertia about their CoG, kg m^2.
    pub pitch_inertia: f64,
    /// Tyre cross-section radius, m.
    pub tyre_radius: f64,
    /// Wheel rolling radius, m.
    pub wheel_radius: f64,
    /// Lean clearance, degrees.
    pub lean_clearance_deg: f64,
    /// The body-lean share `m_r h_r / (m h)` (see [`RiderConfig::body_lean_share`](crate::vehicle::RiderConfig::body_lean_share)).
    pub body_lean_share: f64,
}

pub(super) fn draw_machine(rng: &mut impl Rng, class: MachineClass) -> Machine {
    let r = class.ranges();
    let mass = r.mass.draw(rng);
    let rider_mass = RIDER.mass.draw(rng);
    let (hm, hr) = (r.cog_height.draw(rng), r.rider_cog_height.draw(rng));
    let total = mass + rider_mass;
    let h = (mass * hm + rider_mass * hr) / total;
    let (kx, ky) = (r.roll_gyration.draw(rng), r.pitch_gyration.draw(rng));
    Machine {
        class,
        mass,
        rider_mass,
        machine_cog_height: hm,
        rider_cog_height: hr,
        cog_height: h,
        roll_inertia: total * kx * kx,
        pitch_inertia: total * ky * ky,
        tyre_radius: r.tyre_radius.draw(rng),
        wheel_radius: r.wheel_radius.draw(rng),
        lean_clearance_deg: r.lean_clearance_deg.draw(rng),
        body_lean_share: rider_mass * hr / (total * h),
    }
}
