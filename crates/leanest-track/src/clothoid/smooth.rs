//! Least-squares clothoid spline with a curvature-rate penalty.
//!
//! Knots every `h` m of arc length carry the unknowns `z_j = (x_j, y_j, θ_j, κ_j)`;
//! segment `j` is the clothoid from pose `(x_j, y_j, θ_j)` with curvature
//! going linearly from `κ_j` to `κ_{j+1}`. The fit minimises
//!
//! ```text
//! Σ_i d(z_i, P)² / σ²                                      (fixes: distance to the curve)
//!   + λ Σ_j c_j (κ_{j+1} - κ_j)² / h                        (≈ λ ∫ κ'(s)² ds)
//!   + W² Σ_j (|E_j - (x_{j+1}, y_{j+1})|² + h² (Θ_j - θ_{j+1})²) / σ²   (continuity)
//! ```
//!
//! where `E_j`, `Θ_j` are segment `j`'s end position and heading, and
//! `c_j = (Δs_j / Δs_med)^p` scales the penalty with the local fix spacing
//! so that the fit smooths over one time at every speed
//! ([`super::speed_penalty`], `p` = [`SmoothConfig::speed_exponent`]); with
//! [`SmoothConfig::edge_threshold`] each `c_j` also carries Huber's weight
//! of its step, refitted a few rounds ([`super::edge_penalty`]). The
//! least-squares problem (multiple shooting: each knot its own pose, so the
//! normal matrix is banded) and its Levenberg–Marquardt solver are
//! [`super::problem`]'s.
//!
//! With `lambda_from_fixes` the curve's length is first shortened by the
//! fixes' noise (`shorten_by_the_noise`) and `λ` is chosen by generalised
//! cross-validation of the fit's linearised smoother ([`super::gcv`]):
//! refit at the chosen `λ` from the last fit, search again, until the
//! factor is within 10 % of 1 (at most 4 refits).

use super::curve::Clothoid;
use super::problem::{gauss_newton, Problem, FIRST_DAMPING, NV};
use super::spline::{ClothoidSpline, LambdaSource};
use super::ClothoidError;
use crate::error::{check, Allowed, ParamError};

/// Settings of the smoothing fit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct SmoothConfig {
    /// Arc length between curvature knots `h`, m.
    pub knot_spacing: f64,
    /// Standard deviation of a fix's position error `σ`, m (with
    /// `sigma_from_fixes`, the fallback for a ride too short to read it).
    pub sigma: f64,
    /// Read `σ` from the fixes themselves ([`super::fix_noise`]) instead
    /// of taking `sigma`. Applied by the GPS pipeline
    /// (`ocp::pipeline::estimate`), which has the fixes' times;
    /// `ClothoidSpline::fit` takes `sigma` as given.
    pub sigma_from_fixes: bool,
    /// Shortest chord between the fit's starting stations, m (see
    /// `initial_stations`), at most half the knot spacing; 0: `sigma`.
    /// The pipeline keeps it at the configured `sigma` when it reads
    /// `sigma` from the fixes: the read noise is that of fixes a second
    /// apart, not the white error between neighbouring fixes that makes
    /// the chords long.
    pub min_chord: f64,
    /// Curvature-rate penalty `λ`, m³ (larger: smoother curvature); with
    /// `lambda_from_fixes`, the prior the search starts from and falls
    /// back to.
    pub lambda: f64,
    /// Choose `λ` per fit by generalised cross-validation of the fit's own
    /// linearised smoother ([`super::gcv`]) instead of taking `lambda`,
    /// after shortening the curve by the noise `sigma` (where GCV keeps the
    /// prior, the fit is redone at the plain length). Both take the
    /// fixes' errors as independent with standard deviation `sigma`: turn
    /// it off for dense fixes with a per-second `sigma` (the GPS pipeline
    /// does below 0.9 s between fixes, and where the ride has the
    /// receiver's Doppler course, whose stations alone come from this fit).
    pub lambda_from_fixes: bool,
    /// Shorten the curve by the noise `sigma` (`shorten_by_the_noise`)
    /// even without `lambda_from_fixes`, which does but for a fit that
    /// keeps the prior `lambda` (`PriorKept`). The GPS
    /// pipeline turns it off where it turns `lambda_from_fixes` off.
    pub shorten_by_noise: bool,
    /// Undo a receiver's own position smoothing before the fit, where the
    /// fixes show one ([`crate::receiver_smoothing`]). Applied by the GPS
    /// pipeline, to fixes about a second apart. Off by default: its read
    /// of the smoothing takes phones for smoothed on tune (module docs).
    pub undo_receiver_smoothing: bool,
    /// Exponent `p` of the per-segment penalty's scaling with the fixes'
    /// local spacing (module `clothoid::speed_penalty`, derived there): segment `j`'s `λ` is
    /// `λ (Δs_j / Δs_med)^p`, `Δs_j` the arc length per fix around it and
    /// `Δs_med` the ride's median. 0: one `λ` for the whole ride. 5 keeps
    /// the fit's cut-off in time (Hz) the same at every speed, which is
    /// what the lean's `v² κ` needs; a fixed `λ` cuts off at a frequency
    /// that grows as `v^(5/6)`, smoothing slow corners hardest.
    pub speed_exponent: f64,
    /// Huber threshold `δ` of the curvature-rate penalty, in the prior
    /// standard deviations of a segment's curvature step (module
    /// `clothoid::edge_penalty`, derived there): steps beyond it are
    /// charged linearly, so a corner can end where its fixes do. 0: the
    /// quadratic penalty alone. With `lambda_from_fixes` the `λ` search
    /// refits with the weights of the first `λ` (not re-weighted per `λ`,
    /// and cross-validation takes them as fixed): that combination is
    /// untested.
    pub edge_threshold: f64,
    /// Continuity weight `W` (dimensionless).
    pub continuity: f64,
    /// Most Gauss–Newton iterations.
    pub max_iter: usize,
    /// Converged when the largest step (positions in m, headings times
    /// `h`, curvatures times `h²`) and the largest re-projection move are
    /// both below this, m, or when an iteration changes the cost by less
    /// than 1e-5 of itself. The curve can slide along itself almost freely
    /// (only its ends pin it), so the iterates creep by millimetres long
    /// after the shape has settled: 1 mm is three orders below a fix's error.
    pub tolerance: f64,
}

