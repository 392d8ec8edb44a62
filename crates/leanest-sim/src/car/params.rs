//! Car parameters: presets from published sets and TOML overrides.
//!
//! Masses, inertias, heights, suspension and wheel data are the CommonRoad
//! multi-body parameter sets (M. Althoff, G. Würsching, "CommonRoad: Vehicle
//! Models", TUM, vehicle IDs 1-3, from the US DOT vehicle-dynamics data, in
//! US units there; converted here with the constants below). Roll stiffness
//! and damping about a roll axis on the road (CommonRoad's roll-axis heights
//! are 0) follow from springs at half-track on each side plus the auxiliary
//! anti-roll torsion stiffness:
//!
//! ```text
//! Kr = Ksf Tf^2/2 + Ksr Tr^2/2 - Ktsf - Ktsr        Cr = Ksdf Tf^2/2 + Ksdr Tr^2/2
//! ```
//!
//! (BMW 320i: 51 300 N m/rad and 3 250 N m s/rad, the issue's figures).
//! Drag area, rolling resistance and driven axle are NOT in CommonRoad:
//! typical published values for these models (drag coefficient times
//! frontal area) and a typical passenger-car tyre rolling-resistance
//! coefficient (0.012, Wong, Theory of Ground Vehicles); change them in TOML.
//! The tyre's longitudinal magic-formula coefficients are CommonRoad's
//! (ADAMS handbook) pure-slip values, the same for the three cars.
//!
//! Yaw inertia `I_z`, sprung pitch inertia `I_y_s` and the tracks are
//! CommonRoad's too. NOT in CommonRoad, and set by the `PRESET_*` constants
//! (the population draws its own, `population::car`): the pitch stiffness
//! and damping, from a pitch gradient and damping ratio
//! ([`CarParams::set_pitch_gradient`]), and the lateral tyre's
//! load-sensitive cornering stiffness `C(Fz) = c1 Fz - c2 Fz^2` per wheel
//! ([`CarParams::set_cornering`]); see `super::lateral`.

use super::error::CarConfigError;
use leanest_core::observer::CarModel;
use serde::{Deserialize, Serialize};

/// lb s^2 / ft (slug) in kg.
const SLUG: f64 = 14.593_903;
/// ft in m.
const FT: f64 = 0.3048;
/// lb ft s^2 in kg m^2 (also ft lb in N m).
const LBFT: f64 = 1.355_818;
/// lbf / ft in N/m (also lbf s / ft in N s / m).
const LBF_FT: f64 = 14.593_903;

/// Which wheels the engine drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DrivenAxle {
    /// Front-wheel drive.
    Front,
    /// Rear-wheel drive.
    Rear,
    /// Four-wheel drive, torque split evenly.
    All,
}

/// Longitudinal tyre force, Pacejka magic formula (pure slip):
/// `Fx = mu_scale Fz D sin(C atan(B k - E (B k - atan(B k))))`, with
/// `B = Kx / (C D)` (`Kx` the slip stiffness per unit load).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TyreParams {
    /// Shape factor `C` (CommonRoad `p_cx1`).
    pub shape: f64,
    /// Peak friction `D` (CommonRoad `p_dx1`).
    pub peak: f64,
    /// Curvature `E` (CommonRoad `p_ex1`).
    pub curvature: f64,
    /// Slip stiffness per unit load `Kx = B C D` (CommonRoad `p_kx1`).
    pub slip_stiffness: f64,
    /// Road friction relative to the tyre's test surface (1 = dry asphalt).
    pub mu_scale: f64,
}

impl Default for TyreParams {
    fn default() -> Self {
        TyreParams {
            shape: 1.6411,
            peak: 1.1739,
            curvature: 0.46403,
            slip_stiffness: 22.303,
            mu_scale: 1.0,
        }
    }
}

