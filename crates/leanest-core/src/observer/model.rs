//! The car model the observers invert, and one sample of the car's sensors.

/// Physical parameters of a car as the observers see them (SI units).
///
/// Longitudinal model (Jaballah et al. eq. 1-2, plus rolling resistance):
///
/// ```text
/// M vx'      = Fx - 0.5 rho Cx A vx^2 - M g sin(sigma) - Crr M g cos(sigma)
/// J omega'   = Tf - Re Fx         (all four wheels: J = 4 J_wheel, Fx total)
/// ```
///
/// Roll model about a roll axis on the road (sprung mass `Ms` at height `h`,
/// accelerometer at the sprung mass's centre of gravity):
///
/// ```text
/// Jxx rho'' + Cr rho' + Kr rho = -Ms h ay_s
/// ```
///
/// where `ay_s` is the body-frame lateral specific force. The gravity and
/// centripetal terms of the paper's right-hand side are exactly `-ay_s`
/// (a pendulum feels only specific force), see [`crate::observer::bank`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarModel {
    /// Total mass `M`, kg.
    pub mass: f64,
    /// Effective rolling radius `Re`, m.
    pub wheel_radius: f64,
    /// Spin inertia of ONE wheel (with its share of the driveline), kg m^2.
    pub wheel_inertia: f64,
    /// Drag area `Cx A`, m^2.
    pub drag_area: f64,
    /// Air density `rho`, kg/m^3.
    pub air_density: f64,
    /// Rolling-resistance coefficient `Crr`.
    pub rolling_resistance: f64,
    /// Sprung mass `Ms`, kg.
    pub sprung_mass: f64,
    /// Height `h` of the sprung mass's centre of gravity above the roll axis, m.
    pub roll_arm: f64,
    /// Roll inertia of the sprung mass about its centre of gravity `Jxx`, kg m^2.
    pub roll_inertia: f64,
    /// Roll stiffness `Kr`, N m/rad.
    pub roll_stiffness: f64,
    /// Roll damping `Cr`, N m s/rad.
    pub roll_damping: f64,
    /// Distance `lr` from the centre of gravity back to the rear axle, m
    /// (for the side slip of [`crate::observer::side_slip`]).
    pub cg_to_rear: f64,
    /// Rear axle's cornering stiffness per unit of its static load, `kr =
    /// Cr / Fzr`, 1/rad (0: no side-slip model).
    pub rear_cornering: f64,
}

impl CarModel {
    /// Roll compliance `k = Ms h / Kr`, rad per m/s^2 of lateral specific
    /// force (its steady roll gradient:
    /// [`crate::observer::roll_gradient::gradient_from_compliance`]).
    pub fn roll_compliance(&self) -> f64 {
        self.sprung_mass * self.roll_arm / self.roll_stiffness
    }

    /// Aerodynamic drag `0.5 rho Cx A v^2`, N (signed with `v`).
    pub fn drag(&self, v: f64) -> f64 {
        0.5 * self.air_density * self.drag_area * v * crate::math::fabs(v)
    }

    /// Mass with the four wheels' spin inertia, `Me = M + 4 Jw / Re^2`, kg:
    /// the inertia the drive torque accelerates (`Me vx' = Tf/Re - D - M g
    /// (sin sigma + Crr cos sigma)`, wheel and body equations summed).
    pub fn effective_mass(&self) -> f64 {
        self.mass + 4.0 * self.wheel_inertia / (self.wheel_radius * self.wheel_radius)
    }

    /// The known part `u` of the wheel's acceleration at wheel speed
    /// `omega` and total torque `tf`: `omega' = u + d` with
    /// `u = (Tf/Re - D(Re omega)) / (Me Re)` and the slope's share
    /// `d = -M g (sin sigma + Crr cos sigma) / (Me Re)`.
    pub fn wheel_drive(&self, omega: f64, tf: f64) -> f64 {
        let re = self.wheel_radius;
        (tf / re - self.drag(re * omega)) / (self.effective_mass() * re)
    }

    /// The slope's share `d` of the wheel's acceleration (see
    /// [`CarModel::wheel_drive`]), rad/s^2.
    pub fn wheel_grade(&self, slope: f64) -> f64 {
        let s = crate::math::sin(slope) + self.rolling_resistance * crate::math::cos(slope);
        -self.mass * crate::G * s / (self.effective_mass() * self.wheel_radius)
    }

    /// Bound on `|d'|` for a slope rate bound `slope_rate` (rad/s):
    /// `|d'| = M g |cos sigma - Crr sin sigma| |sigma'| / (Me Re)
    /// <= M g sqrt(1 + Crr^2) |sigma'| / (Me Re)`, rad/s^3.
    pub fn wheel_grade_rate(&self, slope_rate: f64) -> f64 {
        let c = self.rolling_resistance;
        self.mass * crate::G * crate::math::sqrt(1.0 + c * c) * crate::math::fabs(slope_rate)
            / (self.effective_mass() * self.wheel_radius)
    }

