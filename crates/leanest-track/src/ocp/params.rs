//! Parameters of the bike-rider model, its cost and its solver (Zignoli 2025,
//! docs/methods.md section 2.3), with the paper's values as defaults and TOML
//! overrides (`--params FILE`).
//!
//! ```toml
//! mass = 80.0          # kg
//! [weights]
//! lateral = 2.0        # dw_n, m
//! [solver]
//! max_iterations = 80
//! ```
//!
//! Unknown keys are errors: a typo must not silently leave a default.

use serde::{Deserialize, Serialize};

use super::segments::SegmentSettings;
use super::OcpError;
use crate::error::{check, Allowed, ParamError};

/// Balance lean at which a rider has fully moved to the inside
/// ([`Params::hang_off`]), rad (20 deg).
pub const HANG_OFF_FULL: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// Largest `|lean_lead|` accepted, s: a lean that leads the path by more
/// than a second is no longer the same corner at cycling speeds (10 m).
pub const MAX_LEAN_LEAD: f64 = 1.0;

/// Largest `smoothed_fix_lead` accepted, s: an alpha-beta tracker at
/// 1 Hz with alpha above 0.3 delays a turn by less than 2.5 s.
pub const MAX_SMOOTHED_FIX_LEAD: f64 = 2.5;

/// Largest `lean_smoothing` accepted, s: a lean smoothed over more than a
/// second no longer follows a corner's entry at all.
pub const MAX_LEAN_SMOOTHING: f64 = 1.0;