/// A car's parameters (SI).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarParams {
    /// Preset name or a label of one's own.
    pub name: String,
    /// Total mass, kg.
    pub mass: f64,
    /// Sprung mass, kg.
    pub sprung_mass: f64,
    /// Sprung-mass roll inertia about its centre of gravity, kg m^2.
    pub roll_inertia: f64,
    /// Sprung-mass centre-of-gravity height above the roll axis (road), m.
    pub sprung_cg_height: f64,
    /// Total-mass centre-of-gravity height (load transfer), m.
    pub cg_height: f64,
    /// Centre of gravity to front axle, m.
    pub cg_to_front: f64,
    /// Centre of gravity to rear axle, m.
    pub cg_to_rear: f64,
    /// Roll stiffness, N m/rad.
    pub roll_stiffness: f64,
    /// Roll damping, N m s/rad.
    pub roll_damping: f64,
    /// Effective rolling radius, m.
    pub wheel_radius: f64,
    /// Spin inertia of one wheel, kg m^2.
    pub wheel_inertia: f64,
    /// Drag area `Cx A`, m^2.
    pub drag_area: f64,
    /// Air density, kg/m^3.
    pub air_density: f64,
    /// Rolling-resistance coefficient.
    pub rolling_resistance: f64,
    /// Share of the brake torque on the front axle.
    pub brake_front_share: f64,
    /// Driven axle.
    pub driven: DrivenAxle,
    /// Tyre.
    pub tyre: TyreParams,
    /// Yaw inertia of the whole car about its centre of gravity, kg m^2
    /// (CommonRoad `I_z`).
    pub yaw_inertia: f64,
    /// Sprung-mass pitch inertia about its centre of gravity, kg m^2
    /// (CommonRoad `I_y_s`).
    pub pitch_inertia: f64,
    /// Pitch stiffness about a pitch axis on the road under the centre of
    /// gravity, N m/rad.
    pub pitch_stiffness: f64,
    /// Pitch damping, N m s/rad.
    pub pitch_damping: f64,
    /// Front and rear track, m (lateral load transfer).
    pub track: [f64; 2],
    /// Front axle's share of the roll stiffness (of the lateral load transfer).
    pub roll_front_share: f64,
    /// Cornering stiffness per wheel `C(Fz) = c1 Fz - c2 Fz^2`: `c1`, 1/rad.
    pub cornering_c1: f64,
    /// `c2`, 1/(N rad) (load sensitivity; `C` peaks at `Fz = c1 / (2 c2)`).
    pub cornering_c2: f64,
}

/// Roll stiffness, damping and the front share of the stiffness from
/// per-side springs and dampers at half-track plus auxiliary torsion
/// stiffness (module docs).
fn roll_axis(k: [f64; 2], c: [f64; 2], track: [f64; 2], torsion: [f64; 2]) -> (f64, f64, f64) {
    let front = 0.5 * k[0] * track[0].powi(2) - torsion[0];
    let kr = front + 0.5 * k[1] * track[1].powi(2) - torsion[1];
    let cr = 0.5 * (c[0] * track[0].powi(2) + c[1] * track[1].powi(2));
    (kr, cr, front / kr)
}

/// Preset pitch gradient, degrees per g (within 1-3 deg/g of passenger
/// cars, Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 5).
pub const PRESET_PITCH_GRADIENT_DEG: f64 = 2.0;
/// Preset pitch damping ratio (assumed, the middle of 0.25-0.5).
pub const PRESET_PITCH_DAMPING_RATIO: f64 = 0.4;
/// Preset cornering coefficient `C / Fz` at the static wheel load, 1/rad
/// (passenger-car radials, of the order of Gillespie's 0.2-0.3 per degree).
pub const PRESET_CORNERING_COEFFICIENT: f64 = 14.0;
/// Preset ratio of the load at which `C(Fz)` peaks to the static wheel load
/// (assumed; the degressive fits of Pacejka, *Tyre and Vehicle Dynamics*,
/// peak at about twice the nominal load).
pub const PRESET_CORNERING_PEAK_RATIO: f64 = 2.0;

/// A preset with the suspension pitch and the cornering stiffness that
/// CommonRoad does not give (the `PRESET_*` constants).
fn with_defaults(mut p: CarParams) -> CarParams {
    p.set_pitch_gradient(PRESET_PITCH_GRADIENT_DEG, PRESET_PITCH_DAMPING_RATIO);
    p.set_cornering(PRESET_CORNERING_COEFFICIENT, PRESET_CORNERING_PEAK_RATIO);
    p
}