impl Default for SmoothConfig {
    fn default() -> Self {
        // h chosen on the simulated criterium (tests/clothoid_sim.rs).
        SmoothConfig {
            knot_spacing: 10.0,
            // The fallback where the fixes are too few to read it: it
            // keeps a direct fit's `lambda sigma^2` at the 9e3 m^5 of the
            // fixed 1.5 m and 4e3 before (typical of the read noise: 1 Hz
            // phones 0.6-1.1 m, 10 Hz loggers 0.3-0.4 m on tune).
            sigma: 0.53,
            sigma_from_fixes: true,
            min_chord: 0.0,
            // The road prior `1/q` of [`super::noise`] (curvature rate
            // white with intensity `q`), with `sigma` read from the fixes.
            // Tuned: `cargo run --release -p leanest-eval --example
            // gps_population -- --lead 0.4 --variant 0,LAMBDA,10,0.4`
            // (tune seeds 1000-1019, bicycle families, steady; median
            // RMSE of the positions-only receivers, deg): at 4e3 / 1.6e4 /
            // 3.2e4 / 6.4e4 / 1.28e5 the 1 Hz phones 6.16 / 5.20 / 5.05 /
            // 5.08 / 5.39, the 10 Hz loggers 3.62 / 3.63 / 3.70 / 3.86 /
            // 4.13, the bike computers (which smooth their own fixes, so
            // read a small noise) 7.15 / 6.99 / 6.90 / 6.82 / 6.78. With
            // the fixed `sigma` 1.5 and `lambda` 4e3 before: 5.30 / 3.89 /
            // 6.78.
            lambda: 3.2e4,
            undo_receiver_smoothing: false,
            // Off: tried on tune (`leanest bench gps --split tune --draws
            // 20`, loaded machine; 1 Hz OCP median / p95 deg, prior ->
            // cross-validation): descent 5.22 / 9.22 -> 5.50 / 8.91,
            // criterium 4.63 / 10.73 -> 4.61 / 10.73, mountain 3.35 / 9.39
            // -> 3.44 / 9.91; positions-only receivers 6.93 / 5.05 / 5.54
            // -> 6.75 / 4.97 / 5.53, Doppler ones (stations only) 4.24 /
            // 3.33 / 2.86 -> 4.28 / 3.46 / 3.03. No help overall; +8 % CPU.
            // For positions-only rides alone (the pipeline now keeps it
            // off where the ride has Doppler course; same bench, loaded
            // machine, `--markdown /tmp/gcv_tune.md`): Doppler receivers
            // unchanged, positions-only 6.75 / 4.97 / 5.53 as above, but
            // the 1 Hz medians 5.22 / 4.63 / 3.35 -> 5.50 / 4.61 / 3.35
            // and p95 9.22 / 10.73 / 9.39 -> 8.91 / 10.73 / 9.91: still
            // worse on the descent median and the mountain p95, so off.
            // Re-measured (`GPSPEAK_GCV=1 target/release/examples/gps_peak
            // --draws 20 --worst 0`, tune, 1 Hz bicycle draws, loaded
            // machine; OCP median / p95, off -> on): descent 4.72 / 7.13
            // -> 4.52 / 6.12, criterium 3.96 / 5.82 -> 4.04 / 5.77,
            // mountain 3.40 / 5.53 -> 3.40 / 5.79: the criterium median
            // and the mountain p95 worse, so still off.
            lambda_from_fixes: false,
            // Off: the shortening alone, positions-only rides (same bench,
            // `--markdown /tmp/gcv_tune.md`, loaded machine): positions-only
            // 6.93 / 5.05 / 5.54 -> 6.74 / 5.10 / 5.52, 1 Hz medians 5.22 /
            // 4.63 / 3.35 -> 5.22 / 4.62 / 3.35, p95 9.22 / 10.73 / 9.39 ->
            // 9.08 / 10.73 / 9.48: within the draws' noise either way.
            shorten_by_noise: false,
            // 5: one cut-off in time at every speed (derived in
            // `speed_penalty`), not a fitted number. Tuned: checked against 0
            // on `leanest bench gps --split tune --draws 20` (loaded
            // machine; OCP RMSE median / p95, deg, 0 -> 5): 1 Hz positions
            // descent 5.42 / 7.93 -> 4.83 / 7.84, criterium 5.04 / 5.92 ->
            // 4.90 / 5.90, mountain 4.80 / 6.13 -> 4.63 / 5.71; 1 Hz
            // Doppler 4.24 / 5.21 -> 4.31 / 5.14, 3.33 / 5.13 -> 3.42 /
            // 5.09, 2.85 / 4.61 -> 2.84 / 4.74; whole families 4.68 /
            // 6.30 -> 4.72 / 6.30, 4.11 / 5.69 -> 3.84 / 5.35, 3.25 /
            // 5.36 -> 3.26 / 4.93.
            speed_exponent: 5.0,
            // Off. Tried on tune (`GPSEXIT_EDGE=.. [GPSEXIT_KNOT=..] cargo
            // run --release -p leanest-eval --example gps_exit -- --draws
            // 20`, 1 Hz bicycle draws, OCP RMSE median / p95, deg; loaded
            // machine): off 4.72/7.13, 3.96/5.82, 3.40/5.53 (descent,
            // criterium, mountain); 1.345 4.92/7.06, 3.89/5.85, 3.47/5.28;
            // 3 4.67/6.76, 3.88/5.77, 3.40/5.65; 3 with 3.3 m knots
            // 4.88/6.80, 4.10/5.78, 3.35/5.47. Hairpin-exit errors did not
            // fall (steady 17.7 -> 17.9-18.9 deg on positions-only exits).
            edge_threshold: 0.0,
            continuity: 1.0e3,
            max_iter: 100,
            tolerance: 1e-3,
        }
    }
}

