//! The position fit's smoothing follows the fixes' own noise
//! (`clothoid::noise`, `ocp::pipeline::fit_for_fixes`).

use leanest_track::clothoid::{Clothoid, ClothoidSpline, FitMethod, LambdaSource, SmoothConfig};
use leanest_track::ocp::pipeline::fit_for_fixes;

/// Deterministic standard normals (Box-Muller on a hashed counter).
fn normals(n: usize, seed: u64) -> Vec<f64> {
    let u = |k: u64| {
        let mut x =
            k.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ seed.wrapping_mul(0xD1B5_4A32_D192_ED03);
        x ^= x >> 31;
        x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x ^= x >> 29;
        ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..n as u64)
        .map(|k| (-2.0 * u(2 * k).ln()).sqrt() * (std::f64::consts::TAU * u(2 * k + 1)).cos())
        .collect()
}

/// A road of straights and arcs entered and left by clothoids: `(length,
/// end curvature)` pieces, curvature linear over each.
fn road() -> Vec<Clothoid> {
    let pieces = [
        (150.0, 0.0),
        (30.0, 1.0 / 40.0),
        (60.0, 1.0 / 40.0),
        (30.0, 0.0),
        (120.0, 0.0),
        (25.0, -1.0 / 25.0),
        (40.0, -1.0 / 25.0),
        (25.0, 0.0),
        (200.0, 0.0),
        (40.0, 1.0 / 60.0),
        (90.0, 1.0 / 60.0),
        (40.0, 0.0),
        (150.0, 0.0),
    ];
    let mut out: Vec<Clothoid> = Vec::new();
    let (mut x, mut y, mut th, mut k) = (0.0, 0.0, 0.0, 0.0);
    for _ in 0..3 {
        for &(len, k1) in &pieces {
            let c = Clothoid {
                x0: x,
                y0: y,
                theta0: th,
                kappa0: k,
                dkappa: (k1 - k) / len,
                length: len,
            };
            (x, y, th) = c.end_pose();
            k = k1;
            out.push(c);
        }
    }
    out
}

/// Point and curvature of `road` at arc length `s`.
fn at(road: &[Clothoid], mut s: f64) -> ([f64; 2], f64) {
    for c in road {
        if s <= c.length {
            return (c.position(s), c.curvature(s));
        }
        s -= c.length;
    }
    let c = &road[road.len() - 1];
    (c.position(c.length), c.curvature(c.length))
}

/// Curvature RMSE (1/m) of `fit` on fixes `pts` of truth curvature `k`,
/// the first and last tenth left out (the free ends).
fn curvature_rmse(pts: &[[f64; 2]], k: &[f64], fit: FitMethod) -> f64 {
    let sp = ClothoidSpline::fit(pts, fit).expect("fit");
    let n = pts.len();
    let idx = n / 10..n - n / 10;
    let m = idx.len() as f64;
    (idx.map(|i| (sp.curvature(sp.fix_s()[i]) - k[i]).powi(2))
        .sum::<f64>()
        / m)
        .sqrt()
}

