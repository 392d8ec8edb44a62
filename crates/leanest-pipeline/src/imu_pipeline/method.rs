//! Every roll method by name, what it needs from a log, and how it is built
//! from the calibrated zero rates.

use std::fmt;
use std::str::FromStr;

use leanest_core::ahrs::{madgwick::DEFAULT_BETA, mahony::DEFAULT_KI, mahony::DEFAULT_KP};
use leanest_core::ahrs::{
    FusionAhrs, FusionConfig, Inclinometer, Madgwick, Mahony, NaiveIntegration,
};
use leanest_core::roll::{
    BlendConfig, BlendedRoll, GyroLfMode, GyroRoll, GyroZero, ImuSample, LeanLeadMode,
    RollEstimate, RollEstimator, SpeedRoll, SplitConfig, WarpingFunction,
};
use leanest_core::split::DEFAULT_FC_HZ;

use super::calibration::CalibrationWindow;

/// A roll estimator of `leanest-core`, by its command-line name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ImuMethod {
    /// Boniolo: HF roll + speed-based LF (`gyro_x`, `gyro_z`, `speed`).
    Speed,
    /// Boniolo: HF roll + gyro-based LF, least squares over every gyro.
    Gyro,
    /// Kalman blend of the roll-rate gyro with both LF methods.
    Blend,
    /// Baseline: integrate the roll-rate gyro.
    Naive,
    /// Baseline: accelerometer `atan2` inclinometer.
    Inclinometer,
    /// Baseline: Madgwick AHRS, library default gain.
    Madgwick,
    /// Baseline: Mahony AHRS, library default gains.
    Mahony,
    /// Baseline: rejection-style complementary AHRS (x-io Fusion style).
    Fusion,
}

impl ImuMethod {
    /// Every method, Boniolo's and the blend first, then the baselines.
    pub const ALL: [ImuMethod; 8] = [
        ImuMethod::Speed,
        ImuMethod::Gyro,
        ImuMethod::Blend,
        ImuMethod::Naive,
        ImuMethod::Inclinometer,
        ImuMethod::Madgwick,
        ImuMethod::Mahony,
        ImuMethod::Fusion,
    ];

    /// Command-line name.
    pub fn name(self) -> &'static str {
        match self {
            ImuMethod::Speed => "speed",
            ImuMethod::Gyro => "gyro",
            ImuMethod::Blend => "blend",
            ImuMethod::Naive => "naive",
            ImuMethod::Inclinometer => "inclinometer",
            ImuMethod::Madgwick => "madgwick",
            ImuMethod::Mahony => "mahony",
            ImuMethod::Fusion => "fusion",
        }
    }

    /// What the method needs, in words (for errors and `--help`).
    pub fn needs(self) -> &'static str {
        match self {
            ImuMethod::Speed => "gyro_x, gyro_z and speed",
            ImuMethod::Gyro => "gyro_x and two of gyro_y, gyro_z, gyro_y45, gyro_z45",
            ImuMethod::Blend => "gyro_x, gyro_z and speed or one of gyro_y, gyro_y45, gyro_z45",
            ImuMethod::Naive => "gyro_x",
            ImuMethod::Inclinometer => "acc_x, acc_y and acc_z",
            ImuMethod::Madgwick | ImuMethod::Mahony | ImuMethod::Fusion => {
                "gyro_x, gyro_y, gyro_z, acc_x, acc_y and acc_z"
            }
        }
    }

    /// The columns missing from `has` for this method (empty: runnable).
    pub fn missing(self, has: &dyn Fn(&str) -> bool) -> Vec<String> {
        let all = |cols: &[&str]| -> Vec<String> {
            cols.iter()
                .filter(|c| !has(c))
                .map(|c| c.to_string())
                .collect()
        };
        let any = |cols: &[&str]| -> Vec<String> {
            if cols.iter().any(|c| has(c)) {
                Vec::new()
            } else {
                vec![format!("one of {}", cols.join("/"))]
            }
        };
        let acc = ["acc_x", "acc_y", "acc_z"];
        match self {
            ImuMethod::Speed => all(&["gyro_x", "gyro_z", "speed"]),
            ImuMethod::Gyro => {
                let mut m = all(&["gyro_x"]);
                let n = ["gyro_y", "gyro_z", "gyro_y45", "gyro_z45"]
                    .iter()
                    .filter(|c| has(c))
                    .count();
                if n < 2 {
                    m.push("two of gyro_y/gyro_z/gyro_y45/gyro_z45".to_string());
                }
                m
            }
            ImuMethod::Blend => {
                let mut m = all(&["gyro_x", "gyro_z"]);
                m.extend(any(&["speed", "gyro_y", "gyro_y45", "gyro_z45"]));
                m
            }
            ImuMethod::Naive => all(&["gyro_x"]),
            ImuMethod::Inclinometer => all(&acc),
            ImuMethod::Madgwick | ImuMethod::Mahony | ImuMethod::Fusion => {
                all(&["gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z"])
            }
        }
    }
}