/// The fit's starting stations: the chord lengths of the polyline through
/// the fixes thinned to points at least `min_chord` m apart (the chain of
/// kept points and their stations), each fix placed at its projection on
/// its kept chord.
///
/// Why thin: the curve's length is fixed by the total (`k` segments of
/// `h`), and the chords of noisy fixes are longer than the path. Two fixes
/// `L` apart whose errors differ by `e` across the path make a chord
/// `sqrt(L^2 + e^2) ≈ L + e^2 / (2 L)`: at 10 Hz (`L` about 1 m, `e` a few
/// decimetres) that is a few per cent of the ride, which the fit can only
/// put into loops of the curve (seen: a 33 m loop, 82 deg of roll error,
/// on a 10 Hz criterium whose raw chords were 3.7 % longer than the
/// path). Chords of at least the fix error `sigma` keep `e^2 / (2 L)` to a
/// fraction of `e`; a corner of radius `R` loses `L^3 / (24 R^2)` a chord
/// (0.5 % of it at `L` = 5 m, `R` = 15 m), so `L` stays at most half a knot
/// spacing, the fit's own resolution. At 1 Hz at riding speed the fixes
/// are farther apart than that and nothing changes.
fn initial_stations(points: &[[f64; 2]], min_chord: f64) -> (Vec<([f64; 2], f64)>, Vec<f64>) {
    let dist = |a: [f64; 2], b: [f64; 2]| (b[0] - a[0]).hypot(b[1] - a[1]);
    let n = points.len();
    let mut chain = vec![(points[0], 0.0)];
    let mut kept = vec![0];
    for (i, &p) in points.iter().enumerate().skip(1) {
        let (last, sl) = chain[chain.len() - 1];
        let d = dist(last, p);
        if d >= min_chord || (i == n - 1 && d > 0.0) {
            chain.push((p, sl + d));
            kept.push(i);
        }
    }
    let mut s = vec![0.0; n];
    for w in 0..kept.len() {
        let (a, sa) = chain[w];
        s[kept[w]] = sa;
        let Some(&(b, sb)) = chain.get(w + 1) else {
            // Fixes after the last kept one sit on it.
            for x in &mut s[kept[w] + 1..] {
                *x = sa;
            }
            break;
        };
        let len = sb - sa;
        for i in kept[w] + 1..kept[w + 1] {
            let p = points[i];
            let along = ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])) / len;
            s[i] = sa + along.clamp(0.0, len);
        }
    }
    (chain, s)
}

