//! A receiver's own position smoothing, read from its fixes and undone.
//!
//! Bike computers smooth their positions before they log them. Modelled
//! as the alpha-beta tracker of a 1 Hz receiver, per axis, at the fix
//! interval `T`:
//!
//! ```text
//! x_p = x_{k-1} + u_{k-1} T,   x_k = x_p + alpha (z_k - x_p),
//! u_k = u_{k-1} + (beta / T) (z_k - x_p),   beta = alpha^2 / (2 - alpha)
//! ```
//!
//! with `z` the raw fix and `x` the logged one. Its transfer function,
//! `H(q) = (alpha q^2 + (beta - alpha) q) / (q^2 + (alpha + beta - 2) q +
//! 1 - alpha)`, has unit gain and no lag at zero frequency, but a turn is
//! not at zero frequency: with `c = (1 - alpha) / beta` its low-frequency
//! expansion `H = 1 + c (omega T)^2 + ..` moves a turn of yaw rate omega
//! outwards by `c (omega T)^2` of its radius, and `c` is 3 at alpha 0.5 and
//! 13 at 0.3. At 10 m/s in a 30 m turn (omega = 0.33 rad/s) the fitted path
//! then reads a lateral acceleration a third to 1.5 times too large, and
//! the turn late (the filter's phase). The position fit cannot know that:
//! the smoothed fixes look like a quiet receiver's.
//!
//! **Undoing it.** For a known `alpha` the tracker is inverted exactly,
//! fix by fix:
//!
//! ```text
//! z_k = x_p + (x_k - x_p) / alpha,
//! u_k = (1 - beta/alpha) u_{k-1} + (beta/alpha) (x_k - x_{k-1}) / T,
//! ```
//!
//! whose velocity recursion is stable (`beta / alpha = alpha / (2 -
//! alpha)` lies in (0, 1)), so a wrong start of `u` fades in a few fixes.
//!
//! **Reading alpha.** `z = H_alpha^{-1} x` is linear and lower triangular
//! with `1 / alpha` on its diagonal (after the first fix), so the
//! likelihood of the logged fixes is
//!
//! ```text
//! log p(x | alpha) = log p_z(H_alpha^{-1} x) - (n - 1) log alpha.
//! ```
//!
//! `p_z` is the raw fixes' Gaussian likelihood under a state-space model:
//! the path's acceleration a random walk (white jerk of spectral density
//! `q`), a slow receiver error as a random walk in position (density
//! `g`), and white noise `sigma^2` on each fix; its exact likelihood comes
//! from a Kalman filter's innovations, with `sigma^2` profiled out and `q /
//! sigma^2`, `g / sigma^2` on grids. `alpha` is the grid point (0.2 to 1
//! in steps of 0.05) that maximises the sum over both axes. The Jacobian is
//! what keeps this from choosing a small `alpha` to make the fixes look
//! noisy: dividing by `alpha` inflates the raw fixes, which the term pays
//! back exactly.
//!
//! A receiver that does not smooth should give `alpha` near 1; the
//! inversion is used only when the likelihood ratio against `alpha = 1`
//! clears [`MIN_LOG_LIKELIHOOD_GAIN`], and only for fixes about a second
//! apart (the model's `T` and the rate of the bike computers it
//! describes).
//!
//! **Opt-in, and why** (`SmoothConfig::undo_receiver_smoothing`, off by
//! default). Measured on tune (`cargo run --release -p leanest-eval
//! --example gps_decompose -- --quick`, seeds 1000-1019, the 1 Hz bicycle
//! draws, loaded machine): the prize is real, since the pipeline on the
//! same draws re-ridden with the smoothing off takes the bike computers'
//! positions-only OCP median / p95 from 8.16 / 10.70 to 5.72 / 6.94 deg,
//! and the inversion as built takes it to 6.93 / 8.65. But the read
//! alpha is wrong: 0.65-0.85 on bike computers drawn at 0.35-0.70, and
//! 0.3-0.6 (gain 5-37) on phones, which do not smooth. Inverting a phone's
//! fixes then multiplies their noise, and the phones' positions-only
//! median goes 5.04 -> 9.89 deg. The white-jerk path with a random-walk
//! drift is too plain a model of a simulated ride's fixes (the antenna's
//! swing with the lean and the pedalling are not in it); a better noise
//! model, or a bike computer's own report of its filter, is what is
//! missing. The exact inversion ([`invert`]) stands on its own.