impl CarParams {
    /// Static load on one wheel of axle 0 (front) or 1 (rear), N.
    pub fn static_wheel_load(&self, axle: usize) -> f64 {
        let wb = self.cg_to_front + self.cg_to_rear;
        let arm = if axle == 0 {
            self.cg_to_rear
        } else {
            self.cg_to_front
        };
        0.5 * self.mass * leanest_core::G * arm / wb
    }

    /// Gravity's overturning stiffness of the sprung mass about an axis on
    /// the road, `Ms g h`, N m/rad.
    fn overturning(&self) -> f64 {
        self.sprung_mass * leanest_core::G * self.sprung_cg_height
    }

    /// Set the roll stiffness and damping from a steady roll gradient
    /// (degrees of body roll per g of lateral specific force) and a damping
    /// ratio: the roll equation's steady state is
    /// `rho = Ms h f_y / (Kr - Ms g h)`, so `Kr = Ms g h (1 + 1/G)` with `G`
    /// in rad per g, and `Cr = 2 zeta sqrt((Kr - Ms g h) (Jxx + Ms h^2))`.
    /// This is the estimators' compliance
    /// ([`leanest_core::observer::roll_gradient::compliance_from_gradient`],
    /// `Ms h / Kr`) to rounding; it keeps its own arithmetic so that drawn
    /// cars do not move by an ulp (the two are tested to agree).
    pub fn set_roll_gradient(&mut self, deg_per_g: f64, zeta: f64) {
        let k = self.overturning();
        self.roll_stiffness = k * (1.0 + 1.0 / deg_per_g.to_radians());
        let j = self.roll_inertia + self.sprung_mass * self.sprung_cg_height.powi(2);
        self.roll_damping = 2.0 * zeta * ((self.roll_stiffness - k) * j).sqrt();
    }

    /// Steady roll gradient, degrees per g (inverse of [`Self::set_roll_gradient`];
    /// [`leanest_core::observer::roll_gradient::gradient_from_compliance`]
    /// of this car's compliance, to rounding).
    pub fn roll_gradient_deg(&self) -> f64 {
        let k = self.overturning();
        (k / (self.roll_stiffness - k)).to_degrees()
    }

    /// Set the pitch stiffness and damping from a steady pitch gradient
    /// (degrees of nose-up pitch per g of longitudinal specific force) and a
    /// damping ratio, as [`Self::set_roll_gradient`] with `Jyy`.
    pub fn set_pitch_gradient(&mut self, deg_per_g: f64, zeta: f64) {
        let k = self.overturning();
        self.pitch_stiffness = k * (1.0 + 1.0 / deg_per_g.to_radians());
        let j = self.pitch_inertia + self.sprung_mass * self.sprung_cg_height.powi(2);
        self.pitch_damping = 2.0 * zeta * ((self.pitch_stiffness - k) * j).sqrt();
    }

    /// Steady pitch gradient, degrees per g.
    pub fn pitch_gradient_deg(&self) -> f64 {
        let k = self.overturning();
        (k / (self.pitch_stiffness - k)).to_degrees()
    }

    /// Set the load-sensitive cornering stiffness `C(Fz) = c1 Fz - c2 Fz^2`
    /// from the cornering coefficient `C/Fz` (1/rad) at the static wheel
    /// load `F0` (the mean of the four) and the ratio `q` of the load where
    /// `C` peaks to `F0`: `c2 = c1 / (2 q F0)`, `c1 = coeff / (1 - 1/(2q))`.
    pub fn set_cornering(&mut self, coeff: f64, q: f64) {
        let f0 = 0.25 * self.mass * leanest_core::G;
        self.cornering_c1 = coeff / (1.0 - 0.5 / q);
        self.cornering_c2 = self.cornering_c1 / (2.0 * q * f0);
    }

