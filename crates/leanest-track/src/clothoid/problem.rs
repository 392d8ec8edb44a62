//! The smoothing fit's least-squares problem ([`super::smooth`]) and its
//! Levenberg–Marquardt solver.
//!
//! Giving each knot its own pose (multiple shooting) makes every residual
//! depend on two neighbouring knots only, so the Gauss–Newton normal
//! matrix is banded (half-bandwidth 7) and each iteration costs time
//! linear in the ride length; the stiff continuity penalty `W` leaves gaps
//! of order `σ/W²`, reported as [`super::ClothoidSpline::max_gap`]. The
//! Jacobian is analytic, from the Fresnel moments: with
//! `θ(w) = θ_j + κ_j w + (κ_{j+1} - κ_j) w²/(2h)` and `J = [-sin θ, cos θ]`,
//! `∂P(u)/∂θ_j = u [-Y_0, X_0]`, `∂P(u)/∂κ_{j+1} = u³/(2h) [-Y_2, X_2]`,
//! `∂P(u)/∂κ_j = u² [-Y_1, X_1] - u³/(2h) [-Y_2, X_2]`,
//! arguments `(κ'_j u², κ_j u, θ_j)`. After each accepted step the fixes are
//! re-projected onto the curve (one Newton step along the tangent), so the
//! residual becomes the distance of each fix to the curve, not to a fixed
//! station. Levenberg–Marquardt damping keeps the first steps safe.

use super::banded::Banded;
use super::curve::Clothoid;
use super::fresnel::moments;
use super::smooth::SmoothConfig;
use super::ClothoidError;

/// Unknowns per knot: `(x_j, y_j, θ_j, κ_j)`.
pub(super) const NV: usize = 4;

/// One fit's data and knots; `rows` lays out its residuals as the fixes'
/// first (one each, in order), then per segment two position continuity
/// rows, one heading continuity row and one curvature-rate penalty row.
pub(super) struct Problem<'a> {
    /// The fixes, planar `[x, y]` in m, in ride order.
    pub(super) z: &'a [[f64; 2]],
    /// Arc length of every segment (the knot spacing), m.
    pub(super) h: f64,
    /// Number of segments (`k + 1` knots, `NV * (k + 1)` unknowns).
    pub(super) k: usize,
    /// The fit's settings; `cfg.lambda` is the current `λ`, m³ (the GCV
    /// search rescales it between solves).
    pub(super) cfg: SmoothConfig,
    /// Each segment's multiplier of `λ` ([`super::speed_penalty`]).
    pub(super) pen_scale: Vec<f64>,
}

/// One residual: value and up to 8 Jacobian entries `(unknown, ∂r/∂unknown)`.
pub(super) type Row = (f64, [(usize, f64); 8], usize);

/// Residual rows per segment after the fixes' ([`Problem`]); the last is
/// the penalty's.
pub(super) const ROWS_PER_SEGMENT: usize = 4;

/// Half-bandwidth of the normal matrix.
pub(super) const BAND: usize = 7;

