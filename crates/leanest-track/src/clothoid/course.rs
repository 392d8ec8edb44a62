//! Curvature from the receiver's course over ground (Doppler), a linear
//! least-squares heading spline.
//!
//! A GNSS receiver's course is the direction of its Doppler velocity: its
//! error is white, about `σ_v / v` rad, and unrelated to the slowly
//! wandering position error. Twice-differenced positions at 1 Hz mix that
//! wander's increments into the curvature; differencing the course once
//! does not. Knots every `h` m carry `(θ_j, κ_j)`; between knots the
//! curvature is linear (a clothoid), so `θ(s)` is quadratic:
//!
//! ```text
//! θ(s_j + u) = θ_j + κ_j u + (κ_{j+1} - κ_j) u² / (2h)
//! minimise  Σ_i ((θ(s_i) - c_i) / σ_i)²                       (courses)
//!         + W² Σ_j (θ_{j+1} - θ_j - h (κ_j + κ_{j+1}) / 2)²   (continuity)
//!         + λ Σ_j h ρ_δ((κ_{j+1} - κ_j) / h)                  (≈ λ ∫ ρ_δ(κ') ds)
//! ```
//!
//! with `ρ_δ` the Huber function: `r²` for `|r| <= δ`, `2δ|r| - δ²` beyond
//! (`δ = 0` gives the plain quadratic `λ ∫ κ'² ds`). Roads are straights,
//! arcs and clothoids: the curvature rate is zero almost everywhere and
//! large over a corner's short transitions. A quadratic penalty spreads
//! those transitions over the 12 m between 1 Hz fixes and so rounds every
//! corner off; the Huber penalty grows only linearly with the rate, so a
//! sharp entry costs what a gentle one does per unit of curvature gained,
//! while small, noise-sized rates are still smoothed quadratically. It is
//! minimised by iteratively reweighted least squares: each pass weighs an
//! interval's quadratic penalty by `min(1, δ/|r_j|)` from the previous
//! pass's rate `r_j` ([`HUBER_PASSES`] passes).
//!
//! Every residual is linear in the unknowns, so each pass is one banded
//! Cholesky solve (half-bandwidth 3), in time linear in the ride's length.
//! The stations `s_i` come from the position fit
//! ([`super::ClothoidSpline::fix_s`]), refined with the receiver's speeds
//! by the pipeline ([`super::refine_stations`], `station_sigma`).

use super::banded::Banded;
use super::ClothoidError;
use crate::antenna::AntennaMount;
use leanest_core::kinematics::wrap_pi;

/// Settings of the course fit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CourseFitConfig {
    /// Knot spacing h, m.
    pub knot_spacing: f64,
    /// Curvature-rate penalty λ, m³.
    pub lambda: f64,
    /// Course error of the receiver's velocity per axis σ_v, m/s: a fix at
    /// speed v weighs `v / σ_v` (1/rad).
    pub speed_sigma: f64,
    /// Below this speed a fix's course is ignored, m/s (noise dominates).
    pub min_speed: f64,
    /// Huber threshold δ on the curvature rate, 1/m² (0: the plain
    /// quadratic penalty). Rates beyond it are penalised linearly, so a
    /// corner's entry may be as sharp as the courses say.
    pub huber_rate: f64,
    /// Local station error of the position fit σ_p, m: the pipeline
    /// refines every fix's arc length with the receiver's speeds
    /// ([`super::refine_stations`], weighing `σ_p` against `speed_sigma`)
    /// before this fit, and uses the refined ones everywhere after it (0:
    /// the position fit's stations as they are). [`CourseCurvature::fit`]
    /// itself takes the stations it is given.
    pub station_sigma: f64,
    /// Where the receiver's antenna sits on the bike (`[antenna]` with
    /// `ahead` and `height`, m; zero: on the path, the paper's model). The
    /// pipeline then takes the antenna's own motion out of each fix's
    /// course and speed before this fit ([`crate::antenna`]).
    pub antenna: AntennaMount,
}

impl Default for CourseFitConfig {
    fn default() -> Self {
        // Chosen on the simulated bicycle rides (tests/clothoid_sim.rs).
        CourseFitConfig {
            knot_spacing: 4.0,
            lambda: 30.0,
            speed_sigma: 0.2,
            min_speed: 2.0,
            // A road clothoid's rate 1/A^2 at A = 31.6 m: gentler
            // transitions are smoothed as before, sharper corner entries
            // keep their sharpness (session 5, tuned on seeds 11-13 of
            // the simulated bicycle rides, outside the bench's seeds).
            huber_rate: 1e-3,
            station_sigma: 1.0,
            antenna: AntennaMount::default(),
        }
    }
}

/// Reweighting passes of the Huber penalty (each one banded solve).
const HUBER_PASSES: usize = 8;