impl fmt::Display for ImuMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ImuMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ImuMethod::ALL
            .iter()
            .copied()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = ImuMethod::ALL.iter().map(|m| m.name()).collect();
                format!("unknown method '{s}'; choose one of {}", names.join(", "))
            })
    }
}

/// Everything that decides an estimate besides the log itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorOptions {
    /// Which estimator.
    pub method: ImuMethod,
    /// Frequency-separator cut-off, Hz (Boniolo's 0.15 by default).
    pub fc_hz: f64,
    /// Speed-method warping (ideal, fitted polynomial or tyre).
    pub warping: WarpingFunction,
    /// Gyro calibration window.
    pub calibration: CalibrationWindow,
    /// Lean lead of the speed and blend methods (fixed, or learnt from
    /// the ride).
    pub lean_lead: LeanLeadMode,
    /// Group delay of the gyros' own low-pass, s, which the blend
    /// compensates ([`leanest_core::roll::BlendConfig::gyro_delay`]; 0: none).
    pub gyro_delay: f64,
    /// Time constant of the blend's elevation filter, s
    /// ([`leanest_core::roll::BlendConfig::grade_time`]; 0: no pitch term;
    /// default [`DEFAULT_GRADE_TIME`]). The pitch term needs the accelerometer's x offset from a level
    /// window, so it is used only when the calibration found or was given
    /// one ([`Self::build_level`]).
    pub grade_time: f64,
    /// Share of the level window's accelerometer offset taken as a tilt
    /// ([`leanest_core::roll::BlendConfig::grade_tilt_share`]).
    pub grade_tilt_share: f64,
    /// Roll rate at which the elevation filter's gyro part is halved, rad/s
    /// ([`leanest_core::roll::BlendConfig::grade_rate_scale`]).
    pub grade_rate_scale: f64,
    /// Prior sigma of the blend's elevation-offset state around the level
    /// window's value ([`leanest_core::roll::BlendConfig::grade_offset_std`];
    /// 0: held at it).
    pub grade_offset_std: f64,
    /// Prior sigma of the blend's gyro-ratio cross-axis shares
    /// ([`leanest_core::roll::BlendConfig::ratio_share_std`]; 0: not
    /// learnt; default [`DEFAULT_RATIO_SHARE_STD`]).
    pub ratio_share_std: f64,
    /// Prior sigma of the blend's roll-gyro share of the pitch rate
    /// ([`leanest_core::roll::BlendConfig::roll_share_std`]; 0: not learnt;
    /// default [`DEFAULT_ROLL_SHARE_STD`]).
    pub roll_share_std: f64,
}

impl Default for EstimatorOptions {
    fn default() -> Self {
        EstimatorOptions {
            method: ImuMethod::Blend,
            fc_hz: DEFAULT_FC_HZ,
            warping: WarpingFunction::Ideal,
            calibration: CalibrationWindow::default(),
            lean_lead: LeanLeadMode::default(),
            gyro_delay: 0.0,
            grade_time: DEFAULT_GRADE_TIME,
            grade_tilt_share: BlendConfig::default().grade_tilt_share,
            grade_rate_scale: BlendConfig::default().grade_rate_scale,
            // 0 (held at the level value). Tuned: cargo run --release -p
            // leanest-eval --example blend_population -- --seeds 20
            // --blend-speed-only --offset-std S (2026-12-25, tune, loaded):
            // learning it lets it take the roll gyro's share of the yaw rate
            // (the same rate error, `~ wz`), p95 RMSE / peak 0 -> 0.02:
            // track 1.22 / 4.2 -> 1.12 / 3.8, circles 1.12 / 3.9 -> 1.06 /
            // 3.7, country 0.77 -> 0.75, city 0.41 / 3.2 -> 0.44 / 3.3, but
            // slalom 0.93 -> 1.08 misses its target (0.05: 1.78 / 4.4).
            grade_offset_std: BlendConfig::default().grade_offset_std,
            ratio_share_std: DEFAULT_RATIO_SHARE_STD,
            roll_share_std: DEFAULT_ROLL_SHARE_STD,
        }
    }
}