/// On a known road at 10 m/s with known noise, the prior smoothing the
/// pipeline sets up from the fixes (noise read from them, then shared per
/// second; cross-validation off), against a grid of `sigma` at 1/8 .. 32 times the chosen one
/// (factors of 2, so `lambda sigma^2` by 4 a step), for 1 Hz fixes with
/// white errors of 0.5 and 3 m and for 10 Hz fixes whose errors are
/// correlated over the second (one 1 Hz error, linearly interpolated).
///
/// What holds, and is asserted: the chosen smoothing never over-smooths
/// (every best grid point is at or above the chosen one), and for the
/// 0.5 m 1 Hz and the 10 Hz fixes the best points lie within one step of
/// each other, inside the grid. What does not hold: with 3 m of white
/// noise at 1 Hz the best is beyond 32 times (the grid's edge; measured
/// best indices 5, 8, 6), so on this road the road prior `lambda`, chosen
/// on the simulator's roads, is too loose for noisy 1 Hz fixes: reading
/// `sigma` from the fixes is not enough there (a data-driven `lambda`,
/// e.g. generalised cross-validation, is the open next step).
///
/// Cross-validation (`lambda_from_fixes`, `clothoid::gcv`, which also
/// shortens the curve by the fixes' noise) is then asked for on each case:
/// asserted below.
///
/// Why it should: the fit is the posterior mean for a road prior
/// `1/lambda` and the fix noise `sigma` (`clothoid::noise`), so with
/// `sigma` right the best smoothing would be the same multiple of the
/// chosen one whatever the noise and rate if the road were the prior's
/// (white curvature rate); the read noise is within about 15 % of the
/// drawn one (the `clothoid::noise` tests), a quarter of a grid step.
#[test]
fn the_smoothing_read_from_the_fixes_never_over_smooths() {
    let road = road();
    let total: f64 = road.iter().map(|c| c.length).sum();
    let mut rows = Vec::new();
    let mut gcv_rows = Vec::new();
    // Cases whose kept prior was checked to be the plain fit (below).
    let mut prior_kept_checked = Vec::new();
    for (rate, sigma, correlated) in [(1.0, 0.5, false), (1.0, 3.0, false), (10.0, 1.0, true)] {
        let dt = 1.0 / rate;
        let n = (total / 10.0 / dt) as usize;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let secs = (n as f64 * dt) as usize + 2;
        let (ex, ey) = (normals(secs * 10 + n, 7), normals(secs * 10 + n, 8));
        let err = |e: &[f64], i: usize| {
            if correlated {
                let u = t[i];
                let j = u.floor() as usize;
                let f = u - j as f64;
                sigma * (e[j] * (1.0 - f) + e[j + 1] * f)
            } else {
                sigma * e[i]
            }
        };
        let mut pts = Vec::with_capacity(n);
        let mut k = Vec::with_capacity(n);
        for (i, ti) in t.iter().enumerate() {
            let (p, kk) = at(&road, 10.0 * ti);
            pts.push([p[0] + err(&ex, i), p[1] + err(&ey, i)]);
            k.push(kk);
        }
        // Cross-validation asked for: the pipeline's gate keeps it at 1 Hz
        // and drops it for fixes closer than the independent interval.
        let asked = SmoothConfig {
            lambda_from_fixes: true,
            ..SmoothConfig::default()
        };
        let chosen = fit_for_fixes(FitMethod::Smooth(asked), &pts, &t, false);
        let FitMethod::Smooth(c) = chosen else {
            panic!("not a smoothing fit")
        };
        // The prior's smoothing (no cross-validation) and its grid.
        let c = SmoothConfig {
            lambda_from_fixes: false,
            ..c
        };
        let got = curvature_rmse(&pts, &k, FitMethod::Smooth(c));
        let grid: Vec<f64> = [0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0]
            .iter()
            .map(|f| {
                let cfg = SmoothConfig {
                    sigma: c.sigma * f,
                    min_chord: c.min_chord,
                    ..c
                };
                curvature_rmse(&pts, &k, FitMethod::Smooth(cfg))
            })
            .collect();
        let best = grid.iter().copied().fold(f64::INFINITY, f64::min);
        let gcv_cfg = SmoothConfig {
            lambda_from_fixes: true,
            ..c
        };
        let sp = ClothoidSpline::fit(&pts, FitMethod::Smooth(gcv_cfg)).expect("fit");
        if sp.lambda_source() == LambdaSource::PriorKept && !c.shorten_by_noise {
            // Keeping the prior is the plain fit, not shortened by the noise.
            let plain = ClothoidSpline::fit(&pts, FitMethod::Smooth(c)).expect("fit");
            assert_eq!(sp.length(), plain.length());
            assert_eq!(sp.lambda(), c.lambda);
            prior_kept_checked.push(rate);
        }
        let gcv = curvature_rmse(&pts, &k, FitMethod::Smooth(gcv_cfg));
        eprintln!(
            "GCV: lambda x{:.1} ({:?}), rmse {gcv:.5}, iterations {}",
            sp.lambda() / c.lambda,
            sp.lambda_source(),
            sp.iterations()
        );
        gcv_rows.push((gcv, best, sp.lambda_source(), chosen));
        eprintln!(
            "rate {rate} sigma {sigma}: sigma fit {:.3}, chosen {got:.5}, grid {grid:.5?}",
            c.sigma
        );
        rows.push((rate, sigma, got, best, grid));
    }
    let best_at: Vec<usize> = rows
        .iter()
        .map(|r| {
            (0..r.4.len())
                .min_by(|&a, &b| r.4[a].total_cmp(&r.4[b]))
                .unwrap_or(0)
        })
        .collect();
    let chosen_at = 3; // the factor 1.0
    assert!(
        best_at.iter().all(|&i| i >= chosen_at),
        "the chosen smoothing over-smooths: best grid points {best_at:?} of {rows:?}"
    );
    // The 0.5 m 1 Hz case (0) and the 10 Hz case (2): inside the grid and
    // within one step of each other.
    let last = rows[0].4.len() - 1;
    assert!(
        best_at[0] < last && best_at[2] < last && best_at[0].abs_diff(best_at[2]) <= 1,
        "best grid points {best_at:?} of {rows:?}"
    );
    for (_, _, got, best, _) in &rows {
        assert!(got.is_finite() && best.is_finite());
    }
    // Cross-validation (`clothoid::gcv`), asked for on every case: at 1 Hz
    // (white errors) its curvature error is within 15 % of the prior
    // grid's best (the grid's steps change the error by 5-40 % near its
    // best, so this is within about one step; with 3 m of noise the
    // noise-shortened curve beats the whole grid: measured 0.0037 against
    // 0.0063 1/m); the 10 Hz fixes' correlated errors make the criterion
    // fall to the least smoothing, so the prior is kept, and the pipeline
    // does not ask for it there at all.
    for (g, best, source, _) in &gcv_rows[..2] {
        assert_eq!(*source, LambdaSource::CrossValidation);
        assert!(*g <= 1.15 * best, "GCV {g} against the grid's best {best}");
    }
    assert_eq!(gcv_rows[2].2, LambdaSource::PriorKept);
    // The kept prior's plain-fit check above ran, on the 10 Hz case.
    assert_eq!(prior_kept_checked, [10.0], "PriorKept branch not reached");
    let FitMethod::Smooth(ten_hz) = gcv_rows[2].3 else {
        panic!("not a smoothing fit")
    };
    assert!(!ten_hz.lambda_from_fixes);
    for row in &gcv_rows[..2] {
        let FitMethod::Smooth(one_hz) = row.3 else {
            panic!("not a smoothing fit")
        };
        assert!(one_hz.lambda_from_fixes);
    }
}