/// The alphas tried, lowest first.
const ALPHA_GRID: std::ops::RangeInclusive<u32> = 4..=20;
/// Grid step of alpha.
const ALPHA_STEP: f64 = 0.05;

/// The least gain in log likelihood over `alpha = 1` (both axes summed)
/// for which the fixes are taken as smoothed: a likelihood ratio of
/// `e^10`, far beyond what a one-parameter grid picks up by chance
/// (chi-squared with one degree of freedom: `2 * 10` = 20 has p < 1e-5).
pub const MIN_LOG_LIKELIHOOD_GAIN: f64 = 10.0;

/// What the fixes say about their receiver's smoothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothingEstimate {
    /// The most likely alpha (1: no smoothing).
    pub alpha: f64,
    /// Its log likelihood less that of `alpha = 1`, both axes.
    pub gain: f64,
}

impl SmoothingEstimate {
    /// Whether the fixes are to be unsmoothed ([`MIN_LOG_LIKELIHOOD_GAIN`]).
    pub fn is_smoothed(&self) -> bool {
        self.alpha < 1.0 && self.gain >= MIN_LOG_LIKELIHOOD_GAIN
    }
}

/// The raw fixes of an alpha-beta tracker's output `x` (one axis) at
/// times `t` (module docs), started at the first fix with the velocity of
/// the first interval.
///
/// A fix whose time does not advance on the previous one (`dt <= 0`: a
/// repeated stamp, the receiver logging its state twice) is not a step of
/// the tracker: it is passed through as its own raw fix and the tracker's
/// state is not moved (the repair [`estimate`] makes too, so both see the
/// same steps). Times are to be finite; a NaN time gives NaN from there.
pub fn invert(x: &[f64], t: &[f64], alpha: f64) -> Vec<f64> {
    let n = x.len().min(t.len());
    let mut z = Vec::with_capacity(n);
    if n == 0 {
        return z;
    }
    z.push(x[0]);
    let beta = alpha * alpha / (2.0 - alpha);
    let mut u = if n > 1 && t[1] > t[0] {
        (x[1] - x[0]) / (t[1] - t[0])
    } else {
        0.0
    };
    // The last fix that stepped: a skipped one moves nothing, so the next
    // step predicts from this one's value over the time since it.
    let mut last = 0;
    for k in 1..n {
        let dt = t[k] - t[last];
        if dt <= 0.0 {
            // A repeated stamp: the tracker did not step (`r / dt` would
            // be infinite), so neither does its inverse.
            z.push(x[k]);
            continue;
        }
        let xp = x[last] + u * dt;
        let r = (x[k] - xp) / alpha;
        z.push(xp + r);
        u += beta * r / dt;
        last = k;
    }
    z
}

/// [`invert`] on both axes of local-plane points.
pub fn invert_points(points: &[[f64; 2]], t: &[f64], alpha: f64) -> Vec<[f64; 2]> {
    let axis = |j: usize| -> Vec<f64> {
        invert(&points.iter().map(|p| p[j]).collect::<Vec<_>>(), t, alpha)
    };
    let (a, b) = (axis(0), axis(1));
    a.into_iter().zip(b).map(|(x, y)| [x, y]).collect()
}

/// Path states: position and its first `D - 1` derivatives, the last
/// driven by white noise (`D = 3`: white jerk). A smoother path (`D = 4`,
/// white snap) was tried on tune and read the phones, which do not
/// smooth, as smoothed even more (alpha 0.25-0.35 instead of 0.3-0.6).
const D: usize = 3;
/// All states: the path's and the slow drift.
const N: usize = D + 1;

/// The Kalman filter's gains and innovation variances for the model of
/// the module docs with ratios `rq`, `rg` at times `t`. They do not
/// depend on the fixes, so one run serves every alpha and both axes.
/// State: the path's `D` derivatives and the drift `g`; measurement
/// `p + g` plus unit white noise.
struct Gains {
    /// Per fix from the second: the gain `P h / s` and `s`; `None` where
    /// the time does not advance (not a step: [`invert`]), so that fix
    /// neither moves nor updates the state.
    k: Vec<Option<([f64; N], f64)>>,
}

