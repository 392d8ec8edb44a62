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
//! pass's rate `r_j` (`HUBER_PASSES` passes).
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
//! then tips them too: `(v² κ)' = v² κ' + 2 v v' κ`, whose second term is
//! what braking adds), with
//! `v` the fixes' speeds linear between them, `φ_i` from the previous pass
//! (the first pass has `β = 0`) and `<(v² κ)'>` the rate averaged over one
//! fix interval around the rider's lean (`a_i` half the mean spacing of
//! the neighbouring fixes; the window is clamped to the fitted span, and
//! the lead's reach and the window to `MAX_SWING_REACH` knot spacings).
//! With the true curvature and lead the point form explains the simulated
//! swing but for a small remainder.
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
//! and refitting divides by that factor and diverges (each pass amplifies
//! the error near `f0` again), and modelling the point rate inside the
//! fit lets course noise into the near-blind band, where it comes out as a
//! zigzag of curvature and roll. Averaged over one fix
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
        // Chosen on the home scenarios before the tune/test split; not yet re-checked on tune.
        CourseFitConfig {
            knot_spacing: 4.0,
            // With δ below, a nearly pure total-variation penalty of
            // 2 λ δ = 200 per unit of curvature jump (module docs), chosen
            // with `bench gps` on seeds 11-13 and 21-28 (2 λ δ = 60 and
            // 600 were worse on one ride each), outside the bench's seeds
            // 1-3, so that the bench does not score its own tuning. A
            // total-variation penalty keeps a corner's entry sharp where a
            // quadratic one rounds it off (module docs).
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
        use crate::error::{check, Allowed};
        check("knot_spacing", cfg.knot_spacing, Allowed::Positive)?;
        check("speed_sigma", cfg.speed_sigma, Allowed::Positive)?;
        check("lambda", cfg.lambda, Allowed::NonNegative)?;
        check("min_speed", cfg.min_speed, Allowed::Finite)?;
        check("huber_rate", cfg.huber_rate, Allowed::NonNegative)?;
        check("station_sigma", cfg.station_sigma, Allowed::NonNegative)?;
        check("antenna.height", cfg.antenna.height, Allowed::Finite)?;
        check("lean_lead", lean_lead, Allowed::Finite)?;
        if s.len() != course.len() || s.len() != speed.len() {
            return Err(ClothoidError::Lengths {
                stations: s.len(),
                courses: course.len(),
                speeds: speed.len(),
            });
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
mod tests;
