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
//! **The antenna's swing.** An antenna `H` m up the bike moves sideways at
//! `H cos(φ) φ'` while the rider tips in ([`crate::antenna`]), which turns
//! its course by `H cos(φ) φ' / v_i` at a fix of speed `v_i`. With the
//! rider in balance with the path `lean_lead` s ahead, at the station
//! `x = s + v lean_lead` and the speed `v(x)` there, `tan φ = v(x)² κ(x) /
//! g`, so `φ' = v(x) cos²φ (v² κ)'(x) / g` and the course a fix measures is
//!
//! ```text
//! c_i = θ(s_i) + β_i <(v² κ)'>_i,   β_i = H cos³φ_i v(x_i) / (g v_i),
//! <(v² κ)'>_i = (v² κ (x_i + a_i) - v² κ (x_i - a_i)) / (2 a_i),   x_i = s_i + v_i lean_lead
//! ```
//!
//! (at a constant speed `B <κ'>` with `B = H v² cos³φ / g`, the form
//! analysed below; riders brake into corners, and the speed's own change
//! then tips them too: on the simulated criterium modelling it takes the
//! led roll from 2.79 to 2.73 deg, mean of seeds 21-28, no lean
//! smoothing), with
//! `v` the fixes' speeds linear between them, `φ_i` from the previous pass
//! (the first pass has `β = 0`) and `<(v² κ)'>` the rate averaged over one
//! fix interval around the rider's lean (`a_i` half the mean spacing of
//! the neighbouring fixes; the window is clamped to the fitted span, and
//! the lead's reach and the window to [`MAX_SWING_REACH`] knot spacings).
//! With the true curvature and lead the point form explains the simulated
//! swing (0.022 rad RMS at 10 Hz on the criterium) to 0.005 rad.
//!
//! Why averaged, and why modelled inside the fit rather than subtracted:
//! a weave `κ = A sin(ω s)` is seen, with the point rate (and taking
//! `cos³φ ≈ 1`, the small-lean case, where `B` is largest; a lead only
//! shifts the swing's phase), as
//! `c = -A cos(ω s) (1/ω - B ω)`, blind at `ω² = 1/B`, which is
//! `f0 = sqrt(g/H) / 2π` in time whatever the speed: 0.53 Hz for `H` =
//! 0.9 m, at a 1 Hz receiver's Nyquist frequency. Below `f0` the courses
//! see curvature changes only by `1 - (f/f0)²`, so an unmodelled swing
//! rounds every corner; subtracting a swing estimated from a previous fit
//! and refitting divides by that factor and diverges (measured: three
//! passes doubled the roll error), and modelling the point rate inside the
//! fit lets course noise into the near-blind band (a criterium seed's
//! roundabout came out as a +25/-13 degree zigzag). Averaged over one fix
//! interval (`a = v T / 2`, fixes every `T` s) the weave is seen as
//! `-A cos(ω s) (1/ω - B sin(ω a) / a)`, which vanishes only where
//! `(4 H / (g T²)) x sin x = 1` with `x = ω a`: never below the fix rate
//! (`x < π`, where `x sin x <= 1.82`) while `H < g T² / 7.3` (1.3 m at
//! 1 Hz). The swing below the fixes' Nyquist frequency keeps at least
//! `sin(π/2) / (π/2) = 64 %` of its gain; what the fixes cannot resolve
//! stays noise. The penalty then smooths what the courses see weakly: the
//! defaults are a nearly pure total-variation penalty (λ large, δ small,
//! `2 λ δ = 200` per unit of curvature jump), which favours straights and
//! arcs joined by short transitions, as roads are.
//!
//! Every residual is linear in the unknowns, so each pass is one banded
//! Cholesky solve (half-bandwidth 3, wider by the knots the lead's reach
//! and one fix interval span when the swing is modelled), in time linear
//! in the ride's length.
//! The stations `s_i` come from the position fit
//! ([`super::ClothoidSpline::fix_s`]), refined with the receiver's speeds
//! by the pipeline ([`super::refine_stations`], `station_sigma`).