impl Problem<'_> {
    /// Segment `j` at `v`: the clothoid of length `h` from knot `j`'s pose
    /// and curvature `κ_j`, with curvature rate `(κ_{j+1} - κ_j)/h`, 1/m².
    pub(super) fn segment(&self, v: &[f64], j: usize) -> Clothoid {
        let b = NV * j;
        Clothoid {
            x0: v[b],
            y0: v[b + 1],
            theta0: v[b + 2],
            kappa0: v[b + 3],
            dkappa: (v[b + 7] - v[b + 3]) / self.h,
            length: self.h,
        }
    }
    /// Each segment's curvature step `κ_{j+1} - κ_j` at `v`.
    pub(super) fn curvature_steps(&self, v: &[f64]) -> Vec<f64> {
        (0..self.k).map(|j| v[NV * j + 7] - v[NV * j + 3]).collect()
    }
    /// The segment holding station `s` (arc length, m) and the local arc
    /// length `u` in it, m; a station outside `[0, k h]` goes to the end
    /// segment, with `u` outside `[0, h]`.
    pub(super) fn seg_of(&self, s: f64) -> (usize, f64) {
        let j = ((s / self.h).floor().max(0.0) as usize).min(self.k - 1);
        (j, s - j as f64 * self.h)
    }
    /// Position residual rows (x then y) of a point at local `u` on segment `j`
    /// against `target`, scaled by `scale`, plus the extra `(unknown, ±1)` entries.
    fn pos_rows(&self, v: &[f64], j: usize, u: f64, target: [f64; 2], scale: f64) -> [Row; 2] {
        let c = self.segment(v, j);
        let (x, y) = moments(c.dkappa * u * u, c.kappa0 * u, c.theta0);
        let p = [c.x0 + u * x[0], c.y0 + u * y[0]];
        let b = NV * j;
        let (u2, u3h) = (u * u, u * u * u / (2.0 * self.h));
        let mk = |comp: usize| -> Row {
            // comp 0: x uses -Y_k; comp 1: y uses X_k.
            let m = |k: usize| if comp == 0 { -y[k] } else { x[k] };
            let mut e = [(0usize, 0.0); 8];
            e[0] = (b + comp, scale);
            e[1] = (b + 2, scale * u * m(0));
            e[2] = (b + 3, scale * (u2 * m(1) - u3h * m(2)));
            e[3] = (b + 7, scale * u3h * m(2));
            (scale * (p[comp] - target[comp]), e, 4)
        };
        [mk(0), mk(1)]
    }
    /// Distance row of a fix: the position residual's component along the
    /// curve's normal `[-sin θ, cos θ]` at the fix's foot point. With the
    /// station at the foot point the tangential component vanishes and,
    /// by the envelope theorem, the distance's gradient is the normal's
    /// projection of `∂P/∂z` (point-to-curve Gauss–Newton), which removes the
    /// slow sliding of a point-to-point fit.
    fn normal_row(&self, v: &[f64], j: usize, u: f64, target: [f64; 2], scale: f64) -> Row {
        let [rx, ry] = self.pos_rows(v, j, u, target, scale);
        let (sn, cs) = self.segment(v, j).heading(u).sin_cos();
        let mut e = [(0usize, 0.0); 8];
        e[0] = rx.1[0];
        e[0].1 *= -sn;
        e[1] = ry.1[0];
        e[1].1 *= cs;
        for m in 1..4 {
            e[m + 1] = (rx.1[m].0, -sn * rx.1[m].1 + cs * ry.1[m].1);
        }
        (-sn * rx.0 + cs * ry.0, e, 5)
    }
    pub(super) fn rows(&self, v: &[f64], s: &[f64], out: &mut Vec<Row>) {
        out.clear();
        let inv = 1.0 / self.cfg.sigma;
        for (zi, &si) in self.z.iter().zip(s) {
            let (j, u) = self.seg_of(si);
            out.push(self.normal_row(v, j, u, *zi, inv));
        }
        let w = self.cfg.continuity * inv;
        let pen0 = (self.cfg.lambda / self.h).sqrt();
        for j in 0..self.k {
            let pen = pen0 * self.pen_scale[j].sqrt();
            let b = NV * j;
            let next = [v[b + NV], v[b + NV + 1]];
            for (c, mut row) in self.pos_rows(v, j, self.h, next, w).into_iter().enumerate() {
                row.1[row.2] = (b + NV + c, -w);
                row.2 += 1;
                out.push(row);
            }
            let hw = w * self.h;
            let th_end = v[b + 2] + 0.5 * self.h * (v[b + 3] + v[b + 7]);
            let mut e = [(0usize, 0.0); 8];
            e[0] = (b + 2, hw);
            e[1] = (b + 3, hw * 0.5 * self.h);
            e[2] = (b + 7, hw * 0.5 * self.h);
            e[3] = (b + 6, -hw);
            out.push((hw * (th_end - v[b + 6]), e, 4));
            let mut e = [(0usize, 0.0); 8];
            e[0] = (b + 3, -pen);
            e[1] = (b + 7, pen);
            out.push((pen * (v[b + 7] - v[b + 3]), e, 2));
        }
    }
}

/// The least-squares cost: the sum of the rows' squared residuals
/// (dimensionless: the fixes' and continuity rows are scaled by `1/σ`,
/// the penalty's by `sqrt(λ/h)`).
fn cost(rows: &[Row]) -> f64 {
    rows.iter().map(|r| r.0 * r.0).sum()
}