/// Prior sigma of the roll gyro's share of the pitch rate `estimate imu`
/// gives the blend ([`leanest_core::roll::roll_share`]; 0: not learnt).
///
/// Tuned: `cargo run --release -p leanest-eval --example blend_population
/// -- --seeds 20 --blend-speed-only --roll-share-std S` (2026-12-25, tune
/// seeds 1000-1019, machine loaded, 110-120 s CPU each), blend p95 RMSE /
/// peak, deg, S = 0 -> 0.03: track 1.15 / 3.9 -> 1.18 / 4.4, country
/// 0.77 / 2.6 -> 0.75 / 2.6, circles 1.12 / 3.9 -> 1.03 / 4.4, slalom
/// 0.95 / 3.3 -> 0.90 / 3.3 (worst 2.87 -> 2.40), city 0.41 / 3.2 ->
/// 0.41 / 3.0, mountain 0.85 / 3.5 -> 0.70 / 3.4. The share helps the
/// slalom and the mountain, but in a track's and a circle's long turns at
/// 50 degrees (`wy` up to 0.3 rad/s) it also takes whatever else drifts
/// against the balance there, and both peaks pass 4 deg: 8 of 12 targets
/// against 10 of 12, so it stays off (opt-in, `--roll-share-std`).
pub const DEFAULT_ROLL_SHARE_STD: f64 = 0.0;

/// Largest prior sigma of the roll gyro's share the CLI and Python take:
/// the share's own bound ([`leanest_core::roll::roll_share::ROLL_SHARE_MAX`]).
pub const MAX_ROLL_SHARE_STD: f64 = leanest_core::roll::roll_share::ROLL_SHARE_MAX;

/// The blend's elevation time constant `estimate imu` uses, s: the pitch
/// term on, with the accelerometer's x offset from the level window
/// ([`EstimatorOptions::build_level`]; none found: off). The core's
/// [`BlendConfig`] keeps 0, since it is not given that offset.
///
/// Tuned: `leanest bench imu --split tune --draws 20 --grade-time 0`
/// against the same with `--grade-time 10` (2026-12-25, tune seeds
/// 1000-1019, machine loaded, 134 s CPU each), blend p95 RMSE / peak, deg,
/// off -> on: track 1.23 / 4.4 -> 1.22 / 4.2, country 1.00 / 3.4 -> 0.77 /
/// 2.6, circles 1.43 / 3.7 -> 1.12 / 3.9, slalom 0.88 / 3.2 -> 0.93 / 3.3,
/// city 0.41 / 2.6 -> 0.41 / 3.2, mountain 1.63 / 6.4 -> 0.86 / 3.5. The
/// rule: the default is the setting that meets more of issue 20's targets
/// (p95 RMSE <= 1.0 deg, p95 peak <= 4 deg per motorcycle family) on tune.
/// On: 9 of 12 (misses track's two and circles' RMSE); off: 7 of 12, and
/// every target off meets, on meets too. The gyros' part is gated at
/// `grade_rate_scale` 0.8 rad/s ([`BlendConfig`], tuned there).
pub const DEFAULT_GRADE_TIME: f64 = 10.0;

