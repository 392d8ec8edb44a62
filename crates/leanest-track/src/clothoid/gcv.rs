//! The smoothing fit's `λ` from its own fixes: generalised
//! cross-validation (GCV, Craven & Wahba 1979) of the fit's linearised
//! smoother.
//!
//! **Why.** The fit ([`super::SmoothConfig`]) is the posterior mean of a
//! road whose curvature rate is white with intensity `1/λ`, seen through
//! fixes with error `σ` ([`super::noise`]). Its smoothing is `λ σ²`; with
//! `σ` read from the fixes, a `λ` fixed on the simulator's roads is still
//! a guess about the road, and on a clothoid road with 3 m of white noise
//! at 1 Hz the best smoothing lies beyond a thousand times it
//! (`tests/fit_noise.rs`). GCV estimates the prediction error of the fit
//! from the fit itself, whatever the road.
//!
//! **The linear smoother.** At a converged fit `v₀` (fixes at their foot
//! points) the residuals are `r(v₀ + δ) ≈ r₀ + J δ`, with rows of three
//! kinds: the fixes' normal distances `J_f` (scaled by `1/σ`), the stiff
//! continuity rows `J_c`, and the penalty rows `sqrt(λ/h) D κ`. For a
//! penalty `f λ` the linearised fit solves
//!
//! ```text
//! N(f) δ = -(J_fᵀ r_f + J_cᵀ r_c + f J_pᵀ r_p),   N(f) = J_fᵀ J_f + J_cᵀ J_c + f J_pᵀ J_p
//! ```
//!
//! and moves the fixes' residuals to `e(f) = r_f + J_f δ(f)`: an affine map
//! of the data `y = -r_f` (each fix's offset from the curve) whose linear
//! part, the hat matrix, is `A(f) = J_f N(f)⁻¹ J_fᵀ`. (By the envelope
//! theorem the foot points' own move does not enter to first order; the
//! fixes' along-track error is absorbed by their stations.) GCV is
//!
//! ```text
//! V(f) = n |e(f)|² / (n - tr A(f))²,   tr A = Σ_i j_iᵀ N⁻¹ j_i
//! ```
//!
//! for `n` fixes, independent of `σ` (a common scale of the rows). Each
//! fix row `j_i` touches the 8 unknowns of one segment, all inside the
//! band (half-bandwidth 7), so the trace needs only the band of `N⁻¹`,
//! which the Takahashi recursion gives from the Cholesky factor in
//! `O(n p²)`, exactly (no stochastic trace estimate). `V` at one `f` costs
//! one banded factorisation; at `f = 1` the step is zero (the fit's own
//! minimum), so the search runs on the fitted curve's linearisation, and
//! the smoothing fit refits at the chosen `λ` and searches again from
//! there until the factor settles.
//!
//! **The search.** `log2 f` on a unit grid over the bounds
//! `[LOWEST, HIGHEST]` times the prior `λ`, then golden section in the
//! two cells around the grid's best. Degenerate cases keep the prior
//! ([`super::LambdaSource::PriorKept`]): no finite `V` (a smoother with
//! `tr A` within one of `n`), a flat `V`, or the best at the least
//! smoothing: GCV treats errors as independent, and errors correlated
//! from fix to fix (a receiver's own filter, 10 Hz fixes) look like
//! signal to it, so it follows them down to interpolation.

use super::banded::Banded;
use super::problem::{Problem, Row, BAND, ROWS_PER_SEGMENT};

/// Least `λ` the search may take, times the prior's.
pub const LOWEST: f64 = 1.0 / 256.0;
/// Largest `λ` the search may take, times the prior's: 2^16, a cut-off
/// wavenumber `(λ σ² Δs)^(-1/6)` 6.3 times lower than the prior's.
pub const HIGHEST: f64 = 65536.0;
/// Golden-section steps inside the grid's best two cells (0.618^12 of
/// two octaves: 0.006 of an octave).
const GOLDEN_STEPS: usize = 12;
/// A criterion whose range over the grid is below this share of its
/// least is flat.
const FLAT: f64 = 1e-6;

/// The fit's linearisation: the rows at `v`, split by kind.
struct Linear {
    /// `J_fᵀ J_f + J_cᵀ J_c` and `J_fᵀ r_f + J_cᵀ r_c`.
    base: Banded,
    base_g: Vec<f64>,
    /// The fixes' rows.
    fixes: Vec<Row>,
    /// The penalty's rows at the fit's `λ`.
    penalty: Vec<Row>,
}