/// Physical parameters of the point-mass inverted-pendulum bike-rider.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Rider plus bike mass m, kg (76 + 9).
    pub mass: f64,
    /// Centre-of-mass height h above the contact line, m.
    pub cog_height: f64,
    /// Roll moment of inertia about the contact line Ix, kg m^2.
    pub roll_inertia: f64,
    /// Wheelbase L, m.
    pub wheelbase: f64,
    /// Rolling-resistance coefficient Crr.
    pub rolling_resistance: f64,
    /// Aerodynamic drag coefficient kv in `F = kv * v^2`, kg/m (0.5 CD A rho).
    pub drag: f64,
    /// Largest pedalling power W_max, W (`W_n = 1`).
    pub power_max: f64,
    /// Largest braking power, W (`W_n = -1`).
    ///
    /// **Not the paper's value.** The paper's symmetric bound `|W_n| <= 1`
    /// makes this equal to `power_max` (1200 W), which lets the model brake
    /// at only `1200 / (m v)` = 1.1 m/s^2 at 13 m/s (0.4 m/s^2 on a -7 %
    /// descent, where gravity pushes 58 N). Brakes are not power-limited:
    /// a road bike's deceleration is limited by tyre grip and pitch-over,
    /// about 0.6 g with the rider's centre of mass 1 m up. 85 kg at 0.6 g
    /// from 20 m/s dissipates 10 kW, so 10 kW lets the model brake as a
    /// rider can up to 20 m/s (the `acc_long_max` bound still applies).
    /// With 1200 W the model cannot shed speed before a hairpin as a rider
    /// does: it arrives too fast, saturates `acc_lat_max` and leaves the
    /// path (docs/methods.md section 2.6).
    pub brake_power_max: f64,
    /// Part of the normalised brake range over which the drive power's
    /// slope blends from `power_max` to `brake_power_max`
    /// ([`super::model::drive`]): the brake comes on progressively, and the
    /// dynamics stay twice differentiable where a rider goes from pedalling
    /// to braking. 0.02 (2 % of the brake range, 112 W of braking at the
    /// band's end); 0 is a sharp switch at `W_n = 0`.
    pub brake_engage: f64,
    /// Largest rate of power W_dot_max, W/s (scales the power-rate cost).
    pub power_rate_max: f64,
    /// Largest steering angle delta_max, rad (`delta_n = 1`).
    pub steer_max: f64,
    /// Largest steering rate delta_dot_max, rad/s (scales the steering-rate cost).
    pub steer_rate_max: f64,
    /// Largest longitudinal acceleration |ax|, m/s^2.
    pub acc_long_max: f64,
    /// Largest lateral acceleration |ay|, m/s^2.
    pub acc_lat_max: f64,
    /// Gravity g, m/s^2 (the paper's 9.81).
    pub gravity: f64,
    /// Lean above which the rider does not pedal, rad (15 degrees).
    pub no_pedal_roll: f64,
    /// Width of the smooth step that takes the power cap from 1 to 0 just
    /// below `no_pedal_roll`, rad.
    pub no_pedal_width: f64,
    /// Time by which the rider's lean leads the path, s (0, the paper's
    /// model, by default).
    ///
    /// Not part of the optimal control: a rider leans before the path bends
    /// (countersteering tips the machine first), which neither the steady
    /// balance nor the paper's pendulum, both driven by the path's own
    /// curvature, can show. Both methods' roll is read `lean_lead` ahead
    /// along the path: `phi(t) = phi_model(s + v lean_lead)` (the steady
    /// one smoothed over `lean_smoothing`, [`super::rider`]). With an
    /// antenna mount the led lean also places the antenna: its offset
    /// correction (with the smoothing) and the swing the course fit models
    /// (by the lead alone: its rate is averaged over a fix interval, wider
    /// than a rider's smoothing)
    /// ([`crate::clothoid::CourseCurvature`]), so the curvature moves too;
    /// nothing else changes. GPS alone cannot observe it; `estimate gps --reference imu`
    /// measures it for a rider from a ride logged with an IMU (the lag of
    /// the balance of the IMU's own yaw rate and speed behind its roll).
    pub lean_lead: f64,
    /// Lead added to `lean_lead`, s, on a ride with positions only (no
    /// Doppler course) whose fixes look smoothed by the receiver
    /// ([`crate::fix_smoothing::receiver_smoothed`]: about 1 Hz fixes),
    /// in full at the heaviest smoothing and in part at lighter
    /// ([`crate::fix_smoothing::lead_share`]); 0 by default.
    ///
    /// A bike computer's position filter makes the fitted path bend late,
    /// by more than the receiver's latency the bicycle presets' lead
    /// already covers: the turns of an alpha-beta tracker's output lag its
    /// input by 0.1-2.2 s at the frequencies a bicycle turns at 1 Hz
    /// (`-arg H(e^{iw})/w`, w = 0.1-0.5 rad per fix, alpha 0.3-0.5;
    /// [`crate::fix_smoothing`] has `H`). It adds to a lead given with
    /// `--lean-lead`: `--reference imu` measures the rider's lead against
    /// the IMU's own balance, which no receiver filter delays. A params
    /// file's `smoothed_fix_lead = 0` turns it off.
    pub smoothed_fix_lead: f64,
    /// Largest departure of the tracker's speed from the GPS speed, m/s, at
    /// which a fix keeps the tracker's roll; a fix further off takes the
    /// steady balance instead, reported as a fallback
    /// ([`super::departure`]: the lean scales with the speed squared, and
    /// a tracker several `weights.speed` off the measured speed has left
    /// it). 0 (the default) keeps every fix's tracker roll.
    pub speed_departure: f64,
    /// Standard deviation of the Gaussian over which the rider's lean
    /// smooths the model's, s (0, the paper's model, by default).
    ///
    /// Like `lean_lead`, not part of the optimal control: a body does not
    /// snap from one lean to the next. The steady method's roll is its
    /// balance averaged with a Gaussian weight in time around the led
    /// station ([`super::rider`]). The OCP's is only led: its pendulum's
    /// own response already smooths the balance, over `1/omega` = 0.30 s
    /// each side, wider than a rider's smoothing, so smoothing it again
    /// would change little. At 0 the steady method takes its balance
    /// through the machine's pendulum instead ([`crate::steady`]); a
    /// smoothing replaces that kernel, being measured against the plain
    /// balance. `estimate gps --reference imu` measures it with the lead.
    pub lean_smoothing: f64,
    /// Tyre cross-section radius ct, m (0: a thin disc).
    ///
    /// The model's roll is the lean of the line from the contact point to
    /// the combined centre of mass of machine and rider, the balance
    /// `tan(phi0) = a_y / g`: that is what GPS observes. The machine's
    /// symmetry plane leans differently ([`Params::machine_lean`]): further
    /// on a toroidal tyre, which touches the road beside its crown
    /// (docs/methods.md section 1.6, `leanest_core::roll::tyre`), and less when
    /// the rider hangs off ([`Params::hang_off`]). Every reported roll is
    /// the machine's. The tyre alone adds 0.45 deg on a road bike (ct 12 mm,
    /// h 1 m, 40 deg) and 6.2 deg on a sport motorcycle at 45 deg (ct 80 mm,
    /// h 0.6 m).
    pub tyre_radius: f64,
    /// How far the rider moves the combined centre of mass off the
    /// machine's symmetry plane towards the inside of a corner, m (0: the
    /// rider leans with the machine).
    ///
    /// Road riders lean with the machine; on a track they hang off, the
    /// body's centre 0.2-0.35 m inside the machine's plane, which with an
    /// 80 kg rider on a 270 kg total moves the combined centre by
    /// `80 / 270 * 0.3` = 0.09 m. The machine then leans less than the
    /// balance by `psi = atan(d / (h - ct))` ([`Params::machine_lean`]). The
    /// offset grows in proportion to the lean up to [`HANG_OFF_FULL`]:
    /// riders move onto the inside as they tip in and sit upright on
    /// straights, and the machine never ends up leaning out of a turn.
    pub hang_off: f64,
    /// Where the ride is split into segments solved on their own
    /// ([`super::segments`]).
    pub segments: SegmentSettings,
    /// Cost weights.
    pub weights: Weights,
    /// Solver settings.
    pub solver: SolverSettings,
}