    /// CommonRoad vehicle 2, BMW 320i (rear-wheel drive; drag 0.30 x 1.93 m^2).
    pub fn bmw_320i() -> Self {
        let (kr, cr, share) = roll_axis(
            [1675.0 * LBF_FT, 1345.0 * LBF_FT],
            [122.3966 * LBF_FT, 112.9981 * LBF_FT],
            [4.55 * FT, 4.475 * FT],
            [-5100.155 * LBFT, -1949.82 * LBFT],
        );
        with_defaults(CarParams {
            name: "bmw-320i".into(),
            mass: 74.91452 * SLUG,
            sprung_mass: 66.17221 * SLUG,
            roll_inertia: 152.871 * LBFT,
            sprung_cg_height: 2.01355 * FT,
            cg_height: 1.886053 * FT,
            cg_to_front: 3.793293 * FT,
            cg_to_rear: 4.667707 * FT,
            roll_stiffness: kr,
            roll_damping: cr,
            wheel_radius: 0.344,
            wheel_inertia: 1.7,
            drag_area: 0.30 * 1.93,
            air_density: 1.204,
            rolling_resistance: 0.012,
            brake_front_share: 0.66,
            driven: DrivenAxle::Rear,
            tyre: TyreParams::default(),
            yaw_inertia: 1321.416 * LBFT,
            pitch_inertia: 1154.888 * LBFT,
            pitch_stiffness: 0.0,
            pitch_damping: 0.0,
            track: [4.55 * FT, 4.475 * FT],
            roll_front_share: share,
            cornering_c1: 0.0,
            cornering_c2: 0.0,
        })
    }

    /// CommonRoad vehicle 1, Ford Escort (front-wheel drive; drag 0.34 x 1.85 m^2).
    /// CommonRoad publishes this set in SI already.
    pub fn ford_escort() -> Self {
        let (kr, cr, share) = roll_axis(
            [21898.33, 21898.33],
            [1459.39, 1459.39],
            [1.389888, 1.423416],
            [-12880.27, 0.0],
        );
        with_defaults(CarParams {
            name: "ford-escort".into(),
            mass: 1225.888,
            sprung_mass: 1094.543,
            roll_inertia: 244.047,
            sprung_cg_height: 0.59436,
            cg_height: 0.557784,
            cg_to_front: 0.88392,
            cg_to_rear: 1.50876,
            roll_stiffness: kr,
            roll_damping: cr,
            wheel_radius: 0.344,
            wheel_inertia: 1.7,
            drag_area: 0.34 * 1.85,
            air_density: 1.204,
            rolling_resistance: 0.012,
            brake_front_share: 0.76,
            driven: DrivenAxle::Front,
            tyre: TyreParams::default(),
            yaw_inertia: 1538.853371,
            pitch_inertia: 1342.259768,
            pitch_stiffness: 0.0,
            pitch_damping: 0.0,
            track: [1.389888, 1.423416],
            roll_front_share: share,
            cornering_c1: 0.0,
            cornering_c2: 0.0,
        })
    }

    /// CommonRoad vehicle 3, VW Vanagon (rear-wheel drive; drag 0.44 x 2.9 m^2).
    pub fn vw_vanagon() -> Self {
        let (kr, cr, share) = roll_axis(
            [2300.0 * LBF_FT, 2680.0 * LBF_FT],
            [164.8335 * LBF_FT, 189.7866 * LBF_FT],
            [5.165 * FT, 5.065 * FT],
            [-25038.92 * LBFT, -5702.369 * LBFT],
        );
        with_defaults(CarParams {
            name: "vw-vanagon".into(),
            mass: 101.3367 * SLUG,
            sprung_mass: 90.21635 * SLUG,
            roll_inertia: 353.9445 * LBFT,
            sprung_cg_height: 2.639405 * FT,
            cg_height: 2.453467 * FT,
            cg_to_front: 3.775563 * FT,
            cg_to_rear: 4.334437 * FT,
            roll_stiffness: kr,
            roll_damping: cr,
            wheel_radius: 0.344,
            wheel_inertia: 1.7,
            drag_area: 0.44 * 2.9,
            air_density: 1.204,
            rolling_resistance: 0.012,
            brake_front_share: 0.64,
            driven: DrivenAxle::Rear,
            tyre: TyreParams::default(),
            yaw_inertia: 1824.078 * LBFT,
            pitch_inertia: 1625.825 * LBFT,
            pitch_stiffness: 0.0,
            pitch_damping: 0.0,
            track: [5.165 * FT, 5.065 * FT],
            roll_front_share: share,
            cornering_c1: 0.0,
            cornering_c2: 0.0,
        })
    }