use super::banded::Banded;
use super::ClothoidError;
use crate::antenna::AntennaMount;
use leanest_core::kinematics::wrap_pi;
use leanest_core::G;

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
    /// pipeline then takes the antenna's offset (`ahead k`, `height k
    /// sin(phi)`) out of each fix's course and speed before this fit
    /// ([`crate::antenna`]), and this fit models its swing (`swing`).
    pub antenna: AntennaMount,
    /// Model the antenna's swing while the rider tips in (the module's
    /// `β <κ'>` term; only with `antenna.height > 0`). Off, the swing stays
    /// in the courses as noise (for comparisons).
    pub swing: bool,
}

impl Default for CourseFitConfig {
    fn default() -> Self {
        // Chosen on the simulated bicycle rides (tests/clothoid_sim.rs).
        CourseFitConfig {
            knot_spacing: 4.0,
            // With δ below, a nearly pure total-variation penalty of
            // 2 λ δ = 200 per unit of curvature jump (module docs), chosen
            // with `bench gps` on seeds 11-13 and 21-28 (2 λ δ = 60 and
            // 600 were worse on one ride each), outside the bench's seeds
            // 1-3. Against session 5's λ = 30, δ = 1e-3, the led steady roll
            // went 3.29 -> 2.93 deg (criterium) and 2.15 -> 1.94 deg
            // (descent), the steady acc_lat 0.080 -> 0.068 and 0.046 ->
            // 0.038 g (means over the 8 seeds, swing modelled); without
            // the swing it still helps the descent (1.93 deg).
            lambda: 1e6,
            speed_sigma: 0.2,
            min_speed: 2.0,
            // Curvature rates below 1/A^2 at A = 100 m are smoothed
            // quadratically (hard, with this λ); sharper corner entries
            // cost only linearly and keep their sharpness.
            huber_rate: 1e-4,
            station_sigma: 1.0,
            antenna: AntennaMount::default(),
            swing: true,
        }
    }
}

/// Longest window of the swing's averaged lean rate, s of travel (one
/// side): a gap in the fixes is no fix interval.
const MAX_SWING_WINDOW: f64 = 1.0;

/// Farthest the swing's lean station and its window reach from a fix, in
/// knot spacings (32 m at the default 4 m: 1 s at 115 km/h). Bounds the
/// band (memory and time) against a long lead or an absurd logged speed.
const MAX_SWING_REACH: f64 = 8.0;

/// Reweighting passes of the Huber penalty and of the swing's `β` (each
/// one banded solve).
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

/// One fix's place in the fit: its knot interval `j` and offset `u`, and
/// for the swing the curvature (`kappa`) and the rate of `v² κ` (`rate`)
/// at the rider's lean as combinations `Σ c x[i]` of the unknowns, and the
/// speed there (`led_speed`).
struct Row {
    j: usize,
    u: f64,
    kappa: [(usize, f64); 2],
    rate: Vec<(usize, f64)>,
    led_speed: f64,
}

