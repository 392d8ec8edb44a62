//! Elevation of the body x axis (the road's grade along the path plus the
//! suspension's pitch), for the pitch term of the roll kinematics.
//!
//! **Why.** In the project's order `R = Rz(psi) Rx(phi) Ry(theta)` the body
//! rates are (METHODS.md section 0)
//!
//! ```text
//! wx = cos(theta) phi_dot - sin(theta) cos(phi) psi_dot
//! wz = sin(theta) phi_dot + cos(theta) cos(phi) psi_dot
//! ```
//!
//! and `cos(theta) wx + sin(theta) wz` eliminates `psi_dot` exactly:
//!
//! ```text
//! phi_dot = cos(theta) wx + sin(theta) wz
//! ```
//!
//! A roll that integrates `wx` alone drifts by `sin(theta) wz` wherever the
//! machine turns on a grade: in a steady hairpin (`phi_dot = 0`) the roll
//! gyro reads `wx = -sin(theta) cos(phi) psi_dot`, 3.8 deg/s on a 10 %
//! grade at 0.67 rad/s of yaw (10 m/s on a 15 m radius).
//!
//! **Elevation, not pitch.** The body x axis in the world is
//! `R e_x = Rz (cos(theta), sin(phi) sin(theta), -cos(phi) sin(theta))`, so
//! its elevation `gamma` obeys `sin(gamma) = cos(phi) sin(theta)`. Without
//! side slip the x axis lies along the path, so `gamma` is the road's grade
//! along the path (plus the suspension's dive): it changes with the road,
//! slowly, while `theta = asin(sin(gamma)/cos(phi))` also changes with every
//! lean (the simulator's `sin(theta_v) = sin(sigma)/cos(phi)`). The filter
//! estimates `sin(gamma)`; [`pitch_from_elevation`] turns it into
//! `theta` at the roll of the moment.
//!
//! **Measurement.** The specific force along x is `f_x = a . x_b + g
//! cos(phi) sin(theta)`; the path's acceleration along its own tangent is
//! the wheel's `dv/dt` (the centripetal part is normal to the path), so
//!
//! ```text
//! sin(gamma) = (f_x - dv/dt)/g
//! ```
//!
//! **Filter.** The wheel speed is counted (0.19 m/s steps on a 100-tooth
//! encoder over 0.1 s), so `dv/dt` is never formed: the first-order low-pass
//! `s' = r + ((f_x - dv/dt)/g - s)/T` is run on `w = s + v/(g T)`,
//!
//! ```text
//! w' = r + (f_x/g - s)/T,     s = w - v/(g T),
//! ```
//!
//! which needs `v` and not its derivative; a speed step of `dv` moves `s` by
//! `dv/(g T)` and decays with `T`. `r` is the HF part: either 0 (a plain
//! low-pass, the road's grade changes over tens of metres) or the exact
//! elevation rate from the gyros, `d sin(gamma)/dt = -(w x u)_x` with the
//! up vector `u = (cos(phi) sin(theta), -sin(phi), -cos(phi) cos(theta))` in
//! the body frame:
//!
//! ```text
//! r = cos(phi) cos(theta) wy - sin(phi) wz
//! ```
//!
//! (0 in a steady turn on a constant grade, as it must be).
//!
//! **The roll rate in the pitch gyro.** A gyro channel's axis tilted
//! towards x (a phone's holder: 1 to 7 degrees measured on the slalom's tune
//! phone draws, `wy,meas - wy = -0.041 wx` and `wz,meas - wz = 0.12 wx` on
//! seed 1003) reads `m_y wx` and `m_z wx` of the roll rate, so `r` carries
//! `(cos(phi) m_y - sin(phi) m_z) wx` and its integral, above `1/T`,
//!
//! ```text
//! ds = m_y phi + m_z (cos(phi) - 1),
//! ```
//!
//! an elevation error that follows the lean. The pitch term then adds
//! `ds/cos(phi) wz` to the roll rate, and in a balanced turn `phi wz > 0`
//! on either side, so the `m_y` part rectifies into a roll drift: a
//! slalom's continuous lean reversals are the worst case (tune seed 1003:
//! the elevation's RMS error 0.019 with the measured gyros, 0.002 with the
//! true ones, correlation with `phi` -0.66).
//!
//! *The gate.* `m` is unknown (a prior `m ~ N(0, s_m^2)`); the road's own
//! elevation rate has a prior `N(0, s_r^2)`. The least-squares estimate
//! of the road's rate from `r` is then the shrinkage
//!
//! ```text
//! r_hat = r s_r^2/(s_r^2 + s_m^2 wx^2) = r/(1 + (wx/w_0)^2),   w_0 = s_r/s_m,
//! ```
//!
//! so the HF is trusted while the lean holds (a hairpin's steady part,
//! where the grade changes) and not while it reverses; the error's rate is
//! at most `|m| w_0/2`, whatever the roll rate. `w_0`:
//! `BlendConfig::grade_rate_scale`.
//!
//! **Offset.** An accelerometer's x channel reads, in the project's FRD
//! convention (z down, `f_z = -g` at rest on the level),
//!
//! ```text
//! f_x,meas = f_x + b + alpha f_z        (+ beta f_y, 0 in a balanced turn)
//! ```
//!
//! with `b` its bias and `alpha` its axis's tilt towards z: a sensing axis
//! `x_s = (cos(a), 0, -sin(a))` pitched up by `a` about the sensor's y axis
//! reads `f . x_s = cos(a) f_x - sin(a) f_z`, so `alpha = -sin(a)` to first
//! order (the simulator tilts each channel's axis on its own, so the roll
//! gyro's own tilt is a separate, unrelated error). The offset is a grade
//! to the filter: `f_x,meas = dv/dt + g sin(gamma) + b + alpha f_z`, and
//! from `f_x` and `v` alone a constant offset and a constant grade are the
//! same thing. A phone's is up to 2 m/s^2 (20 %) in the simulator's
//! population.
//!
//! *What a level window measures.* Where the grade is known they separate:
//! on a level window (the opening calibration straight, which the paper's
//! protocol rides on the level, or standstills) the least-squares slope of
//! the wheel speed gives `dv/dt` (never a difference of two counted
//! samples) and
//!
//! ```text
//! c = mean f_x,meas - dv/dt = b + alpha mean f_z = b - alpha g,
//! ```
//!
//! see [`LevelWindow`]. Its error is the window's mean grade plus
//! `sigma_f/sqrt(N)` of the accelerometer's noise. `f_z` is `-g` there
//! (roughness averages out), so **a level window gives the one sum `c` and
//! cannot tell `b` from `alpha`**. They matter apart in turns: balanced,
//! `f_z = -g/cos(phi)`, so the offset becomes `b - alpha g/cos(phi) = c -
//! alpha g (1/cos(phi) - 1)`: 2.2 % of grade at 45 degrees for a 3 degree
//! tilt (`alpha g = 0.51 m/s^2`), applied as a constant `c` or missed.
//! What separates them is a window where `f_z` differs from `-g` and the
//! grade is known: turns on the level (a steering pad, a car park circle),
//! or, statistically, a long ride whose grade is uncorrelated with
//! `1/cos(phi)`. Neither is in a log's opening, and a grade correlated with
//! lean (a mountain road's hairpins are where it climbs) would bias an
//! on-line fit, so the split is a prior:
//!
//! *The tilt share.* With independent priors `b ~ N(0, s_b^2)` and
//! `alpha ~ N(0, s_a^2)` the posterior means given `c` are
//!
//! ```text
//! alpha_hat = -w c/g,   b_hat = (1 - w) c,   w = g^2 s_a^2/(s_b^2 + g^2 s_a^2),
//! ```
//!
//! so the offset at any moment is `b_hat + alpha_hat f_z = c (1 - w (1 +
//! f_z/g))`: `c` on the level, `c (1 + w (1/cos(phi) - 1))` in a balanced
//! turn. The filter subtracts the varying part `alpha_hat (f_z/g + 1)` from
//! `f_x/g` sample by sample ([`GradeFilter::with_tilt`]); the constant `c/g`
//! is the blend's offset state. `w` (`BlendConfig::grade_tilt_share`) is a
//! population's ratio, not a ride's: a phone's bias 0.05-0.4 m/s^2 and
//! tilt 1-3 degrees (0.17-0.51 m/s^2) put it between 0.15 and 0.99.
//!
//! **Bound.** Elevations past [`MAX_GRADE`] are clipped before they become a
//! pitch: no road the families or a rider see is steeper, and a larger
//! value is an offset or a transient, not a slope.