/// The cost's scales: each term is `(value / scale)^2` per second.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Weights {
    /// dw_v: speed error scale, m/s.
    pub speed: f64,
    /// dw_n: lateral offset scale, m.
    pub lateral: f64,
    /// dw_delta: steering-rate scale, in units of delta_dot_max.
    pub steer_rate: f64,
    /// dw_W: power-rate scale, in units of W_dot_max.
    pub power_rate: f64,
    /// Weight of the paper's minimum-time term `1` in J3 (per second). The
    /// paper's J3 reads `1 + ...`: a minimum-time term in a tracking
    /// problem, or an artefact of the extracted text; 0 by default
    /// (docs/methods.md section 2.6).
    pub time: f64,
    /// Terminal weight on roll (rad^-2) and roll rate ((rad/s)^-2): the
    /// paper leaves the end free, which leaves the unstable pendulum's
    /// growing mode unpenalised; an upright end selects the bounded roll.
    pub terminal_roll: f64,
    /// Exterior-penalty weight rho on bound violations (per metre).
    pub penalty: f64,
}

/// Gauss-Newton / Riccati solver settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSettings {
    /// Most Gauss-Newton iterations.
    pub max_iterations: usize,
    /// Converged when the predicted decrease of a full step is below
    /// `tolerance * max(J, 1)`: 1e-3, a further step would lower the cost
    /// by under 0.1 %. A tighter tolerance costs iterations and moves the
    /// roll by far less than the method's own error.
    pub tolerance: f64,
    /// Converged when, after the Gauss-Newton test, the predicted decrease
    /// of a full second-order (DDP) step, the estimate of `J - J*`, is
    /// below `newton_tolerance * max(J, 1)` ([`super::solver`]); 0 (the
    /// default) stops at the Gauss-Newton test. 1e-10 gives the cost to
    /// ~1e-10 of the local minimum, at several times the solve's time
    /// (the 300 m corner: 54 second-order sweeps, each about ten
    /// Gauss-Newton sweeps, after 106 Gauss-Newton ones), which the GPS
    /// pipeline does not spend: there the Gauss-Newton stop was 1.6e-5
    /// of J above the minimum (`bench ocp`, column "tight").
    pub newton_tolerance: f64,
    /// Most second-order steps after the Gauss-Newton test (each sweep
    /// costs about ten Gauss-Newton sweeps); a solve that needs more ends
    /// unconverged.
    pub newton_iterations: usize,
    /// Lowest speed a trial trajectory may reach, m/s (the model divides by v).
    pub min_speed: f64,
    /// Length of ride each window keeps, m ([`super::window`]); 0 solves
    /// the whole ride at once. 1 km: long enough that a window's
    /// iterations are few (one hard corner shortens the shared line-search
    /// step over only its own window), short enough that they do not grow
    /// with the ride.
    pub window: f64,
    /// Iterations the direct solve at the no-pedalling cap may take before
    /// the continuation over the cap is run instead
    /// ([`super::continuation`]); 0 always runs the continuation. 40:
    /// enough for a window that converges directly to do so, few enough
    /// that one that stalls hands over to the continuation early
    /// ([`super::Track::synthetic`] is the road to re-tune it on).
    pub direct_iterations: usize,
    /// Length each window runs past the part it keeps, m: its solution there
    /// is discarded, so the terminal condition's edge effect, which decays
    /// over the pendulum's and the speed's settling length (tens of
    /// metres), is not kept.
    pub window_overlap: f64,
    /// Whether each window is also solved from the warm start with its
    /// roll held under the no-pedalling band, the lower-cost answer kept
    /// (`ocp/starts.rs`): the cap's minima depend on the start, and on
    /// the 300 m corner this one is 38 % lower. It doubles the solve
    /// where the guess leans past the band.
    pub cap_free_start: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            mass: 85.0,
            cog_height: 1.0,
            roll_inertia: 77.0,
            wheelbase: 1.4,
            rolling_resistance: 0.004,
            drag: 0.15,
            power_max: 1200.0,
            brake_power_max: 10_000.0,
            brake_engage: 0.02,
            power_rate_max: 50.0,
            steer_max: 0.52,
            steer_rate_max: 0.52,
            acc_long_max: 9.81,
            acc_lat_max: 9.81,
            gravity: 9.81,
            no_pedal_roll: 15f64.to_radians(),
            no_pedal_width: 3f64.to_radians(),
            lean_lead: 0.0,
            smoothed_fix_lead: 0.0,
            speed_departure: 0.0,
            lean_smoothing: 0.0,
            tyre_radius: 0.0,
            hang_off: 0.0,
            segments: SegmentSettings::default(),
            weights: Weights::default(),
            solver: SolverSettings::default(),
        }
    }
}