impl CourseCurvature {
    /// Fit from stations `s` (non-decreasing, m), courses `course` (rad
    /// from north towards east, NaN where missing) and speeds `speed` (m/s),
    /// for a rider whose lean leads the path by `lean_lead` s (used where
    /// the antenna's swing is modelled: `cfg.swing` and
    /// `cfg.antenna.height > 0`).
    pub fn fit(
        s: &[f64],
        course: &[f64],
        speed: &[f64],
        cfg: &CourseFitConfig,
        lean_lead: f64,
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
            && cfg.station_sigma >= 0.0
            && cfg.antenna.height.is_finite()
            && lean_lead.is_finite())
        {
            return Err(ClothoidError::Config(format!(
                "{cfg:?}, lean_lead {lean_lead}"
            )));
        }
        if s.len() != course.len() || s.len() != speed.len() {
            return Err(ClothoidError::Config(format!(
                "stations {}, courses {}, speeds {} differ in length",
                s.len(),
                course.len(),
                speed.len()
            )));
        }
        // Usable fixes (station, unwrapped course, speed), in ride order.
        let mut data: Vec<(f64, f64, f64)> = Vec::with_capacity(s.len());
        for i in 0..s.len() {
            let (si, c, v) = (s[i], course[i], speed[i]);
            if !(si.is_finite() && c.is_finite() && v.is_finite() && v >= cfg.min_speed) {
                continue;
            }
            let c = data.last().map_or(c, |&(_, p, _)| p + wrap_pi(c - p));
            data.push((si, c, v));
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
        let interval = |x: f64| (((x - s0) / h).floor().max(0.0) as usize).min(k - 1);
        let swing = cfg.swing && cfg.antenna.height > 0.0;
        // The curvature at station `y` as a combination of knot unknowns.
        let kappa_at = |y: f64| -> [(usize, f64); 2] {
            let m = interval(y);
            let um = (y - s0 - m as f64 * h).clamp(0.0, h) / h;
            [(2 * m + 1, 1.0 - um), (2 * m + 3, um)]
        };
        // The fixes' speed at station `y`, linear between them (clamped).
        let speed_at = |y: f64| -> f64 {
            let i = data.partition_point(|d| d.0 <= y).clamp(1, data.len() - 1);
            let (a, b) = (data[i - 1], data[i]);
            if b.0 - a.0 <= 0.0 {
                return b.2;
            }
            let f = ((y - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
            a.2 + f * (b.2 - a.2)
        };
        // Each fix's interval j and its offset u in it, and for its swing
        // the curvature at the swing's station and the lean rate's
        // curvature rate there, as combinations of unknowns.
        let rows: Vec<Row> = (0..data.len())
            .map(|i| {
                let (si, _, v) = data[i];
                let j = interval(si);
                let reach = MAX_SWING_REACH * h;
                let xs = si + (v * lean_lead).clamp(-reach, reach);
                // Half a fix interval on either side (module docs), at
                // most a second's travel across a gap in the fixes.
                let last = data.len() - 1;
                let (prev, next) = (data[i.saturating_sub(1)].0, data[(i + 1).min(last)].0);
                let sides = if 0 < i && i < last { 2.0 } else { 1.0 };
                let a = (0.5 * (next - prev) / sides)
                    .min(v * MAX_SWING_WINDOW)
                    .min(reach)
                    .max(1e-3 * h);
                let (lo, hi) = ((xs - a).max(s0), (xs + a).min(s0 + total));
                let mut rate = Vec::with_capacity(4);
                if swing && hi - lo > 1e-6 * h {
                    for (sign, y) in [(-1.0, lo), (1.0, hi)] {
                        let vy = speed_at(y);
                        for (idx, c) in kappa_at(y) {
                            rate.push((idx, sign * c * vy * vy / (hi - lo)));
                        }
                    }
                }
                Row {
                    j,
                    u: si - s0 - j as f64 * h,
                    kappa: kappa_at(xs),
                    rate,
                    led_speed: speed_at(xs),
                }
            })
            .collect();
        let p = rows
            .iter()
            .map(|r| {
                let idx = r.rate.iter().map(|e| e.0).chain([2 * r.j, 2 * r.j + 3]);
                let (lo, hi) = idx.fold((usize::MAX, 0), |(a, b), i| (a.min(i), b.max(i)));
                hi - lo
            })
            .max()
            .unwrap_or(3)
            .max(3);
        // Continuity stiff against the best course weight (gaps ~ 1e-4 σ).
        let wmax = data.iter().fold(0.0f64, |a, d| a.max(d.2)) / cfg.speed_sigma;
        let wc = 1e4 * wmax;
        let mut continuity = Banded::zeros(n, p);
        for j in 0..k {
            let b = 2 * j;
            let e = [
                (b, -wc),
                (b + 1, -wc * 0.5 * h),
                (b + 2, wc),
                (b + 3, -wc * 0.5 * h),
            ];
            add(&mut continuity, &mut [], &e, 0.0);
        }
        // The curvature-rate penalty, reweighted for the Huber form.
        let mut weight = vec![1.0; k];
        let mut x: Vec<f64> = Vec::new();
        // Without a penalty or a swing there is nothing to iterate.
        let passes = if (cfg.huber_rate > 0.0 && cfg.lambda > 0.0) || swing {
            HUBER_PASSES
        } else {
            1
        };
        let mut e: Vec<(usize, f64)> = Vec::with_capacity(5);
        for pass in 0..passes {
            let mut nm = continuity.clone();
            let mut rhs = vec![0.0; n];
            for (&(_, c, v), r) in data.iter().zip(&rows) {
                let (j, u) = (r.j, r.u);
                let w = v / cfg.speed_sigma;
                let q = u * u / (2.0 * h);
                e.clear();
                e.extend([(2 * j, w), (2 * j + 1, w * (u - q)), (2 * j + 3, w * q)]);
                if swing && pass > 0 {
                    let kappa: f64 = r.kappa.iter().map(|&(i, c)| c * x[i]).sum();
                    let vx = r.led_speed;
                    let cos_phi = 1.0 / (vx * vx * kappa / G).hypot(1.0);
                    let beta = cfg.antenna.height * vx * cos_phi.powi(3) / (G * v);
                    for &(idx, c) in &r.rate {
                        match e.iter_mut().find(|(i, _)| *i == idx) {
                            Some(slot) => slot.1 += w * beta * c,
                            None => e.push((idx, w * beta * c)),
                        }
                    }
                }
                add(&mut nm, &mut rhs, &e, w * c);
            }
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
            if cfg.huber_rate > 0.0 {
                for (j, wj) in weight.iter_mut().enumerate() {
                    let r = (x[2 * j + 3] - x[2 * j + 1]).abs() / h;
                    *wj = if r > cfg.huber_rate {
                        cfg.huber_rate / r
                    } else {
                        1.0
                    };
                }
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

    /// A criterium corner's curvature at `u` m from its start: a 6 m
    /// clothoid into a 14 m radius, 16 m of arc, 6 m out.
    fn corner(u: f64) -> f64 {
        let kmax = 1.0 / 14.0;
        if !(0.0..=28.0).contains(&u) {
            0.0
        } else if u < 6.0 {
            kmax * u / 6.0
        } else if u <= 22.0 {
            kmax
        } else {
            kmax * (28.0 - u) / 6.0
        }
    }

    /// Heading at `x` by fine trapezoid integration of `kappa` from 0.
    fn heading(kappa: impl Fn(f64) -> f64, x: f64) -> f64 {
        let n = 4000;
        let d = x / n as f64;
        (0..n)
            .map(|i| 0.5 * d * (kappa(i as f64 * d) + kappa((i + 1) as f64 * d)))
            .sum()
    }

    /// Uniform noise of standard deviation `sigma` (xorshift from `seed`).
    fn noise(seed: u64, sigma: f64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x as f64 / u64::MAX as f64 - 0.5) * 2.0 * sigma * 3f64.sqrt()
        }
    }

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
        let f = CourseCurvature::fit(&s, &course, &v, &cfg, 0.0).unwrap();
        for &x in &[3.0, 50.0, 200.0, 400.0] {
            assert!((f.curvature(x) - (k0 + c * (x - 3.0))).abs() < 1e-7, "{x}");
        }
        assert!(CourseCurvature::fit(&s[..2], &course[..2], &v[..2], &cfg, 0.0).is_err());
    }

    /// A criterium corner (straight, 6 m clothoid into a 14 m radius, 16 m
    /// of arc, 6 m out, straight) seen by courses 12.5 m apart with 0.016
    /// rad of noise, at four phases of the fixes against the corner: the
    /// Huber penalty keeps the corner sharper than the quadratic one.
    #[test]
    fn huber_penalty_keeps_a_sharp_corner() {
        let kappa = |x: f64| corner(x - 100.0);
        let mut rnd = noise(0x9e37_79b9_7f4a_7c15u64, 0.016);
        let (mut err_l2, mut err_huber) = (0.0, 0.0);
        for phase in [0.0, 3.1, 6.2, 9.4] {
            let s: Vec<f64> = (0..18).map(|i| phase + 12.5 * i as f64).collect();
            let course: Vec<f64> = s.iter().map(|&x| heading(kappa, x) + rnd()).collect();
            let v = vec![12.5; s.len()];
            // The quadratic penalty at its own best weight (session 5),
            // not at the total-variation defaults' λ.
            let l2 = CourseFitConfig {
                huber_rate: 0.0,
                lambda: 30.0,
                ..CourseFitConfig::default()
            };
            let fit_l2 = CourseCurvature::fit(&s, &course, &v, &l2, 0.0).unwrap();
            let fit_h =
                CourseCurvature::fit(&s, &course, &v, &CourseFitConfig::default(), 0.0).unwrap();
            for j in 0..=400 {
                let x = 80.0 + 0.17 * j as f64;
                err_l2 += (fit_l2.curvature(x) - kappa(x)).powi(2);
                err_huber += (fit_h.curvature(x) - kappa(x)).powi(2);
            }
        }
        assert!(err_huber < 0.8 * err_l2, "huber {err_huber} vs l2 {err_l2}");
    }

    /// A chicane (6 m clothoids into a 14 m right-hand arc of 16 m, then
    /// the same to the left) at 12 m/s, fixes 12 m apart at four phases,
    /// the courses those of an antenna 0.9 m up a bike whose rider leans
    /// in balance 0.15 s ahead of the path, plus 0.01 rad of noise. Fitted
    /// with the swing modelled, the curvature comes out closer to the road's
    /// than with the swing left in the courses.
    #[test]
    fn modelling_the_swing_recovers_a_chicane() {
        let (v, lead, height) = (12.0, 0.15, 0.9);
        let kappa = |x: f64| corner(x - 100.0) - corner(x - 128.0);
        // The antenna's swing `height cos(phi) phi' / v`, with the lean
        // rate by central difference of the led balance along the path.
        let lean = |x: f64| (v * v * kappa(x + v * lead) / G).atan();
        let swing = |x: f64| {
            let d = 0.05;
            height * lean(x).cos() * (lean(x + d) - lean(x - d)) / (2.0 * d)
        };
        let mut rnd = noise(0x2545_f491_4f6c_dd1du64, 0.01);
        let cfg = CourseFitConfig {
            antenna: AntennaMount { ahead: 0.0, height },
            ..CourseFitConfig::default()
        };
        let off = CourseFitConfig {
            swing: false,
            ..cfg
        };
        let (mut err_on, mut err_off, mut swing_rms) = (0.0, 0.0, 0.0);
        for phase in [0.0, 3.1, 6.2, 9.4] {
            let s: Vec<f64> = (0..22).map(|i| phase + 12.0 * i as f64).collect();
            let course: Vec<f64> = s
                .iter()
                .map(|&x| heading(kappa, x) + swing(x) + rnd())
                .collect();
            swing_rms += s.iter().map(|&x| swing(x).powi(2)).sum::<f64>();
            let sp = vec![v; s.len()];
            let on = CourseCurvature::fit(&s, &course, &sp, &cfg, lead).unwrap();
            let no = CourseCurvature::fit(&s, &course, &sp, &off, lead).unwrap();
            for j in 0..=500 {
                let x = 90.0 + 0.15 * j as f64;
                err_on += (on.curvature(x) - kappa(x)).powi(2);
                err_off += (no.curvature(x) - kappa(x)).powi(2);
            }
        }
        let rms = |e: f64| (e / 2004.0).sqrt();
        eprintln!(
            "swing at the fixes {:.3} rad RMS; curvature RMSE with the swing modelled {:.4}, left in {:.4} 1/m",
            (swing_rms / 88.0).sqrt(),
            rms(err_on),
            rms(err_off)
        );
        assert!(err_on < 0.7 * err_off, "on {err_on} vs off {err_off}");
    }

    /// Courses that are exactly the module's model, `θ + β <(v² κ)'>`, for
    /// a corner whose speed drops 2 m/s as it turns in (a knot-aligned
    /// 8 m ramp to 0.05 1/m and back, fixes every 2 m, a nearly free
    /// penalty; the speed's kinks on fixes, as the fit's speeds are linear
    /// between them): the fit gives the curvature back (to 1e-7 1/m), and
    /// the same courses read with a constant speed (which changes the
    /// swing's `v²`, its `v(x) / v_i` and the led station) miss it by
    /// 3e-3 1/m.
    #[test]
    fn the_swing_follows_the_speed_change() {
        let kappa = |x: f64| {
            let up = ((x - 100.0) / 8.0).clamp(0.0, 1.0);
            let down = ((x - 200.0) / 8.0).clamp(0.0, 1.0);
            0.05 * (up - down)
        };
        let speed = |x: f64| {
            let slow = ((x - 90.0) / 20.0).clamp(0.0, 1.0);
            let fast = ((x - 196.0) / 20.0).clamp(0.0, 1.0);
            12.5 - 2.0 * (slow - fast)
        };
        let (height, lead) = (0.9, 0.15);
        let s: Vec<f64> = (0..=150).map(|i| 2.0 * i as f64).collect();
        let v: Vec<f64> = s.iter().map(|&x| speed(x)).collect();
        let theta = |x: f64| {
            let n = (x / 0.01).round() as usize;
            (0..n)
                .map(|j| 0.01 * kappa((j as f64 + 0.5) * 0.01))
                .sum::<f64>()
        };
        let u = |x: f64| speed(x).powi(2) * kappa(x);
        let course: Vec<f64> = s
            .iter()
            .zip(&v)
            .map(|(&si, &vi)| {
                // Half the fix spacing either side of the lean.
                let x = si + vi * lead;
                let (lo, hi) = ((x - 1.0).max(0.0), (x + 1.0).min(300.0));
                let cos_phi = 1.0 / (u(x) / G).hypot(1.0);
                let beta = height * cos_phi.powi(3) * speed(x) / (G * vi);
                theta(si) + beta * (u(hi) - u(lo)) / (hi - lo)
            })
            .collect();
        let cfg = CourseFitConfig {
            lambda: 1e-6,
            huber_rate: 0.0,
            antenna: AntennaMount { ahead: 0.0, height },
            ..CourseFitConfig::default()
        };
        let err = |f: &CourseCurvature| {
            (0..=2600)
                .map(|j| 20.0 + 0.1 * j as f64)
                .map(|x| (f.curvature(x) - kappa(x)).abs())
                .fold(0.0f64, f64::max)
        };
        let fit = CourseCurvature::fit(&s, &course, &v, &cfg, lead).unwrap();
        let flat = vec![11.5; s.len()];
        let constant = CourseCurvature::fit(&s, &course, &flat, &cfg, lead).unwrap();
        let (a, b) = (err(&fit), err(&constant));
        eprintln!("largest curvature error: speeds given {a:.2e}, constant speed {b:.2e} 1/m");
        assert!(a < 1e-6, "{a}");
        assert!(b > 1e-3, "{a} vs {b}");
    }

    /// A lead or a speed far beyond a bicycle's only reaches
    /// [`MAX_SWING_REACH`] knots: the band stays narrow and the fit
    /// finishes, finite; a NaN lead is refused.
    #[test]
    fn an_absurd_lead_stays_bounded() {
        let s: Vec<f64> = (0..2000).map(|i| 12.0 * i as f64).collect();
        let course: Vec<f64> = s.iter().map(|&x| (x / 500.0).sin()).collect();
        let mut v = vec![12.0; s.len()];
        v[700] = 200.0;
        let cfg = CourseFitConfig {
            antenna: AntennaMount {
                ahead: 0.0,
                height: 0.9,
            },
            ..CourseFitConfig::default()
        };
        for lead in [1e9, -1e9, 0.15] {
            let f = CourseCurvature::fit(&s, &course, &v, &cfg, lead).unwrap();
            assert!(f.kappa.iter().all(|k| k.is_finite()), "{lead}");
        }
        assert!(CourseCurvature::fit(&s, &course, &v, &cfg, f64::NAN).is_err());
    }
}