use super::sample::{CleanSample, INV_G};
use crate::math::{cos, sin, sqrt};

/// Largest `|sin(gamma)|` and `|sin(theta)|` kept: a 58 % grade, past any
/// road; a larger value is a transient of the accelerometer, not a slope.
pub const MAX_SIN: f64 = 0.5;

/// Largest `|sin(gamma)|` taken as the road's elevation in the pitch term:
/// 15 %, past the families' 10 % and a short steep ramp's (assumed).
pub const MAX_GRADE: f64 = 0.15;

/// The accelerometer's x offset over a level window (module docs,
/// "Offset"): the mean of `f_x` less the least-squares slope of the wheel
/// speed, over `g`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LevelWindow {
    n: f64,
    sum_f: f64,
    // Speed regression sums, with times relative to the first speed.
    t0: Option<f64>,
    m: f64,
    st: f64,
    sv: f64,
    stt: f64,
    stv: f64,
}

impl LevelWindow {
    /// One sample at time `t` (s): specific force along x (m/s^2), and the
    /// wheel speed (m/s) if there is one.
    pub fn push(&mut self, t: f64, fx: Option<f64>, v: Option<f64>) {
        if let Some(f) = fx.filter(|f| f.is_finite()) {
            self.n += 1.0;
            self.sum_f += f;
        }
        if let Some(v) = v.filter(|v| v.is_finite()) {
            let t = t - *self.t0.get_or_insert(t);
            self.m += 1.0;
            self.st += t;
            self.sv += v;
            self.stt += t * t;
            self.stv += t * v;
        }
    }