/// The stations `s` and the chain's scaled so the chain's length is that
/// of the path under fixes with independent errors `sigma` per axis.
///
/// Why: a chord between two such fixes, of length `L` along the path,
/// has an error across it of variance `2 σ²`, so it is `sqrt(L² + e²) ≈ L
/// + σ² / L` long on average: 9 % too long at 1 Hz with 3 m of noise 10 m
/// apart. The fit's curve has the chain's length, and it can only put the
/// excess into wiggles, which a criterion that lets the data choose the
/// smoothing (`lambda_from_fixes`) then rewards with less smoothing. Each
/// chord `c` counts as `sqrt(c² - 2 σ²)` (at least half of `c`). Only with
/// `lambda_from_fixes` or `shorten_by_noise`, whose pipeline use is at 1 Hz
/// and slower, where `σ` is the independent error between neighbours.
fn shorten_by_the_noise(chain: &mut [([f64; 2], f64)], s: &mut [f64], sigma: f64) {
    let raw = chain[chain.len() - 1].1;
    let debiased: f64 = chain
        .windows(2)
        .map(|w| {
            let c = w[1].1 - w[0].1;
            (c * c - 2.0 * sigma * sigma).max(0.25 * c * c).sqrt()
        })
        .sum();
    if raw > 0.0 && debiased > 0.0 {
        let rho = debiased / raw;
        chain.iter_mut().for_each(|c| c.1 *= rho);
        s.iter_mut().for_each(|x| *x *= rho);
    }
}