    /// Whether every parameter is finite and positive where it must be
    /// (rolling resistance and damping may be zero).
    pub fn is_valid(&self) -> bool {
        let pos = [
            self.mass,
            self.wheel_radius,
            self.sprung_mass,
            self.roll_stiffness,
        ];
        let nonneg = [
            self.wheel_inertia,
            self.drag_area,
            self.air_density,
            self.rolling_resistance,
            self.roll_arm,
            self.roll_inertia,
            self.roll_damping,
            self.cg_to_rear,
            self.rear_cornering,
        ];
        pos.iter().all(|x| x.is_finite() && *x > 0.0)
            && nonneg.iter().all(|x| x.is_finite() && *x >= 0.0)
    }

    /// Slope from the net road-plane force per unit weight
    /// `s = (Fx - drag - M vx') / (M g) = sin(sigma) + Crr cos(sigma)`,
    /// solved exactly: `sigma = asin(clamp(s / sqrt(1 + Crr^2))) - atan(Crr)`.
    pub fn slope_from_ratio(&self, s: f64) -> f64 {
        let c = self.rolling_resistance;
        let k = crate::math::sqrt(1.0 + c * c);
        crate::math::asin((s / k).clamp(-1.0, 1.0)) - crate::math::atan(c)
    }
}

/// One sample of a car's sensors (canonical log columns). A missing channel
/// is NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarSample {
    /// Wheel angular speeds FL, FR, RL, RR, rad/s.
    pub wheel_speed: [f64; 4],
    /// Total wheel torque (drive positive, brake negative), N m.
    pub drive_torque: f64,
    /// Longitudinal specific force, m/s^2.
    pub acc_x: f64,
    /// Lateral specific force, m/s^2.
    pub acc_y: f64,
    /// Roll-rate gyro, rad/s.
    pub gyro_x: f64,
    /// Yaw-rate gyro, rad/s.
    pub gyro_z: f64,
}

impl Default for CarSample {
    fn default() -> Self {
        CarSample {
            wheel_speed: [f64::NAN; 4],
            drive_torque: f64::NAN,
            acc_x: f64::NAN,
            acc_y: f64::NAN,
            gyro_x: f64::NAN,
            gyro_z: f64::NAN,
        }
    }
}

/// A car log's sensor columns, borrowed: one [`CarSample`] per row.
#[derive(Debug, Clone, Copy)]
pub struct CarColumns<'a> {
    /// `wheel_speed_fl`, `_fr`, `_rl`, `_rr`, rad/s.
    pub wheel_speed: [&'a [f64]; 4],
    /// `drive_torque`, N m.
    pub drive_torque: &'a [f64],
    /// `acc_x`, m/s^2.
    pub acc_x: &'a [f64],
    /// `acc_y`, m/s^2.
    pub acc_y: &'a [f64],
    /// `gyro_x`, rad/s.
    pub gyro_x: &'a [f64],
    /// `gyro_z`, rad/s.
    pub gyro_z: &'a [f64],
}

impl<'a> CarColumns<'a> {
    /// The four wheel-speed columns, `wheel_speed` in field order (front
    /// left, front right, rear left, rear right).
    pub const WHEEL_SPEED_NAMES: [&'static str; 4] = [
        "wheel_speed_fl",
        "wheel_speed_fr",
        "wheel_speed_rl",
        "wheel_speed_rr",
    ];

    /// The canonical column names, in field order.
    pub const NAMES: [&'static str; 9] = [
        Self::WHEEL_SPEED_NAMES[0],
        Self::WHEEL_SPEED_NAMES[1],
        Self::WHEEL_SPEED_NAMES[2],
        Self::WHEEL_SPEED_NAMES[3],
        "drive_torque",
        "acc_x",
        "acc_y",
        "gyro_x",
        "gyro_z",
    ];

    /// The columns fetched by name; the first missing one's name as the
    /// error.
    pub fn from_fn(
        get: &dyn Fn(&str) -> Option<&'a [f64]>,
    ) -> Result<CarColumns<'a>, &'static str> {
        let mut c: [&'a [f64]; 9] = [&[]; 9];
        for (slot, name) in c.iter_mut().zip(Self::NAMES) {
            *slot = get(name).ok_or(name)?;
        }
        Ok(CarColumns {
            wheel_speed: [c[0], c[1], c[2], c[3]],
            drive_torque: c[4],
            acc_x: c[5],
            acc_y: c[6],
            gyro_x: c[7],
            gyro_z: c[8],
        })
    }

    /// Row `k` (a row past a column's end reads NaN there).
    pub fn sample(&self, k: usize) -> CarSample {
        let at = |c: &[f64]| c.get(k).copied().unwrap_or(f64::NAN);
        CarSample {
            wheel_speed: self.wheel_speed.map(at),
            drive_torque: at(self.drive_torque),
            acc_x: at(self.acc_x),
            acc_y: at(self.acc_y),
            gyro_x: at(self.gyro_x),
            gyro_z: at(self.gyro_z),
        }
    }
}