    /// `b/g` (an elevation), `None` without an accelerometer sample. Without
    /// two speed samples apart in time the speed is taken as constant.
    pub fn offset(&self) -> Option<f64> {
        if self.n == 0.0 {
            return None;
        }
        let den = self.m * self.stt - self.st * self.st;
        let slope = if self.m >= 2.0 && den > 0.0 {
            (self.m * self.stv - self.st * self.sv) / den
        } else {
            0.0
        };
        let b = (self.sum_f / self.n - slope) * INV_G;
        b.is_finite().then(|| b.clamp(-MAX_SIN, MAX_SIN))
    }
}

/// The elevation filter (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradeFilter {
    time: f64,
    gyro: bool,
    tilt: f64,
    rate_scale: f64,
    w: f64,
    s: f64,
    v: Option<f64>,
    started: bool,
}

/// `(sin(theta), cos(theta))` of the pitch at roll `phi` for the elevation
/// `sin(gamma) = cos(phi) sin(theta)`, the elevation bounded by
/// [`MAX_GRADE`] and the pitch by [`MAX_SIN`].
pub fn pitch_from_elevation(sin_gamma: f64, phi: f64) -> (f64, f64) {
    // cos(phi) >= cos(1.4): the bound below keeps the ratio finite.
    let c = cos(phi.clamp(-1.4, 1.4));
    let s = (sin_gamma.clamp(-MAX_GRADE, MAX_GRADE) / c).clamp(-MAX_SIN, MAX_SIN);
    (s, sqrt(1.0 - s * s))
}

impl GradeFilter {
    /// A filter with low-pass time constant `time` (s; not positive and
    /// finite: off, the elevation stays 0) and, if `gyro`, the gyros'
    /// elevation rate as its HF part.
    pub fn new(time: f64, gyro: bool) -> Self {
        GradeFilter {
            time: if time.is_finite() && time > 0.0 {
                time
            } else {
                0.0
            },
            gyro,
            tilt: 0.0,
            rate_scale: 0.0,
            w: 0.0,
            s: 0.0,
            v: None,
            started: false,
        }
    }

    /// The same filter with the accelerometer's tilt `alpha_hat` (module
    /// docs, "The tilt share"): `alpha_hat (f_z/g + 1)` is taken off `f_x/g`
    /// before the low-pass. Not finite: 0.
    pub fn with_tilt(self, alpha_hat: f64) -> Self {
        GradeFilter {
            tilt: if alpha_hat.is_finite() {
                alpha_hat.clamp(-MAX_SIN, MAX_SIN)
            } else {
                0.0
            },
            ..self
        }
    }