impl Default for Weights {
    fn default() -> Self {
        // Chosen on the home scenarios before the tune/test split (the
        // weights of the tracking cost); not yet re-checked on tune
        // (`bench gps --split tune`).
        Weights {
            speed: 1.0,
            lateral: 1.0,
            steer_rate: 10.0,
            power_rate: 10.0,
            time: 0.0,
            terminal_roll: 100.0,
            penalty: 1.0e3,
        }
    }
}

impl Default for SolverSettings {
    fn default() -> Self {
        // Window, overlap and tolerance chosen on the home scenarios
        // before the tune/test split for cost; not yet re-checked on tune.
        SolverSettings {
            max_iterations: 100,
            tolerance: 1e-3,
            newton_tolerance: 0.0,
            newton_iterations: 200,
            min_speed: 0.5,
            window: 1000.0,
            direct_iterations: 40,
            window_overlap: 200.0,
            cap_free_start: true,
        }
    }
}

impl Params {
    /// Time constant of the linearised roll pendulum,
    /// `sqrt(roll_inertia / (mass g cog_height))`, s
    /// ([`crate::steady::pendulum_time`]): the model's
    /// `phi'' = (m h / Ix)(g phi - ay)` reads `phi - T^2 phi'' = ay / g`.
    pub fn pendulum_time(&self) -> f64 {
        (self.roll_inertia / (self.mass * self.gravity * self.cog_height)).sqrt()
    }

    /// The machine's lean for the balance lean `phi0` of the combined
    /// centre of mass G, rad.
    ///
    /// In the plane normal to the path, with the road level, the contact
    /// point P, the crown centre C = P + ct (road normal) and G = C + a u +
    /// d n (u the machine's plane, n its normal towards the inside, a = h -
    /// ct, d = [`Params::hang_off`]). With `rho = sqrt(a^2 + d^2)` and `psi =
    /// atan(d / a)`, G = C + rho (sin(phi + psi), cos(phi + psi)), so the
    /// sine rule in triangle P-C-G gives, for the balance `tan(phi0) =
    /// G_x / G_y`:
    ///
    /// ```text
    /// phi = phi0 + asin(ct sin(phi0) / rho) - psi
    /// ```
    ///
    /// (the tyre correction of docs/methods.md section 1.6 for d = 0;
    /// section 1.7 derives this form), with psi
    /// taking the turn's side, and `d` ramped in linearly up to
    /// [`HANG_OFF_FULL`] of balance lean. Below it `psi < (d / a) |phi0| /
    /// HANG_OFF_FULL`, which is under half of `|phi0|` for any
    /// `d <= a / 2` (0.29 for the 0.09 m of the track preset), so the
    /// machine's lean keeps the balance's sign and grows with it.
    pub fn machine_lean(&self, phi0: f64) -> f64 {
        if self.tyre_radius <= 0.0 && self.hang_off <= 0.0 {
            return phi0;
        }
        let a = self.cog_height - self.tyre_radius;
        let d = self.hang_off * (phi0.abs() / HANG_OFF_FULL).min(1.0);
        let rho = a.hypot(d);
        let psi = d.atan2(a);
        phi0 + (self.tyre_radius * phi0.sin() / rho)
            .clamp(-1.0, 1.0)
            .asin()
            - psi * phi0.signum()
    }