fn factorial(n: usize) -> f64 {
    (1..=n).map(|x| x as f64).product()
}

impl Gains {
    fn new(t: &[f64], rq: f64, rg: f64) -> Gains {
        let big = 1e8;
        let mut p = [[0.0; N]; N];
        // The drift's start is the path's: both are in the first fix.
        p[0][0] = 1.0;
        for (i, row) in p.iter_mut().enumerate().take(D).skip(1) {
            row[i] = big;
        }
        let mut k = Vec::with_capacity(t.len());
        // Steps run from the last fix that stepped (as in [`invert`]).
        let mut last = t.first().copied().unwrap_or(0.0);
        for &tj in t.iter().skip(1) {
            let step = tj - last;
            if step.is_nan() || step <= 0.0 {
                k.push(None);
                continue;
            }
            last = tj;
            let dt = step.max(1e-3);
            let f = transition(dt);
            let mut fp = [[0.0; N]; N];
            for i in 0..N {
                for j in 0..N {
                    fp[i][j] = (0..N).map(|m| f[i][m] * p[m][j]).sum();
                }
            }
            let mut pn = [[0.0; N]; N];
            for i in 0..N {
                for j in 0..N {
                    pn[i][j] = (0..N).map(|m| fp[i][m] * f[j][m]).sum();
                }
            }
            // The (D-1)-fold integral of white noise of density rq:
            // Q_ij = rq dt^(2n+1-i-j) / ((n-i)! (n-j)! (2n+1-i-j)), n = D - 1.
            let n = D - 1;
            for (i, row) in pn.iter_mut().enumerate().take(D) {
                for (j, x) in row.iter_mut().enumerate().take(D) {
                    let e = 2 * n + 1 - i - j;
                    *x += rq * dt.powi(e as i32) / (factorial(n - i) * factorial(n - j) * e as f64);
                }
            }
            pn[D][D] += rg * dt;
            let ph: [f64; N] = std::array::from_fn(|i| pn[i][0] + pn[i][D]);
            let s = ph[0] + ph[D] + 1.0;
            for i in 0..N {
                for j in 0..N {
                    p[i][j] = pn[i][j] - ph[i] * ph[j] / s;
                }
            }
            k.push(Some((ph.map(|x| x / s), s)));
        }
        Gains { k }
    }

    /// `(sum of nu^2 / s, sum of log s, terms)` of the raw fixes `z` at
    /// times `t`, from fix `D` on (the first ones fill the diffuse start),
    /// so that both axes can share one profiled `sigma^2`.
    fn innovations(&self, z: &[f64], t: &[f64]) -> (f64, f64, usize) {
        let mut x = [0.0; N];
        x[0] = z[0];
        let (mut ssq, mut logf, mut terms) = (0.0, 0.0, 0usize);
        let mut last = 0;
        for (k, step) in self.k.iter().enumerate() {
            let Some((gain, s)) = step else {
                continue;
            };
            let j = k + 1;
            let dt = (t[j] - t[last]).max(1e-3);
            last = j;
            let f = transition(dt);
            let xn: [f64; N] = std::array::from_fn(|i| (0..N).map(|m| f[i][m] * x[m]).sum());
            let nu = z[j] - xn[0] - xn[D];
            if j >= D {
                ssq += nu * nu / s;
                logf += s.ln();
                terms += 1;
            }
            x = std::array::from_fn(|i| xn[i] + gain[i] * nu);
        }
        (ssq, logf, terms)
    }
}

/// The state transition over `dt`: the path's Taylor series, a still drift.
fn transition(dt: f64) -> [[f64; N]; N] {
    let mut f = [[0.0; N]; N];
    for (i, row) in f.iter_mut().enumerate().take(D) {
        for (j, x) in row.iter_mut().enumerate().take(D).skip(i) {
            *x = dt.powi((j - i) as i32) / factorial(j - i);
        }
    }
    f[D][D] = 1.0;
    f
}