    /// Preset names.
    pub const PRESETS: [&'static str; 3] = ["bmw-320i", "ford-escort", "vw-vanagon"];

    /// A preset by name.
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "bmw-320i" => Some(Self::bmw_320i()),
            "ford-escort" => Some(Self::ford_escort()),
            "vw-vanagon" => Some(Self::vw_vanagon()),
            _ => None,
        }
    }

    /// What the observers need to know of this car: its masses, geometry,
    /// drag and suspension, but not its tyre. A user knows the car's
    /// make and springs, not the cornering stiffness of the tyres fitted,
    /// so `rear_cornering` is the observers' population-typical
    /// [`leanest_core::observer::side_slip::TYPICAL_REAR_CORNERING`], not
    /// this car's [`Self::rear_cornering_coefficient`] (set that on the
    /// returned model where it was measured).
    pub fn model(&self) -> CarModel {
        CarModel {
            mass: self.mass,
            wheel_radius: self.wheel_radius,
            wheel_inertia: self.wheel_inertia,
            drag_area: self.drag_area,
            air_density: self.air_density,
            rolling_resistance: self.rolling_resistance,
            sprung_mass: self.sprung_mass,
            roll_arm: self.sprung_cg_height,
            roll_inertia: self.roll_inertia,
            roll_stiffness: self.roll_stiffness,
            roll_damping: self.roll_damping,
            cg_to_rear: self.cg_to_rear,
            rear_cornering: leanest_core::observer::side_slip::TYPICAL_REAR_CORNERING,
        }
    }

    /// The rear axle's cornering stiffness per unit of its static load at
    /// zero lateral transfer, `(c1 Fz - c2 Fz^2) / Fz` with `Fz` one rear
    /// wheel's static load, 1/rad.
    pub fn rear_cornering_coefficient(&self) -> f64 {
        let fz = self.static_wheel_load(1);
        if fz > 0.0 {
            super::lateral::wheel_stiffness(self, fz) / fz
        } else {
            0.0
        }
    }

    /// Check the values a simulation divides by or needs positive.
    pub fn check(&self) -> Result<(), CarConfigError> {
        let t = &self.tyre;
        let positive = [
            ("vehicle.mass", self.mass),
            ("vehicle.sprung_mass", self.sprung_mass),
            ("vehicle.roll_inertia", self.roll_inertia),
            ("vehicle.roll_stiffness", self.roll_stiffness),
            ("vehicle.wheel_radius", self.wheel_radius),
            ("vehicle.wheel_inertia", self.wheel_inertia),
            ("vehicle.cg_to_front", self.cg_to_front),
            ("vehicle.cg_to_rear", self.cg_to_rear),
            ("vehicle.tyre.shape", t.shape),
            ("vehicle.tyre.peak", t.peak),
            ("vehicle.tyre.slip_stiffness", t.slip_stiffness),
            ("vehicle.tyre.mu_scale", t.mu_scale),
            ("vehicle.yaw_inertia", self.yaw_inertia),
            ("vehicle.pitch_inertia", self.pitch_inertia),
            ("vehicle.pitch_stiffness", self.pitch_stiffness),
            ("vehicle.track[0]", self.track[0]),
            ("vehicle.track[1]", self.track[1]),
            ("vehicle.cornering_c1", self.cornering_c1),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(CarConfigError::NotPositive { name, value });
            }
        }
        let nonneg = [
            ("vehicle.roll_damping", self.roll_damping),
            ("vehicle.drag_area", self.drag_area),
            ("vehicle.air_density", self.air_density),
            ("vehicle.rolling_resistance", self.rolling_resistance),
            ("vehicle.sprung_cg_height", self.sprung_cg_height),
            ("vehicle.cg_height", self.cg_height),
            ("vehicle.pitch_damping", self.pitch_damping),
            ("vehicle.cornering_c2", self.cornering_c2),
            ("vehicle.roll_front_share", self.roll_front_share),
        ];
        for (name, value) in nonneg {
            if !(value.is_finite() && value >= 0.0) {
                return Err(CarConfigError::Negative { name, value });
            }
        }
        if self.sprung_mass > self.mass {
            return Err(CarConfigError::SprungMass {
                sprung_mass: self.sprung_mass,
                mass: self.mass,
            });
        }
        if !(0.0..=1.0).contains(&self.brake_front_share) {
            return Err(CarConfigError::BrakeShare {
                value: self.brake_front_share,
            });
        }
        Ok(())
    }
}