    /// The same filter with the gyro HF gated by the roll rate (module
    /// docs, "The gate"): `r` is scaled by `1/(1 + (wx/w_0)^2)`,
    /// `w_0 = rate_scale` (rad/s). Not positive and finite: no gate.
    pub fn with_rate_scale(self, rate_scale: f64) -> Self {
        GradeFilter {
            rate_scale: if rate_scale.is_finite() && rate_scale > 0.0 {
                rate_scale
            } else {
                0.0
            },
            ..self
        }
    }

    /// The estimate `sin(gamma)`.
    pub fn sin_elevation(&self) -> f64 {
        self.s
    }

    /// One sample: `wy`, `wz` bias-corrected body rates (if known), `phi`
    /// the roll of the moment. Returns `sin(gamma)`.
    pub fn update(&mut self, c: &CleanSample, wy: Option<f64>, wz: Option<f64>, phi: f64) -> f64 {
        self.update_gated(c, None, wy, wz, phi)
    }

    /// [`Self::update`] with the bias-corrected roll rate `wx` for the gate
    /// ([`Self::with_rate_scale`]; `None`: no gate this sample).
    pub fn update_gated(
        &mut self,
        c: &CleanSample,
        wx: Option<f64>,
        wy: Option<f64>,
        wz: Option<f64>,
        phi: f64,
    ) -> f64 {
        if self.time == 0.0 {
            return 0.0;
        }
        let k = INV_G / self.time;
        // A speed seen for the first time enters w, so s does not jump.
        if let (Some(v), None) = (c.speed, self.v) {
            self.w += v * k;
            self.v = Some(v);
        }
        // The tilt's share beyond its level value (0 on the level).
        let fx = c.acc.map(|a| a.x * INV_G - self.tilt * (a.z * INV_G + 1.0));
        if !self.started {
            if let Some(f) = fx {
                // Start at rest on the grade the accelerometer reads.
                self.s = f.clamp(-MAX_SIN, MAX_SIN);
                self.w = self.s + self.v.unwrap_or(0.0) * k;
                self.started = true;
            }
            return self.s;
        }
        let r = match (self.gyro, wy, wz) {
            (true, Some(wy), Some(wz)) => {
                let (_, ct) = pitch_from_elevation(self.s, phi);
                let r = cos(phi) * ct * wy - sin(phi) * wz;
                match wx {
                    Some(wx) if self.rate_scale > 0.0 => {
                        let u = wx / self.rate_scale;
                        r / (1.0 + u * u)
                    }
                    _ => r,
                }
            }
            _ => 0.0,
        };
        let lf = fx.map_or(0.0, |f| (f - self.s) / self.time);
        self.w += c.dt * (r + lf);
        if let Some(v) = c.speed {
            self.v = Some(v);
        }
        let s = self.w - self.v.unwrap_or(0.0) * k;
        self.s = s.clamp(-MAX_SIN, MAX_SIN);
        if self.s != s {
            self.w = self.s + self.v.unwrap_or(0.0) * k;
        }
        self.s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Body;
    use crate::G;

    #[test]
    fn pitch_is_the_elevation_over_cos_phi() {
        let (s, c) = pitch_from_elevation(0.1, 0.6);
        assert!((s - 0.1 / cos(0.6)).abs() < 1e-15);
        assert!((s * s + c * c - 1.0).abs() < 1e-15);
        assert_eq!(pitch_from_elevation(0.9, 0.0).0, MAX_GRADE);
        assert_eq!(pitch_from_elevation(0.9, 1.4).0, MAX_SIN);
    }

    /// Accelerating up a constant grade with the speed counted in steps of
    /// `q`: the speed error `e = v_q - v` is within `q`, and `s` is off by
    /// `(e - LP(e))/(g T)`, so within `2 q/(g T)` once the start has decayed.
    #[test]
    fn a_counted_speed_leaves_the_grade_within_its_step() {
        let (grade, a, q, t_c, dt) = (0.08_f64, 0.7, 0.19, 2.0, 0.01);
        let mut f = GradeFilter::new(t_c, false);
        let mut worst: f64 = 0.0;
        for k in 0..6000 {
            let t = k as f64 * dt;
            let v = 5.0 + a * t;
            let c = CleanSample {
                dt,
                acc: Some(Body {
                    x: a + G * grade,
                    y: 0.0,
                    z: -G,
                }),
                speed: Some((v / q).floor() * q),
                ..Default::default()
            };
            let s = f.update(&c, None, None, 0.0);
            if t > 20.0 * t_c {
                worst = worst.max((s - grade).abs());
            }
        }
        let bound = 2.0 * q / (G * t_c);
        assert!(worst < bound, "{worst} vs {bound}");
        // ...and the step is visible: not a filter that ignores the speed.
        assert!(worst > 0.1 * bound, "{worst}");
    }

    /// Uniform noise of standard deviation `sigma` (deterministic: a
    /// xorshift stream), so a bound in sigmas holds for this stream.
    fn noise(state: &mut u64, sigma: f64) -> f64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        let u = (*state >> 11) as f64 / (1u64 << 53) as f64;
        (2.0 * u - 1.0) * sigma * sqrt(3.0)
    }