/// Ratios `q / sigma^2` (the jerk's spectral density over the white
/// variance, 1/s^5) tried; log spaced.
const JERK_RATIOS: [f64; 8] = [0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0];
/// Ratios `g / sigma^2` of the slow error's position random walk tried, 1/s.
const DRIFT_RATIOS: [f64; 4] = [0.0, 0.1, 0.3, 1.0];

/// The receiver smoothing the fixes `points` (local plane, m) at times `t`
/// show (module docs); `None` for fewer than 30 fixes or a time that is
/// not finite. A repeated time stamp is not a step ([`invert`]).
pub fn estimate(points: &[[f64; 2]], t: &[f64]) -> Option<SmoothingEstimate> {
    let n = points.len().min(t.len());
    if n < 30 || t[..n].iter().any(|x| !x.is_finite()) {
        return None;
    }
    let axes = [
        points[..n].iter().map(|p| p[0]).collect::<Vec<_>>(),
        points[..n].iter().map(|p| p[1]).collect::<Vec<_>>(),
    ];
    let t = &t[..n];
    let alphas: Vec<f64> = ALPHA_GRID.map(|i| f64::from(i) * ALPHA_STEP).collect();
    let raw: Vec<[Vec<f64>; 2]> = alphas
        .iter()
        .map(|&a| [invert(&axes[0], t, a), invert(&axes[1], t, a)])
        .collect();
    // Per alpha the best profiled log likelihood over the noise grids.
    let mut ll = vec![f64::NEG_INFINITY; alphas.len()];
    for &rq in &JERK_RATIOS {
        for &rg in &DRIFT_RATIOS {
            let gains = Gains::new(t, rq, rg);
            for (i, z) in raw.iter().enumerate() {
                let (a, b, m1) = gains.innovations(&z[0], t);
                let (c, d, m2) = gains.innovations(&z[1], t);
                let m = (m1 + m2) as f64;
                if m == 0.0 || a + c <= 0.0 {
                    continue;
                }
                // sigma^2 profiled out; the Jacobian of z = H^-1 x over
                // the same terms.
                let l = -0.5 * m * ((a + c) / m).ln() - 0.5 * (b + d) - m * alphas[i].ln();
                ll[i] = ll[i].max(l);
            }
        }
    }
    let at_one = ll[ll.len() - 1];
    if !at_one.is_finite() {
        // No alpha was scored (every step skipped or degenerate).
        return None;
    }
    let (i_best, best) =
        ll.iter().enumerate().fold(
            (ll.len() - 1, at_one),
            |acc, (i, &l)| if l > acc.1 { (i, l) } else { acc },
        );
    let best = (best, alphas[i_best]);
    Some(SmoothingEstimate {
        alpha: best.1,
        gain: best.0 - at_one,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tracker of the module docs (the simulator's), started at rest.
    fn track(z: &[f64], t: &[f64], alpha: f64) -> Vec<f64> {
        let beta = alpha * alpha / (2.0 - alpha);
        let (mut x, mut u) = (z[0], 0.0);
        let mut out = vec![x];
        for k in 1..z.len() {
            let dt = t[k] - t[k - 1];
            let xp = x + u * dt;
            let r = z[k] - xp;
            x = xp + alpha * r;
            u += beta * r / dt;
            out.push(x);
        }
        out
    }

    /// The inversion of a tracker's output recovers its input, once the
    /// wrong start of the velocity (the input's own first difference,
    /// not the tracker's rest) has faded by `(1 - beta/alpha)^k`.
    #[test]
    fn inversion_recovers_the_raw_fixes() {
        let t: Vec<f64> = (0..200).map(f64::from).collect();
        let z: Vec<f64> = t
            .iter()
            .map(|&s| 10.0 * s + 30.0 * (0.2 * s).sin())
            .collect();
        for alpha in [0.3, 0.5, 0.7] {
            let back = invert(&track(&z, &t, alpha), &t, alpha);
            let fade = 1.0 - alpha / (2.0 - alpha);
            for k in 60..200 {
                // The velocity's start error (under 20 m/s: the tracker
                // starts at rest, the input moves at up to 16 m/s) faded
                // over k - 1 fixes, reaching z through x_p's `1 - 1/alpha`.
                let tol = 20.0 / alpha * fade.powi(k as i32 - 1) + 1e-9;
                assert!(
                    (back[k] - z[k]).abs() < tol,
                    "{alpha} {k}: {} {}",
                    back[k],
                    z[k]
                );
            }
        }
    }

    fn normals(seed: u64, n: usize) -> Vec<f64> {
        // A small LCG + Box-Muller: deterministic, good enough for a test.
        let mut s = seed;
        let mut u = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| (-2.0 * u().ln()).sqrt() * (std::f64::consts::TAU * u()).cos())
            .collect()
    }

    /// A winding road at 10 m/s, fixes at 1 Hz with 0.6 m of white noise
    /// and a slow error: smoothed at alpha 0.4 the estimate finds it (to a
    /// grid step) and asks for the inversion; unsmoothed it does not.
    #[test]
    fn the_smoothing_is_read_from_the_fixes() {
        let n = 900;
        let t: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let (wn, we) = (normals(1, n), normals(2, n));
        let (gn, ge) = (normals(3, n), normals(4, n));
        let (mut dn, mut de) = (0.0, 0.0);
        let mut heading = 0.0f64;
        let (mut pn, mut pe) = (0.0, 0.0);
        let mut raw = Vec::with_capacity(n);
        for k in 0..n {
            // Curvature alternating over 40 s, up to 1/40 m.
            let kappa = (std::f64::consts::TAU * k as f64 / 40.0).sin() / 40.0;
            heading += 10.0 * kappa;
            pn += 10.0 * heading.cos();
            pe += 10.0 * heading.sin();
            dn = 0.98 * dn + 0.6 * gn[k];
            de = 0.98 * de + 0.6 * ge[k];
            raw.push([pn + dn + 0.6 * wn[k], pe + de + 0.6 * we[k]]);
        }
        let plain = estimate(&raw, &t).unwrap();
        assert!(!plain.is_smoothed(), "{plain:?}");
        let xs = track(&raw.iter().map(|p| p[0]).collect::<Vec<_>>(), &t, 0.4);
        let ys = track(&raw.iter().map(|p| p[1]).collect::<Vec<_>>(), &t, 0.4);
        let smoothed: Vec<[f64; 2]> = xs.into_iter().zip(ys).map(|(a, b)| [a, b]).collect();
        let e = estimate(&smoothed, &t).unwrap();
        assert!(e.is_smoothed(), "{e:?}");
        assert!((e.alpha - 0.4).abs() <= 0.05 + 1e-9, "{e:?}");

        // Repeated stamps (dt = 0, the receiver logging a fix twice) are
        // not steps: the same estimate exactly, and the inversion the
        // same fixes with the repeats passed through, no NaN.
        let mut t2 = Vec::new();
        let mut dup = Vec::new();
        for (k, p) in smoothed.iter().enumerate() {
            t2.push(t[k]);
            dup.push(*p);
            if k % 97 == 50 {
                t2.push(t[k]);
                dup.push(*p);
            }
        }
        assert!(dup.len() > smoothed.len());
        assert_eq!(estimate(&dup, &t2), Some(e));
        let back = invert_points(&smoothed, &t, e.alpha);
        let back2 = invert_points(&dup, &t2, e.alpha);
        let mut j = 0;
        for (k, b) in back.iter().enumerate() {
            assert_eq!(back2[j], *b, "fix {k}");
            j += if k % 97 == 50 { 2 } else { 1 };
            if k % 97 == 50 {
                assert_eq!(back2[j - 1], smoothed[k], "repeat of fix {k}");
            }
        }
        // A repeated stamp with a moved position, and a time going back:
        // finite throughout, and a NaN time is refused.
        let mut odd = smoothed.clone();
        let mut t3 = t.clone();
        t3[100] = t3[99];
        odd[100][0] += 5.0;
        t3[200] = t3[199] - 0.5;
        let e3 = estimate(&odd, &t3).unwrap();
        assert!(e3.alpha.is_finite() && e3.gain.is_finite(), "{e3:?}");
        assert!(invert_points(&odd, &t3, e3.alpha)
            .iter()
            .all(|p| p[0].is_finite() && p[1].is_finite()));
        t3[300] = f64::NAN;
        assert_eq!(estimate(&odd, &t3), None);
    }
}