/// Fit the smoothing spline (see the module docs).
pub(super) fn smooth(
    points: &[[f64; 2]],
    cfg: &SmoothConfig,
) -> Result<ClothoidSpline, ClothoidError> {
    check("tolerance", cfg.tolerance, Allowed::Positive)?;
    if cfg.max_iter == 0 {
        return Err(ParamError::TooSmall {
            name: "max_iter",
            value: 0,
            min: 1,
        }
        .into());
    }
    check("knot_spacing", cfg.knot_spacing, Allowed::Positive)?;
    check("sigma", cfg.sigma, Allowed::Positive)?;
    check("continuity", cfg.continuity, Allowed::Positive)?;
    check("lambda", cfg.lambda, Allowed::NonNegative)?;
    check("edge_threshold", cfg.edge_threshold, Allowed::NonNegative)?;
    if points.len() < 3 {
        return Err(ClothoidError::TooFewPoints {
            needed: 3,
            got: points.len(),
        });
    }
    // Chord-length stations over the thinned polyline, and their total,
    // which fixes the curve's length (`k` segments of `h`).
    check("min_chord", cfg.min_chord, Allowed::NonNegative)?;
    let chord = if cfg.min_chord > 0.0 {
        cfg.min_chord
    } else {
        cfg.sigma
    };
    let (mut chain, mut s) = initial_stations(points, chord.min(0.5 * cfg.knot_spacing));
    if cfg.lambda_from_fixes || cfg.shorten_by_noise {
        shorten_by_the_noise(&mut chain, &mut s, cfg.sigma);
    }
    let total = s[s.len() - 1];
    if total < 2.0 * cfg.knot_spacing.min(1.0) {
        return Err(ClothoidError::TooFewPoints { needed: 3, got: 1 });
    }
    let k = ((total / cfg.knot_spacing).round() as usize).max(1);
    let h = total / k as f64;
    let along = |q: f64| -> [f64; 2] {
        let q = q.clamp(0.0, total);
        let i = chain
            .partition_point(|c| c.1 <= q)
            .clamp(1, chain.len() - 1);
        let ((a, sa), (b, sb)) = (chain[i - 1], chain[i]);
        let d = sb - sa;
        let f = if d > 0.0 { (q - sa) / d } else { 0.0 };
        [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    };
    let mut v = vec![0.0; NV * (k + 1)];
    let mut prev_th: Option<f64> = None;
    for j in 0..=k {
        let sj = j as f64 * h;
        let p = along(sj);
        let (a, b) = (along(sj - h), along(sj + h));
        let th = (b[1] - a[1]).atan2(b[0] - a[0]);
        let th = prev_th.map_or(th, |q| q + leanest_core::kinematics::wrap_pi(th - q));
        prev_th = Some(th);
        v[NV * j..NV * j + 3].copy_from_slice(&[p[0], p[1], th]);
    }
    check("speed_exponent", cfg.speed_exponent, Allowed::NonNegative)?;
    let pen_scale = super::speed_penalty::segment_scales(&s, h, k, cfg.speed_exponent);
    let mut prob = Problem {
        z: points,
        h,
        k,
        cfg: *cfg,
        pen_scale,
    };
    let (mut iterations, mut converged) =
        gauss_newton(&prob, &mut v, &mut s, total, FIRST_DAMPING)?;
    if cfg.edge_threshold > 0.0 {
        let (it, conv) = super::edge_penalty::huber_rounds(&mut prob, &mut v, &mut s, total)?;
        iterations += it;
        converged = conv;
    }
    let mut source = LambdaSource::Config;
    if cfg.lambda_from_fixes {
        source = LambdaSource::PriorKept;
        for _ in 0..MAX_ROUNDS {
            let Some(f) = super::gcv::best_factor(&prob, &v, &s, cfg.lambda) else {
                break;
            };
            source = LambdaSource::CrossValidation;
            if f.ln().abs() < SETTLED {
                break;
            }
            prob.cfg.lambda *= f;
            let (it, conv) = gauss_newton(&prob, &mut v, &mut s, total, FIRST_DAMPING)?;
            iterations += it;
            converged = conv;
        }
    }
    if source == LambdaSource::PriorKept && !cfg.shorten_by_noise {
        // The shortening was for the cross-validated fit; keeping the
        // prior means the plain fit, at its own length.
        let plain = SmoothConfig {
            lambda_from_fixes: false,
            ..*cfg
        };
        let fit = smooth(points, &plain)?;
        let lambda = fit.lambda();
        return Ok(fit.with_lambda(lambda, LambdaSource::PriorKept));
    }
    let segments: Vec<Clothoid> = (0..k).map(|j| prob.segment(&v, j)).collect();
    let mut max_gap: f64 = 0.0;
    for j in 0..k.saturating_sub(1) {
        let (x, y, _) = segments[j].end_pose();
        let nx = &segments[j + 1];
        max_gap = max_gap.max((x - nx.x0).hypot(y - nx.y0));
    }
    let offsets = points
        .iter()
        .zip(&s)
        .map(|(zi, &si)| {
            let (j, u) = prob.seg_of(si);
            let c = &segments[j];
            let p = c.position(u);
            let (sn, cs) = c.heading(u).sin_cos();
            -(zi[0] - p[0]) * sn + (zi[1] - p[1]) * cs
        })
        .collect();
    Ok(
        ClothoidSpline::from_parts(segments, s, offsets, max_gap, iterations)
            .with_convergence(converged)
            .with_lambda(prob.cfg.lambda, source),
    )
}

/// Most refits of the `λ` search: each linearises at the last fit.
const MAX_ROUNDS: usize = 4;
/// The search has settled when the next factor's log is below this
/// (10 %, a sixtieth of the cut-off wavenumber's change per octave).
const SETTLED: f64 = 0.1;