    /// Accelerating at `a` on a level window with an offset `b`, noise
    /// `sigma` and the speed counted in steps of `q`: the mean of `f_x` is
    /// `a + b` within `sigma/sqrt(N)`, and the least-squares slope of the
    /// counted speed is `a` within `1.5 q/L` (a staircase error within
    /// `q/2` of its mean over a window of length `L`: `|sum (t - t_m) e| /
    /// sum (t - t_m)^2 <= (q/2) (L^2/4)/(L^3/12)`). A difference of the two
    /// end samples, or none, would be off by up to `q/L` or `a`.
    #[test]
    fn a_level_window_measures_the_offset_under_acceleration() {
        let (a, b, sigma, q, dt, l) = (0.5, 1.2, 0.05, 0.19, 0.01, 10.0);
        let mut w = LevelWindow::default();
        let mut rng = 0x9e37_79b9_7f4a_7c15_u64;
        let n = (l / dt) as usize + 1;
        for k in 0..n {
            let t = k as f64 * dt;
            let v = 8.0 + a * t;
            w.push(
                100.0 + t,
                Some(a + b + noise(&mut rng, sigma)),
                Some((v / q).floor() * q),
            );
        }
        let err = (w.offset().unwrap() - b / G).abs();
        let bound = (1.5 * q / l + 4.0 * sigma / sqrt(n as f64)) / G;
        assert!(err < bound, "{err} vs {bound}");
        assert!(a / G > 10.0 * bound, "the acceleration would show");
        assert_eq!(LevelWindow::default().offset(), None);
    }

    /// The offset measured on a level opening, then a ramp to a constant
    /// 8 % grade at constant speed: the filter's `s` less the offset is the
    /// grade within the offset's `4 sigma/(g sqrt(N))` plus the low-pass's
    /// noise, `5 sigma sqrt(dt/(2 T))/g` (a first-order filter's output
    /// variance `sigma^2 dt/(2 T)` of white input). Uncorrected it would be
    /// off by `b/g`, 12 %.
    #[test]
    fn the_offset_from_a_level_window_leaves_the_grade() {
        let (b, sigma, dt, t_c, v) = (1.2_f64, 0.05, 0.01, 2.0, 12.0);
        let mut f = GradeFilter::new(t_c, false);
        let mut w = LevelWindow::default();
        let mut rng = 0x2545_f491_4f6c_dd1d_u64;
        let (open, ramp, grade) = (10.0, 10.0, 0.08);
        let mut offset = None;
        let (mut worst, mut raw): (f64, f64) = (0.0, 0.0);
        for k in 0..8000 {
            let t = k as f64 * dt;
            let sg = grade * ((t - open) / ramp).clamp(0.0, 1.0);
            let fx = G * sg + b + noise(&mut rng, sigma);
            let c = CleanSample {
                dt,
                acc: Some(Body {
                    x: fx,
                    y: 0.0,
                    z: -G,
                }),
                speed: Some(v),
                ..Default::default()
            };
            let s = f.update(&c, None, None, 0.0);
            if t <= open {
                w.push(t, Some(fx), Some(v));
            } else if offset.is_none() {
                offset = w.offset();
            }
            if t > open + ramp + 10.0 * t_c {
                let o = offset.unwrap();
                worst = worst.max((s - o - sg).abs());
                raw = raw.max((s - sg).abs());
            }
        }
        let n = (open / dt).round() + 1.0;
        let bound = (4.0 * sigma / sqrt(n) + 5.0 * sigma * sqrt(dt / (2.0 * t_c))) / G;
        assert!(worst < bound, "{worst} vs {bound}");
        assert!(raw > 0.9 * b / G, "{raw}");
    }