/// The prior sigma of the blend's gyro-ratio cross-axis shares `estimate
/// imu` uses ([`leanest_core::roll::ratio_share`]): the pitch gyros' share
/// of the yaw rate and the yaw gyro's of the pitch rate, which a phone
/// holder's 1-3 degree tilts make 0.01-0.05 and no calibration window sees.
/// Off (0), as the core's [`BlendConfig`]; `--ratio-share-std 0.03`
/// ([`leanest_core::roll::blend::RATIO_SHARE_STD`]) turns it on.
///
/// Tuned: `leanest bench imu --split tune --draws 20` against the same with
/// `--ratio-share-std 0.03` (2026-12-25, tune seeds 1000-1019, machine
/// loaded, about 130 s CPU each), blend p95 RMSE / peak, deg, off -> on
/// (gated to steady turns, the shipped estimator): track 1.22 / 4.2 ->
/// 1.22 / 4.2, country 0.77 / 2.6 -> 0.81 / 2.5, circles 1.12 / 3.9 ->
/// 1.26 / 5.6, slalom 0.93 / 3.3 -> 0.94 / 3.3, city 0.41 / 3.2 -> 0.41 /
/// 3.1, mountain 0.86 / 3.5 -> 0.83 / 3.6. On meets 8 of issue 20's 12 tune
/// targets and loses circles' peak (circles 1000, a phone: 2.2 -> 5.6 deg);
/// off meets 9. Ungated, the first build: 7 of 12 (circles 1.28 / 5.9,
/// slalom 1.05). The shares learnt are not the drawn ones: on tactical
/// draws (true shares ~5e-4) the RMSE rises (circles 1014 0.20 -> 0.26), so
/// the state takes up errors of the balance that are even in the lean, not
/// only the gyros' tilt; the yaw bias and the share split one offset
/// (ratio_share tests).
pub const DEFAULT_RATIO_SHARE_STD: f64 = 0.0;

/// Largest prior sigma of the gyro-ratio shares the CLI and Python take:
/// 0.1 is the shares' own bound
/// ([`leanest_core::roll::ratio_share::SHARE_MAX`]), a 5.7 degree tilt.
pub const MAX_RATIO_SHARE_STD: f64 = 0.1;

/// A baseline fed with the calibrated zero rates removed, as a user of that
/// filter would do after the same opening straight.
struct Corrected<E> {
    inner: E,
    zero: GyroZero,
}

impl<E: RollEstimator> RollEstimator for Corrected<E> {
    fn update(&mut self, s: &ImuSample) -> RollEstimate {
        let z = self.zero;
        let sub = |w: Option<f64>, b: f64| w.map(|w| w - b);
        let c = ImuSample {
            gyro_x: s.gyro_x - z.x,
            gyro_y: sub(s.gyro_y, z.y),
            gyro_z: sub(s.gyro_z, z.z),
            gyro_y45: sub(s.gyro_y45, z.y45),
            gyro_z45: sub(s.gyro_z45, z.z45),
            ..*s
        };
        let mut e = self.inner.update(&c);
        e.bias_x = Some(z.x);
        e.bias_z = Some(z.z);
        e
    }
    fn name(&self) -> &'static str {
        self.inner.name()
    }
}

/// Prior sigma of an uncalibrated gyro's zero rate, rad/s: 3 deg/s, the
/// zero-rate offset a consumer MEMS gyro's datasheet gives (Bosch BMI160
/// +-3 deg/s, InvenSense MPU-6500 +-5 deg/s) and three times the
/// simulator's +-1 deg/s.
pub const UNCALIBRATED_BIAS_STD: f64 = 3.0 * std::f64::consts::PI / 180.0;

impl EstimatorOptions {
    /// The estimator for a log with no calibration found: every zero rate
    /// starts at 0 and is learnt on-line from the physics.
    ///
    /// * **Blend**: the roll- and yaw-gyro biases are states of its Kalman
    ///   filter ([`leanest_core::roll::blend`]), started at 0 with the
    ///   prior sigma [`UNCALIBRATED_BIAS_STD`] instead of the calibrated
    ///   default. What makes them observable is the physics: the roll is the
    ///   integral `phi = int (wx - b_x) dt` while the balance measures it
    ///   with no integral, `phi_s = W(atan(v (wz - b_z)/g))`, so a roll-bias
    ///   error `db_x` shows as a ramp `-db_x t` in the innovation
    ///   `phi_s - phi`, and a yaw-bias error `db_z` as an offset
    ///   `S_m v db_z / g` that scales with the speed (which a lean does
    ///   not); on straights, `wx = b_x` and `wz = b_z`. The filter's
    ///   `roll_std` carries the prior: while the biases are uncertain the
    ///   predicted roll variance grows by `dt^2 P_bx` per step, so roll_std
    ///   stays larger (about `sigma_bx / omega` with the filter's 1 rad/s
    ///   bandwidth `omega`) until they settle.
    /// * **Speed and gyro methods**: their straight-running tracker learns
    ///   every zero rate where the vehicle runs straight at a steady speed
    ///   (`b += (dt/tau)(w - b)`, [`leanest_core::roll::BiasTracker`]); until
    ///   then a roll-bias error `b` leaves a bounded roll error
    ///   `b/(2 pi fc)` (the HF path is a leaky integrator), a yaw-bias error
    ///   `asin(v b / g)` in the LF roll.
    /// * **Baselines**: zero rates 0 (Mahony's integral term learns its own).
    pub fn build_online(&self) -> Box<dyn RollEstimator + Send> {
        match self.method {
            ImuMethod::Blend => {
                let base = self.blend_config(GyroZero::default());
                Box::new(BlendedRoll::new(BlendConfig {
                    initial_std: [base.initial_std[0], UNCALIBRATED_BIAS_STD],
                    ..base
                }))
            }
            _ => self.build(GyroZero::default()),
        }
    }