impl Linear {
    fn new(prob: &Problem<'_>, v: &[f64], s: &[f64]) -> Self {
        let mut rows = Vec::new();
        prob.rows(v, s, &mut rows);
        let nf = prob.z.len();
        let n = v.len();
        let mut base = Banded::zeros(n, BAND);
        let mut base_g = vec![0.0; n];
        let mut penalty = Vec::with_capacity(prob.k);
        for (i, row) in rows.iter().enumerate() {
            if i >= nf && (i - nf) % ROWS_PER_SEGMENT == ROWS_PER_SEGMENT - 1 {
                penalty.push(*row);
            } else {
                accumulate(&mut base, &mut base_g, row, 1.0);
            }
        }
        rows.truncate(nf);
        Linear {
            base,
            base_g,
            fixes: rows,
            penalty,
        }
    }

    /// `V(f)`, `None` where the normal matrix is not positive definite or
    /// `n - tr A < 1`.
    fn score(&self, f: f64) -> Option<f64> {
        let mut nm = self.base.clone();
        let mut g = self.base_g.clone();
        for row in &self.penalty {
            accumulate(&mut nm, &mut g, row, f);
        }
        let ch = nm.cholesky()?;
        let rhs: Vec<f64> = g.iter().map(|x| -x).collect();
        let step = ch.solve(&rhs);
        let z = ch.inverse_band();
        let w = BAND + 1;
        let zat = |a: usize, b: usize| {
            let (a, b) = if a >= b { (a, b) } else { (b, a) };
            z[a * w + (a - b)]
        };
        let (mut rss, mut trace) = (0.0, 0.0);
        for (r, e, m) in &self.fixes {
            let e = &e[..*m];
            let fitted: f64 = e.iter().map(|&(i, x)| x * step[i]).sum();
            rss += (r + fitted).powi(2);
            for &(ia, xa) in e {
                for &(ib, xb) in e {
                    trace += xa * xb * zat(ia, ib);
                }
            }
        }
        let n = self.fixes.len() as f64;
        let dof = n - trace;
        (dof >= 1.0 && rss.is_finite()).then(|| n * rss / (dof * dof))
    }
}

/// Add `row`'s normal-equation terms, its weight scaled by `f`.
fn accumulate(nm: &mut Banded, g: &mut [f64], (r, e, m): &Row, f: f64) {
    for a in 0..*m {
        let (ia, va) = e[a];
        g[ia] += f * va * r;
        for &(ib, vb) in &e[..=a] {
            nm.add(ia, ib, f * va * vb);
        }
    }
}

/// The factor on `prob`'s `λ` that minimises the GCV score of the fit at
/// `v` (fixes at stations `s`), kept within [`LOWEST`] .. [`HIGHEST`] times
/// `prior`; `None` when the criterion is degenerate (module docs).
pub(super) fn best_factor(prob: &Problem<'_>, v: &[f64], s: &[f64], prior: f64) -> Option<f64> {
    if !(prob.cfg.lambda > 0.0 && prior > 0.0) {
        return None;
    }
    let lin = Linear::new(prob, v, s);
    let base = (prior / prob.cfg.lambda).log2();
    let (lo, hi) = (base + LOWEST.log2(), base + HIGHEST.log2());
    let steps = (hi - lo).round() as usize;
    let grid: Vec<(f64, f64)> = (0..=steps)
        .filter_map(|i| {
            let x = lo + i as f64;
            lin.score(x.exp2()).map(|v| (x, v))
        })
        .collect();
    let (best, &(bx, bv)) = grid
        .iter()
        .enumerate()
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))?;
    let worst = grid.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    // A minimum at the least smoothing that has a score (the grid drops
    // points with under one degree of freedom left) is interpolation's.
    if worst - bv <= FLAT * bv || best == 0 {
        return None;
    }
    // Golden section on [best - 1, best + 1] (clamped to the grid).
    let (mut a, mut b) = (
        grid[best.saturating_sub(1)].0,
        grid[(best + 1).min(grid.len() - 1)].0,
    );
    let score = |x: f64| lin.score(x.exp2()).unwrap_or(f64::INFINITY);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (score(c), score(d));
    for _ in 0..GOLDEN_STEPS {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = score(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = score(d);
        }
    }
    let (x, v) = if fc < fd { (c, fc) } else { (d, fd) };
    let x = if v <= bv { x } else { bx };
    Some(x.exp2())
}