/// With the receiver's Doppler course the position fit only sets the
/// stations, and cross-validation's smoothing (chosen for the curvature)
/// made those receivers worse on tune: `fit_for_fixes` turns it and the
/// noise shortening off there, and leaves the config's choice for 1 Hz
/// fixes of positions only.
#[test]
fn cross_validation_is_for_positions_only() {
    let road = road();
    let n = 300;
    let t: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let (ex, ey) = (normals(n, 3), normals(n, 4));
    let pts: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let (p, _) = at(&road, 10.0 * t[i]);
            [p[0] + ex[i], p[1] + ey[i]]
        })
        .collect();
    let asked = SmoothConfig {
        lambda_from_fixes: true,
        shorten_by_noise: true,
        ..SmoothConfig::default()
    };
    let settings =
        |with_courses| match fit_for_fixes(FitMethod::Smooth(asked), &pts, &t, with_courses) {
            FitMethod::Smooth(c) => (c.lambda_from_fixes, c.shorten_by_noise),
            other => panic!("not a smoothing fit: {other:?}"),
        };
    assert_eq!(settings(false), (true, true));
    assert_eq!(settings(true), (false, false));
    // The gate holds with a stated sigma too (it once sat inside the
    // `sigma_from_fixes` arm), and at 10 Hz.
    let stated = SmoothConfig {
        sigma_from_fixes: false,
        ..asked
    };
    let gated = |t: &[f64], with_courses| match fit_for_fixes(
        FitMethod::Smooth(stated),
        &pts,
        t,
        with_courses,
    ) {
        FitMethod::Smooth(c) => (c.lambda_from_fixes, c.shorten_by_noise),
        other => panic!("not a smoothing fit: {other:?}"),
    };
    assert_eq!(gated(&t, false), (true, true));
    assert_eq!(gated(&t, true), (false, false));
    let dense: Vec<f64> = (0..n).map(|i| 0.1 * i as f64).collect();
    assert_eq!(gated(&dense, false), (false, false));
}