/// Add the residual `sum_e a x - r0` to the normal equations:
/// `N += a a^T`, `b += a r0` (`b` untouched when `r0` is 0).
fn add(nm: &mut Banded, rhs: &mut [f64], e: &[(usize, f64)], r0: f64) {
    for (a, &(ia, va)) in e.iter().enumerate() {
        if r0 != 0.0 {
            rhs[ia] += va * r0;
        }
        for &(ib, vb) in &e[..=a] {
            nm.add(ia, ib, va * vb);
        }
    }
}

/// Piecewise-linear curvature (and quadratic heading) from the courses.
#[derive(Debug, Clone, PartialEq)]
pub struct CourseCurvature {
    s0: f64,
    h: f64,
    theta: Vec<f64>,
    kappa: Vec<f64>,
}

impl CourseCurvature {
    /// Fit from stations `s` (non-decreasing, m), courses `course` (rad
    /// from north towards east, NaN where missing) and speeds `speed` (m/s).
    pub fn fit(
        s: &[f64],
        course: &[f64],
        speed: &[f64],
        cfg: &CourseFitConfig,
    ) -> Result<CourseCurvature, ClothoidError> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if !(pos(cfg.knot_spacing)
            && pos(cfg.speed_sigma)
            && cfg.lambda.is_finite()
            && cfg.lambda >= 0.0
            && cfg.min_speed.is_finite()
            && cfg.huber_rate.is_finite()
            && cfg.huber_rate >= 0.0
            && cfg.station_sigma.is_finite()
            && cfg.station_sigma >= 0.0)
        {
            return Err(ClothoidError::Config(format!("{cfg:?}")));
        }
        if s.len() != course.len() || s.len() != speed.len() {
            return Err(ClothoidError::Config(format!(
                "stations {}, courses {}, speeds {} differ in length",
                s.len(),
                course.len(),
                speed.len()
            )));
        }
        // Usable fixes, with the course unwrapped along the ride.
        let mut data: Vec<(f64, f64, f64)> = Vec::with_capacity(s.len());
        for i in 0..s.len() {
            let (si, c, v) = (s[i], course[i], speed[i]);
            if !(si.is_finite() && c.is_finite() && v.is_finite() && v >= cfg.min_speed) {
                continue;
            }
            let c = data.last().map_or(c, |&(_, p, _)| p + wrap_pi(c - p));
            data.push((si, c, v / cfg.speed_sigma));
        }
        if data.len() < 3 {
            return Err(ClothoidError::TooFewPoints {
                needed: 3,
                got: data.len(),
            });
        }
        let s0 = data[0].0;
        let total = data[data.len() - 1].0 - s0;
        if total <= 0.0 {
            return Err(ClothoidError::TooFewPoints { needed: 3, got: 1 });
        }
        let k = ((total / cfg.knot_spacing).ceil() as usize).max(1);
        let h = total / k as f64;
        let n = 2 * (k + 1);
        let mut data_nm = Banded::zeros(n, 3);
        let mut rhs = vec![0.0; n];
        let wmax = data.iter().fold(0.0f64, |a, d| a.max(d.2));
        for &(si, c, w) in &data {
            let j = (((si - s0) / h).floor().max(0.0) as usize).min(k - 1);
            let u = si - s0 - j as f64 * h;
            let q = u * u / (2.0 * h);
            add(
                &mut data_nm,
                &mut rhs,
                &[(2 * j, w), (2 * j + 1, w * (u - q)), (2 * j + 3, w * q)],
                w * c,
            );
        }
        // Continuity stiff against the best course weight (gaps ~ 1e-4 σ).
        let wc = 1e4 * wmax;
        for j in 0..k {
            let b = 2 * j;
            let e = [
                (b, -wc),
                (b + 1, -wc * 0.5 * h),
                (b + 2, wc),
                (b + 3, -wc * 0.5 * h),
            ];
            add(&mut data_nm, &mut rhs, &e, 0.0);
        }
        // The curvature-rate penalty, reweighted for the Huber form.
        let mut weight = vec![1.0; k];
        let mut x = Vec::new();
        // Without a penalty there is nothing to reweigh.
        let passes = if cfg.huber_rate > 0.0 && cfg.lambda > 0.0 {
            HUBER_PASSES
        } else {
            1
        };
        for _ in 0..passes {
            let mut nm = data_nm.clone();
            for (j, &wj) in weight.iter().enumerate() {
                let pen = (cfg.lambda * wj / h).sqrt();
                if pen > 0.0 {
                    let b = 2 * j;
                    add(&mut nm, &mut [], &[(b + 1, -pen), (b + 3, pen)], 0.0);
                }
            }
            x = nm.solve(&rhs).ok_or(ClothoidError::Singular)?;
            if x.iter().any(|v| !v.is_finite()) {
                return Err(ClothoidError::Singular);
            }
            // IRLS for the Huber penalty: a rate r beyond δ weighs δ/|r|,
            // so the quadratic's minimiser is the Huber one's at the fixed
            // point.
            for (j, wj) in weight.iter_mut().enumerate() {
                let r = (x[2 * j + 3] - x[2 * j + 1]).abs() / h;
                *wj = if r > cfg.huber_rate {
                    cfg.huber_rate / r
                } else {
                    1.0
                };
            }
        }
        Ok(CourseCurvature {
            s0,
            h,
            theta: x.iter().step_by(2).copied().collect(),
            kappa: x.iter().skip(1).step_by(2).copied().collect(),
        })
    }

    fn locate(&self, s: f64) -> (usize, f64) {
        let k = self.kappa.len() - 1;
        let x = if s.is_nan() {
            0.0
        } else {
            (s - self.s0).clamp(0.0, k as f64 * self.h)
        };
        let j = ((x / self.h).floor() as usize).min(k - 1);
        (j, x - j as f64 * self.h)
    }

    /// Curvature at station `s`, 1/m (clamped to the fitted span).
    pub fn curvature(&self, s: f64) -> f64 {
        let (j, u) = self.locate(s);
        self.kappa[j] + (self.kappa[j + 1] - self.kappa[j]) * u / self.h
    }

    /// Heading at station `s`, rad (unwrapped, clamped to the fitted span).
    pub fn heading(&self, s: f64) -> f64 {
        let (j, u) = self.locate(s);
        self.theta[j]
            + self.kappa[j] * u
            + (self.kappa[j + 1] - self.kappa[j]) * u * u / (2.0 * self.h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A clothoid's exact headings are reproduced: the model holds
    /// `θ = θ0 + κ0 s + c s² / 2` exactly, so without the penalty (every
    /// segment holding a fix keeps the system regular) the fit is exact
    /// to rounding.
    #[test]
    fn exact_on_a_clothoid() {
        let (th0, k0, c) = (0.3, 0.01, 2e-4);
        let s: Vec<f64> = (0..60).map(|i| 3.0 + 7.3 * i as f64).collect();
        let course: Vec<f64> = s
            .iter()
            .map(|&x| wrap_pi(th0 + k0 * (x - 3.0) + 0.5 * c * (x - 3.0).powi(2)))
            .collect();
        let v = vec![10.0; s.len()];
        let cfg = CourseFitConfig {
            lambda: 0.0,
            knot_spacing: 10.0,
            ..CourseFitConfig::default()
        };
        let f = CourseCurvature::fit(&s, &course, &v, &cfg).unwrap();
        for &x in &[3.0, 50.0, 200.0, 400.0] {
            assert!((f.curvature(x) - (k0 + c * (x - 3.0))).abs() < 1e-7, "{x}");
        }
        assert!(CourseCurvature::fit(&s[..2], &course[..2], &v[..2], &cfg).is_err());
    }

    /// A criterium corner (straight, 6 m clothoid into a 14 m radius, 16 m
    /// of arc, 6 m out, straight) seen by courses 12.5 m apart with 0.016
    /// rad of noise, at four phases of the fixes against the corner: the
    /// Huber penalty keeps the corner sharper than the quadratic one.
    #[test]
    fn huber_penalty_keeps_a_sharp_corner() {
        let kmax = 1.0 / 14.0;
        let kappa = |x: f64| {
            let u = x - 100.0;
            if !(0.0..=28.0).contains(&u) {
                0.0
            } else if u < 6.0 {
                kmax * u / 6.0
            } else if u <= 22.0 {
                kmax
            } else {
                kmax * (28.0 - u) / 6.0
            }
        };
        // Heading by fine trapezoid integration of the curvature.
        let heading = |x: f64| {
            let n = 4000;
            let d = x / n as f64;
            (0..n)
                .map(|i| 0.5 * d * (kappa(i as f64 * d) + kappa((i + 1) as f64 * d)))
                .sum::<f64>()
        };
        let mut noise = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = move || {
            noise ^= noise << 13;
            noise ^= noise >> 7;
            noise ^= noise << 17;
            (noise as f64 / u64::MAX as f64 - 0.5) * 2.0 * 0.016 * 3f64.sqrt()
        };
        let (mut err_l2, mut err_huber) = (0.0, 0.0);
        for phase in [0.0, 3.1, 6.2, 9.4] {
            let s: Vec<f64> = (0..18).map(|i| phase + 12.5 * i as f64).collect();
            let course: Vec<f64> = s.iter().map(|&x| heading(x) + rnd()).collect();
            let v = vec![12.5; s.len()];
            let l2 = CourseFitConfig {
                huber_rate: 0.0,
                ..CourseFitConfig::default()
            };
            let fit_l2 = CourseCurvature::fit(&s, &course, &v, &l2).unwrap();
            let fit_h = CourseCurvature::fit(&s, &course, &v, &CourseFitConfig::default()).unwrap();
            for j in 0..=400 {
                let x = 80.0 + 0.17 * j as f64;
                err_l2 += (fit_l2.curvature(x) - kappa(x)).powi(2);
                err_huber += (fit_h.curvature(x) - kappa(x)).powi(2);
            }
        }
        assert!(err_huber < 0.8 * err_l2, "huber {err_huber} vs l2 {err_l2}");
    }
}