    /// The defaults with the overrides in the TOML text `text`.
    pub fn from_toml(text: &str) -> Result<Params, OcpError> {
        let p: Params = toml::from_str(text)?;
        p.validate()?;
        Ok(p)
    }

    /// Check every value is usable (positive where the model divides by it).
    pub fn validate(&self) -> Result<(), OcpError> {
        let positive = [
            ("mass", self.mass),
            ("cog_height", self.cog_height),
            ("roll_inertia", self.roll_inertia),
            ("wheelbase", self.wheelbase),
            ("power_max", self.power_max),
            ("brake_power_max", self.brake_power_max),
            ("power_rate_max", self.power_rate_max),
            ("steer_max", self.steer_max),
            ("steer_rate_max", self.steer_rate_max),
            ("acc_long_max", self.acc_long_max),
            ("acc_lat_max", self.acc_lat_max),
            ("gravity", self.gravity),
            ("no_pedal_roll", self.no_pedal_roll),
            ("no_pedal_width", self.no_pedal_width),
            ("weights.speed", self.weights.speed),
            ("weights.lateral", self.weights.lateral),
            ("weights.steer_rate", self.weights.steer_rate),
            ("weights.power_rate", self.weights.power_rate),
            ("weights.terminal_roll", self.weights.terminal_roll),
            ("weights.penalty", self.weights.penalty),
            ("solver.tolerance", self.solver.tolerance),
            ("solver.min_speed", self.solver.min_speed),
        ];
        let non_negative = [
            ("rolling_resistance", self.rolling_resistance),
            ("drag", self.drag),
            ("brake_engage", self.brake_engage),
            ("speed_departure", self.speed_departure),
            ("weights.time", self.weights.time),
            ("solver.newton_tolerance", self.solver.newton_tolerance),
            ("solver.window", self.solver.window),
            ("solver.window_overlap", self.solver.window_overlap),
        ];
        for (name, v) in positive {
            check(name, v, Allowed::Positive)?;
        }
        for (name, v) in non_negative {
            check(name, v, Allowed::NonNegative)?;
        }
        check(
            "lean_lead",
            self.lean_lead,
            Allowed::Between {
                min: -MAX_LEAN_LEAD,
                max: MAX_LEAN_LEAD,
                unit: "s",
            },
        )?;
        check(
            "smoothed_fix_lead",
            self.smoothed_fix_lead,
            Allowed::Between {
                min: 0.0,
                max: MAX_SMOOTHED_FIX_LEAD,
                unit: "s",
            },
        )?;
        check(
            "lean_smoothing",
            self.lean_smoothing,
            Allowed::Between {
                min: 0.0,
                max: MAX_LEAN_SMOOTHING,
                unit: "s",
            },
        )?;
        check(
            "tyre_radius",
            self.tyre_radius,
            Allowed::Below {
                min: 0.0,
                max: 0.5 * self.cog_height,
                what: "half the cog_height",
            },
        )?;
        let a_half = 0.5 * (self.cog_height - self.tyre_radius);
        check(
            "hang_off",
            self.hang_off,
            Allowed::Between {
                min: 0.0,
                max: a_half,
                unit: "m (half the CoG's height above the tyre's crown)",
            },
        )?;
        self.segments.validate()?;
        if self.no_pedal_width >= self.no_pedal_roll {
            return Err(ParamError::NotSmaller {
                name: "no_pedal_width",
                value: self.no_pedal_width,
                other: "no_pedal_roll",
                limit: self.no_pedal_roll,
            }
            .into());
        }
        if self.solver.max_iterations == 0 {
            return Err(ParamError::TooSmall {
                name: "solver.max_iterations",
                value: 0,
                min: 1,
            }
            .into());
        }
        Ok(())
    }
}