/// The cross-validated fit is a minimum at the `lambda` it reports: each
/// refit of the search, warm-started from the last fit, moves the curve to
/// the new `lambda`'s minimum. (The Huber rounds of `clothoid::edge_penalty`
/// needed a small first Levenberg–Marquardt damping for that: with the
/// cold start's, the stiff continuity rows held the curvatures still and
/// the first step passed the stopping test. The search refits with the
/// cold damping; this checks it is not caught the same way.)
///
/// 1 Hz fixes 10 m apart with 3 m of white noise, where the search takes
/// `lambda` far from the prior (above); one `lambda` for the whole ride
/// (`speed_exponent` 0), so the cost `Σ d_i² / σ² + λ Σ_j κ'_j² h` can be
/// read from the fit (the continuity rows' share is of order `σ² / W²`
/// per gap, nil). At the reported `lambda`, the search's fit must cost no
/// more than the cold direct fit at that `lambda` (to 1e-3 of it: the
/// stopping test stops a fit within 1e-5 a step of its cost, and the
/// curve creeps along itself for many steps), while the prior's fit, the
/// search's start, costs more than that by a tenth (measured 332.8
/// against 296.4; the search's 295.5).
#[test]
fn the_cross_validated_fit_is_a_minimum_at_its_lambda() {
    let road = road();
    let n = 300;
    let (ex, ey) = (normals(n, 11), normals(n, 12));
    let sigma = 3.0;
    let pts: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let (p, _) = at(&road, 10.0 * i as f64);
            [p[0] + sigma * ex[i], p[1] + sigma * ey[i]]
        })
        .collect();
    let base = SmoothConfig {
        sigma,
        sigma_from_fixes: false,
        shorten_by_noise: true,
        speed_exponent: 0.0,
        ..SmoothConfig::default()
    };
    let fit = |c: SmoothConfig| ClothoidSpline::fit(&pts, FitMethod::Smooth(c)).expect("fit");
    let gcv = fit(SmoothConfig {
        lambda_from_fixes: true,
        ..base
    });
    assert_eq!(gcv.lambda_source(), LambdaSource::CrossValidation);
    let lambda = gcv.lambda();
    // A search that went somewhere: more than an octave from the prior.
    assert!((lambda / base.lambda).log2().abs() > 1.0, "{lambda}");
    let direct = fit(SmoothConfig { lambda, ..base });
    let prior = fit(base);
    assert!((gcv.length() - direct.length()).abs() < 1e-9 * direct.length());
    let cost = |a: &ClothoidSpline| {
        let data: f64 = a.fix_offsets().iter().map(|o| (o / sigma).powi(2)).sum();
        let pen: f64 = a
            .segments()
            .iter()
            .map(|c| c.dkappa.powi(2) * c.length)
            .sum();
        data + lambda * pen
    };
    let (c_gcv, c_direct, c_prior) = (cost(&gcv), cost(&direct), cost(&prior));
    eprintln!(
        "lambda x{:.1}: cost search {c_gcv:.3}, direct {c_direct:.3}, prior {c_prior:.3}",
        lambda / base.lambda
    );
    assert!(c_gcv <= c_direct * (1.0 + 1e-3), "{c_gcv} vs {c_direct}");
    assert!(c_prior > 1.1 * c_direct, "{c_prior} vs {c_direct}");
}