/// Levenberg–Marquardt's first damping (relative to the normal matrix's
/// diagonal) from a cold start.
pub(super) const FIRST_DAMPING: f64 = 1e-3;
/// The first damping of a refit from the last fit with new penalty
/// weights ([`super::edge_penalty`]): the start is near the minimum, and
/// the stiff continuity rows make the diagonal so large that the cold
/// start's damping holds the curvatures' soft direction still (the first
/// step then passes the stopping test without moving the shape).
pub(super) const WARM_DAMPING: f64 = 1e-9;

/// Levenberg–Marquardt from `v` with the fixes at stations `s` (both
/// updated in place), the fixes re-projected after each step: iterations
/// and whether the stopping test passed.
pub(super) fn gauss_newton(
    prob: &Problem<'_>,
    v: &mut Vec<f64>,
    s: &mut [f64],
    total: f64,
    mu0: f64,
) -> Result<(usize, bool), ClothoidError> {
    let (cfg, h, points) = (&prob.cfg, prob.h, prob.z);
    let n = v.len();
    let mut rows = Vec::new();
    prob.rows(v, s, &mut rows);
    let mut c0 = cost(&rows);
    let mut mu = mu0;
    let mut iterations = 0;
    let mut converged = false;
    // Step scale: positions in m, headings times h, curvatures times h².
    let scale: Vec<f64> = (0..n)
        .map(|i| match i % NV {
            2 => h,
            3 => h * h,
            _ => 1.0,
        })
        .collect();
    for it in 0..cfg.max_iter {
        iterations = it + 1;
        let mut nm = Banded::zeros(n, BAND);
        let mut g = vec![0.0; n];
        for (r, e, m) in &rows {
            for a in 0..*m {
                let (ia, va) = e[a];
                g[ia] += va * r;
                for &(ib, vb) in &e[..=a] {
                    nm.add(ia, ib, va * vb);
                }
            }
        }
        let diag: Vec<f64> = (0..n).map(|i| nm.diag(i)).collect();
        let mut accepted = false;
        let mut step_norm = f64::INFINITY;
        for _ in 0..12 {
            let mut damped = nm.clone();
            for (i, d) in diag.iter().enumerate() {
                damped.add(i, i, mu * d.max(1e-12));
            }
            let rhs: Vec<f64> = g.iter().map(|x| -x).collect();
            let step = damped.solve(&rhs).ok_or(ClothoidError::Singular)?;
            let trial: Vec<f64> = v.iter().zip(&step).map(|(a, b)| a + b).collect();
            let mut trows = Vec::new();
            prob.rows(&trial, s, &mut trows);
            let c1 = cost(&trows);
            if c1.is_finite() && c1 <= c0 {
                step_norm = step
                    .iter()
                    .zip(&scale)
                    .fold(0.0f64, |a, (d, w)| a.max((d * w).abs()));
                *v = trial;
                mu = (mu / 3.0).max(1e-12);
                accepted = true;
                break;
            }
            mu *= 10.0;
        }
        if !accepted {
            // No decrease even with heavy damping: a minimum only if the
            // gradient vanishes (to rounding of the cost).
            let gmax = g
                .iter()
                .zip(&scale)
                .fold(0.0f64, |a, (x, w)| a.max((x / w).abs()));
            converged = gmax <= 1e-9 * c0.max(1.0);
            break;
        }
        // Re-project every fix onto the curve along the tangent.
        let mut moved: f64 = 0.0;
        for (zi, si) in points.iter().zip(s.iter_mut()) {
            let (j, u) = prob.seg_of(*si);
            let c = prob.segment(v, j);
            let p = c.position(u);
            let (sn, cs) = c.heading(u).sin_cos();
            let ds = ((zi[0] - p[0]) * cs + (zi[1] - p[1]) * sn).clamp(-h, h);
            let new = (*si + ds).clamp(0.0, total);
            moved = moved.max((new - *si).abs());
            *si = new;
        }
        prob.rows(v, s, &mut rows);
        let c1 = cost(&rows);
        let stalled = (c0 - c1).abs() <= 1e-5 * c0.max(1e-300);
        c0 = c1;
        if (step_norm <= cfg.tolerance && moved <= cfg.tolerance) || stalled {
            converged = true;
            break;
        }
    }
    Ok((iterations, converged))
}