    /// The split estimators' configuration these options give, from the
    /// zero rates `zero` (check it with [`SplitConfig::validated`]).
    pub fn split_config(&self, zero: GyroZero) -> SplitConfig {
        SplitConfig {
            fc_hz: self.fc_hz,
            zero,
            lean_lead: self.lean_lead,
            ..SplitConfig::default()
        }
    }

    /// The blend's configuration these options give, from the zero rates
    /// `zero` (check it with [`BlendConfig::validated`]).
    /// Without a level window (no accelerometer offset known) the pitch
    /// term is off: `grade_time` 0.
    pub fn blend_config(&self, zero: GyroZero) -> BlendConfig {
        BlendConfig {
            zero,
            warping: self.warping,
            lean_lead: self.lean_lead,
            gyro_delay: self.gyro_delay,
            ratio_share_std: self.ratio_share_std,
            roll_share_std: self.roll_share_std,
            grade_time: 0.0,
            // Inert without grade_time; here so validation checks it.
            grade_tilt_share: self.grade_tilt_share,
            ..BlendConfig::default()
        }
    }

    /// The estimator, started from the calibrated zero rates `zero` and,
    /// for the blend, the accelerometer's x offset over g measured on a
    /// level window (`None`: none, and no pitch term;
    /// [`leanest_core::roll::grade`], "Offset").
    pub fn build_level(
        &self,
        zero: GyroZero,
        grade_offset: Option<f64>,
    ) -> Box<dyn RollEstimator + Send> {
        match (self.method, grade_offset) {
            (ImuMethod::Blend, Some(b)) => Box::new(BlendedRoll::new(BlendConfig {
                grade_time: self.grade_time,
                grade_offset: b,
                grade_rate_scale: self.grade_rate_scale,
                grade_offset_std: self.grade_offset_std,
                ..self.blend_config(zero)
            })),
            _ => self.build(zero),
        }
    }

    /// The estimator, started from the calibrated zero rates `zero` (no
    /// level window: the blend without its pitch term).
    pub fn build(&self, zero: GyroZero) -> Box<dyn RollEstimator + Send> {
        let split = self.split_config(zero);
        match self.method {
            ImuMethod::Speed => Box::new(SpeedRoll::new(split, self.warping)),
            ImuMethod::Gyro => Box::new(GyroRoll::new(split, GyroLfMode::LeastSquares)),
            ImuMethod::Blend => Box::new(BlendedRoll::new(self.blend_config(zero))),
            ImuMethod::Naive => Box::new(Corrected {
                inner: NaiveIntegration::new(0.0),
                zero,
            }),
            ImuMethod::Inclinometer => Box::new(Inclinometer::new()),
            ImuMethod::Madgwick => Box::new(Corrected {
                inner: Madgwick::new(DEFAULT_BETA),
                zero,
            }),
            ImuMethod::Mahony => Box::new(Corrected {
                inner: Mahony::new(DEFAULT_KP, DEFAULT_KI),
                zero,
            }),
            ImuMethod::Fusion => Box::new(Corrected {
                inner: FusionAhrs::new(FusionConfig::default()),
                zero,
            }),
        }
    }
}