    /// A level opening straight, then a balanced level turn at 45 degrees
    /// (`f_z = -g/cos(phi)`), noise-free with a tilted x axis (`alpha`, no
    /// bias): with the offset `c` from the level window and the tilt share
    /// 1 the turn reads level (to the low-pass's `exp(-t/T)` start, 1e-6
    /// after 20 T); with share 0 it reads `alpha (1 + f_z/g)`, the tilt's
    /// change from the level (module docs). With a bias `b` instead and
    /// share 1 the error is `b (1 + f_z/g)`: the share is a prior, not a
    /// measurement, and a level window cannot tell which is true.
    #[test]
    fn the_tilt_share_carries_the_level_offset_into_a_turn() {
        let (dt, t_c, v, open) = (0.01, 2.0, 12.0, 10.0);
        let phi: f64 = 45f64.to_radians();
        let fz_turn = -G / cos(phi);
        let run = |b: f64, alpha: f64, share: f64| {
            let mut w = LevelWindow::default();
            let mut f: Option<GradeFilter> = None;
            let mut s = 0.0;
            for k in 0..6000 {
                let t = k as f64 * dt;
                let fz = if t <= open { -G } else { fz_turn };
                let c = CleanSample {
                    dt,
                    acc: Some(Body {
                        x: b + alpha * fz,
                        y: 0.0,
                        z: fz,
                    }),
                    speed: Some(v),
                    ..Default::default()
                };
                if t <= open {
                    w.push(t, c.acc.map(|a| a.x), c.speed);
                    continue;
                }
                let off = w.offset().unwrap();
                let g =
                    f.get_or_insert_with(|| GradeFilter::new(t_c, false).with_tilt(-share * off));
                s = g.update(&c, None, None, phi) - off;
            }
            s
        };
        let alpha = -3f64.to_radians().sin();
        let tilt_level = alpha * (1.0 + fz_turn / G);
        assert!(
            run(0.0, alpha, 1.0).abs() < 1e-6,
            "{}",
            run(0.0, alpha, 1.0)
        );
        assert!((run(0.0, alpha, 0.0) - tilt_level).abs() < 1e-6);
        assert!(tilt_level.abs() > 0.02, "{tilt_level}: 2 % of grade");
        let b = 0.5;
        let e = run(b, 0.0, 1.0) - b / G * (1.0 + fz_turn / G);
        assert!(e.abs() < 1e-6, "{e}");
    }

    /// A slalom on the level whose pitch gyro reads `m wx` of the roll rate
    /// (module docs, "The roll rate in the pitch gyro"): ungated, the
    /// elevation follows `m phi` (amplitude `m A`, `omega T >> 1`); gated,
    /// the rate error is at most `|m| w_0/2` and, `wx` alternating, its
    /// integral over any stretch is at most a half period's.
    #[test]
    fn the_gate_keeps_the_roll_rate_out_of_the_elevation() {
        let (m, amp, om, t_c, w0, dt) = (0.04, 0.6, 2.0, 10.0, 0.1, 0.001);
        let run = |gate: f64| {
            let mut f = GradeFilter::new(t_c, true).with_rate_scale(gate);
            let mut worst: f64 = 0.0;
            for k in 0..30_000 {
                let t = k as f64 * dt;
                let (phi, wx) = (amp * sin(om * t), amp * om * cos(om * t));
                let c = CleanSample {
                    dt,
                    acc: Some(Body {
                        x: 0.0,
                        y: 0.0,
                        z: -G,
                    }),
                    speed: Some(10.0),
                    ..Default::default()
                };
                let s = f.update_gated(&c, Some(wx), Some(m * wx), Some(0.0), phi);
                worst = worst.max(s.abs());
            }
            worst
        };
        let open = run(0.0);
        assert!(open > 0.8 * m * amp, "{open}");
        let bound = core::f64::consts::PI / om * m * w0 / 2.0;
        let gated = run(w0);
        assert!(gated < bound, "{gated} vs {bound}");
        // ...and the HF is scaled, not cut: some of it passes.
        assert!(gated > 0.05 * bound, "{gated}");
    }

    #[test]
    fn off_reads_level() {
        let mut f = GradeFilter::new(0.0, false);
        let c = CleanSample {
            dt: 0.01,
            acc: Some(Body {
                x: 1.0,
                y: 0.0,
                z: -G,
            }),
            speed: Some(3.0),
            ..Default::default()
        };
        assert_eq!(f.update(&c, None, None, 0.0), 0.0);
    }
}
