//! How far the rider's lean runs ahead of the path, from the IMU of a
//! ride: the lag of the balance lean the IMU's yaw rate implies behind the
//! IMU's roll.
//!
//! A rider leans before the path bends (countersteering tips the machine
//! first). The balance of the path, `phi_bal = atan(v r / g)` with `r` the
//! world yaw rate (the path's heading rate) and `v` the speed, is what both
//! GPS methods compute from the curvature (`v r = v^2 k`). If the rider's
//! lean is that balance `tau` seconds ahead, `phi(t) = phi_bal(t + tau)`,
//! then
//!
//! ```text
//! tau = argmin_tau  sum_k ( phi_bal(t_k) - phi_imu(t_k - tau) )^2
//! ```
//!
//! over the IMU samples, searched on a grid of `step` over
//! `[-max_lead, max_lead]` and refined by a parabola through the best point
//! and its neighbours. Both series come from the IMU at its own rate, so
//! the 1 Hz fixes' smeared curvature does not blur the lag (comparing the
//! GPS steady roll instead gave leads from 0.00 to 0.07 s on rides whose
//! rider leads by 0.15 s). GPS alone cannot observe `tau`; measured once
//! from a ride with an IMU, it is passed to GPS-only rides of the same
//! rider (`estimate gps --lean-lead`).
//!
//! **Smoothing.** A body does not snap from one lean to the next either:
//! the lean may be the balance smoothed by a Gaussian of `sigma` s,
//! `phi(t) = (N_sigma * phi_bal)(t + tau)`. Each `sigma` on a grid of
//! `smoothing_step` up to `max_smoothing` smooths the balance series with
//! it (the samples within 3 `sigma`) and searches its own `tau`; the
//! `sigma` with the least mismatch, refined by a parabola, is the rider's
//! (`leanest_track::ocp::rider`), and the lead is searched again at it.
//! It is a noisy estimate: white noise in the yaw rate rewards smoothing,
//! and the IMU roll's own estimator pulls either way. A best smoothing at
//! the grid's top is reported, flagged
//! (`smoothing_at_limit`): the rider may smooth more.
//!
//! A gyro's low-pass filter delays the IMU roll and the yaw rate alike, so
//! its delay cancels. The IMU roll's slow part is itself built from
//! `v w_z / g` by the speed-based and blended estimators, which pulls the
//! measured lead towards zero; the lead lives in the fast part, which
//! comes from the integrated roll rate. On a slope the body's yaw rate is
//! not the path's heading rate (their difference, `asin(tan(phi)
//! tan(sigma))`, moves with the roll rate), which shortens the measured
//! lead on a descent.

use super::series::parabola_vertex;
use leanest_core::series::interp_within;

/// Grid of the lead search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeanLeadConfig {
    /// Largest lead searched (both signs), s.
    pub max_lead: f64,
    /// Grid step, s.
    pub step: f64,
    /// Fewest samples with both series finite for a result.
    pub min_samples: usize,
    /// Most samples scored (evenly thinned beyond it, to bound the cost).
    pub max_samples: usize,
    /// Largest smoothing searched, s (0: the lead alone).
    pub max_smoothing: f64,
    /// Grid step of the smoothing, s.
    pub smoothing_step: f64,
}

impl Default for LeanLeadConfig {
    /// +-0.6 s in 5 ms steps (a lean 0.6 s ahead at 12 m/s is 7 m ahead),
    /// at least 100 samples, at most 20 000; smoothing up to 0.3 s in
    /// 0.02 s steps.
    fn default() -> Self {
        LeanLeadConfig {
            max_lead: 0.6,
            step: 0.005,
            min_samples: 100,
            max_samples: 20_000,
            max_smoothing: 0.3,
            smoothing_step: 0.02,
        }
    }
}

/// A measured lean lead.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LeanLead {
    /// The lead, s (positive: the lean runs ahead of the balance), with
    /// the smoothing.
    pub lead_s: f64,
    /// The smoothing, s (the Gaussian's standard deviation; 0 when none
    /// helps).
    pub smoothing_s: f64,
    /// The best smoothing is the grid's top (`max_smoothing`, to a step):
    /// the rider may smooth more than was searched.
    pub smoothing_at_limit: bool,
    /// RMS of balance minus IMU roll with no lead, deg.
    pub rmse_no_lead_deg: f64,
    /// The same with the best lead and no smoothing, deg.
    pub rmse_led_deg: f64,
    /// The same with the lead and the smoothing, deg.
    pub rmse_smoothed_deg: f64,
    /// Samples scored.
    pub samples: usize,
}

/// The lead of the IMU roll `(imu_t, imu_roll)` (NaN where not valid) over
/// the balance lean `balance` at times `t` (same clock). `None` with too
/// few samples or when the best lead is at the search's edge (no minimum
/// inside it: the two series do not describe the same corners).
pub fn estimate_lean_lead(
    t: &[f64],
    balance: &[f64],
    imu_t: &[f64],
    imu_roll: &[f64],
    cfg: &LeanLeadConfig,
) -> Option<LeanLead> {
    let smoothing_ok = cfg.max_smoothing == 0.0
        || (cfg.max_smoothing > 0.0 && cfg.smoothing_step > 0.0 && cfg.max_smoothing.is_finite());
    if !(cfg.step > 0.0 && cfg.max_lead > cfg.step && smoothing_ok) {
        return None;
    }
    // Samples whose IMU roll is finite over the whole span of leads
    // searched (no NaN between the IMU samples bracketing it), and whose
    // balance is finite over the widest smoothing's reach, so every
    // candidate is scored on the same samples.
    let m = imu_t.len().min(imu_roll.len());
    let bad_imu = nan_prefix(&imu_roll[..m]);
    let finite_over = |lo: f64, hi: f64| {
        if m == 0 || !(lo >= imu_t[0] && hi <= imu_t[m - 1]) {
            return false;
        }
        let a = imu_t[..m].partition_point(|&x| x < lo).saturating_sub(1);
        let b = imu_t[..m].partition_point(|&x| x <= hi).min(m - 1);
        bad_imu[b + 1] == bad_imu[a]
    };
    let steps = if cfg.max_smoothing > 0.0 {
        (cfg.max_smoothing / cfg.smoothing_step + 1e-9).floor()
    } else {
        0.0
    };
    if steps > MAX_SMOOTHING_STEPS {
        return None;
    }
    let steps = steps as usize;
    let nb = t.len().min(balance.len());
    let (t, balance) = (&t[..nb], &balance[..nb]);
    let bad_balance = nan_prefix(balance);
    // The widest smoothing's window, as `smoothed` computes it.
    let reach = 3.0 * (steps as f64 * cfg.smoothing_step);
    let all: Vec<usize> = (0..nb)
        .filter(|&i| {
            let (a, b) = window(t, t[i], reach);
            bad_balance[b] == bad_balance[a]
                && finite_over(t[i] - cfg.max_lead, t[i] + cfg.max_lead)
        })
        .collect();
    let stride = all.len().div_ceil(cfg.max_samples.max(1)).max(1);
    let fixes: Vec<usize> = all.into_iter().step_by(stride).collect();
    if fixes.len() < cfg.min_samples.max(3) {
        return None;
    }
    let k = (cfg.max_lead / cfg.step).floor() as i64;
    // The lead for a smoothing `sigma`, searched from the grid index
    // `start` with a window of `half`: its grid index, the least mismatch
    // and the lead refined by the parabola.
    // The balance at every scored sample, smoothed over `sigma`, and its
    // mismatch with the IMU roll `tau` earlier.
    let smoothed_at = |sigma: f64| -> Vec<f64> {
        fixes
            .iter()
            .map(|&i| smoothed(t, balance, i, sigma))
            .collect()
    };
    let mismatch = |b: &[f64], tau: f64| -> f64 {
        fixes
            .iter()
            .zip(b)
            .map(|(&i, &bi)| {
                let r = interp_within(imu_t, imu_roll, t[i] - tau).unwrap_or(f64::NAN);
                (bi - r).powi(2)
            })
            .sum()
    };
    let lead_for = |sigma: f64, start: i64, half: i64| -> Option<(i64, f64, f64)> {
        let b = smoothed_at(sigma);
        grid_min(|j| mismatch(&b, j as f64 * cfg.step), -k, k, start, half)
            .map(|(j, best, shift)| (j, best, (j as f64 + shift) * cfg.step))
    };
    // Per smoothing on the grid: the whole lead grid without smoothing,
    // then a walk from the previous smoothing's lead (a symmetric
    // smoothing barely moves it).
    let mut fits: Vec<Option<(i64, f64, f64)>> = Vec::with_capacity(steps + 1);
    let mut centre = 0i64;
    let n = fixes.len() as f64;
    for js in 0..=steps {
        let half = if js == 0 { 2 * k } else { 10 };
        let fit = lead_for(js as f64 * cfg.smoothing_step, centre, half);
        if let Some((j, ..)) = fit {
            centre = j;
        }
        fits.push(fit);
        if js == 0 && fit.is_none() {
            return None;
        }
    }
    let (js, &(j_best, best, _)) = fits
        .iter()
        .enumerate()
        .filter_map(|(js, f)| f.as_ref().map(|f| (js, f)))
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))?;
    let at = |j: usize| fits.get(j).copied().flatten().map(|f| f.1);
    let shift = match (js.checked_sub(1).and_then(at), at(js + 1)) {
        (Some(lo), Some(hi)) => parabola_vertex(lo, best, hi),
        _ => 0.0,
    };
    let smoothing = ((js as f64 + shift) * cfg.smoothing_step).clamp(0.0, cfg.max_smoothing);
    // The lead again at the refined smoothing, so the two reported belong
    // together.
    let (_, _, lead) = if smoothing > 0.0 {
        lead_for(smoothing, j_best, 10).or(fits[js])?
    } else {
        fits[0]?
    };
    let unsmoothed = fits[0]?;
    let raw = smoothed_at(0.0);
    let rmse = |sse: f64| (sse / n).sqrt().to_degrees();
    Some(LeanLead {
        lead_s: lead,
        smoothing_s: smoothing,
        smoothing_at_limit: steps > 0 && js == steps,
        rmse_no_lead_deg: rmse(mismatch(&raw, 0.0)),
        rmse_led_deg: rmse(mismatch(&raw, unsmoothed.2)),
        rmse_smoothed_deg: rmse(mismatch(&smoothed_at(smoothing), lead)),
        samples: fixes.len(),
    })
}

/// Most smoothings searched (`max_smoothing / smoothing_step`): each costs
/// a smoothing of every sample and a lead search.
const MAX_SMOOTHING_STEPS: f64 = 1000.0;

/// Running count of NaN: `out[k]` NaN among `x[..k]`.
fn nan_prefix(x: &[f64]) -> Vec<usize> {
    let mut out = vec![0usize; x.len() + 1];
    for (k, v) in x.iter().enumerate() {
        out[k + 1] = out[k] + usize::from(!v.is_finite());
    }
    out
}

/// The index range `a..b` of the samples of `t` within `reach` of `centre`.
fn window(t: &[f64], centre: f64, reach: f64) -> (usize, usize) {
    (
        t.partition_point(|&x| x < centre - reach),
        t.partition_point(|&x| x <= centre + reach),
    )
}

/// `balance` at sample `i` smoothed by a Gaussian of `sigma` s over the
/// samples within 3 `sigma` (its own value for `sigma` = 0).
fn smoothed(t: &[f64], balance: &[f64], i: usize, sigma: f64) -> f64 {
    if sigma <= 0.0 {
        return balance[i];
    }
    let (a, b) = window(t, t[i], 3.0 * sigma);
    let (mut sum, mut weights) = (0.0, 0.0);
    for k in a..b {
        let w = (-0.5 * ((t[k] - t[i]) / sigma).powi(2)).exp();
        sum += w * balance[k];
        weights += w;
    }
    sum / weights
}

/// The least of `f` over the integers `lo..=hi`, searched from a window
/// of `half` either side of `start` that moves on while the least sits at
/// its edge: its index, value and the parabola's sub-step shift. `None`
/// when the least is at `lo` or `hi` (no minimum inside).
fn grid_min(
    f: impl Fn(i64) -> f64,
    lo: i64,
    hi: i64,
    start: i64,
    half: i64,
) -> Option<(i64, f64, f64)> {
    let mut memo: std::collections::BTreeMap<i64, f64> = std::collections::BTreeMap::new();
    let (mut a, mut b) = ((start - half).max(lo), (start + half).min(hi));
    loop {
        for j in a..=b {
            memo.entry(j).or_insert_with(|| f(j));
        }
        let (&j, &v) = memo
            .range(a..=b)
            .filter(|(_, v)| v.is_finite())
            .min_by(|x, y| x.1.total_cmp(y.1))?;
        if j == lo || j == hi {
            return None;
        }
        if j == a {
            a = (a - half).max(lo);
        } else if j == b {
            b = (b + half).min(hi);
        } else {
            let shift = parabola_vertex(memo[&(j - 1)], v, memo[&(j + 1)]);
            return Some((j, v, shift));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eight corners of alternating sign every 12 s from t = 10 s, each
    /// `shape(t - centre)`.
    fn corners(t: f64, shape: impl Fn(f64) -> f64) -> f64 {
        (0..8)
            .map(|c| {
                let sign = if c % 2 == 0 { 1.0 } else { -1.0 };
                sign * shape(t - (10.0 + 12.0 * c as f64))
            })
            .sum()
    }

    /// Corners as smooth bumps; the IMU roll is the balance 0.17 s ahead,
    /// scored at instants off the IMU's grid: the lead comes back to well
    /// under the search's step, and leading removes the mismatch.
    #[test]
    fn finds_a_known_lead() {
        let bal = |t: f64| corners(t, |x| 0.5 * (-(x / 1.2).powi(2)).exp());
        let imu_t: Vec<f64> = (0..11_000).map(|i| i as f64 * 0.01).collect();
        let imu: Vec<f64> = imu_t.iter().map(|&t| bal(t + 0.17)).collect();
        let t: Vec<f64> = (20..1050).map(|i| i as f64 * 0.1 + 0.037).collect();
        let balance: Vec<f64> = t.iter().map(|&t| bal(t)).collect();
        let l = estimate_lean_lead(&t, &balance, &imu_t, &imu, &LeanLeadConfig::default())
            .expect("a lead");
        assert!((l.lead_s - 0.17).abs() < 1e-3, "{l:?}");
        assert!(l.rmse_led_deg < 0.01 * l.rmse_no_lead_deg, "{l:?}");
        assert_eq!(l.samples, t.len());
        // Thinned to at most 200 samples: the same lead.
        let thin = LeanLeadConfig {
            max_samples: 200,
            ..LeanLeadConfig::default()
        };
        let m = estimate_lean_lead(&t, &balance, &imu_t, &imu, &thin).expect("a lead");
        assert!(m.samples <= 200 && (m.lead_s - 0.17).abs() < 1e-3, "{m:?}");
        // A hole in the IMU roll: every sample within a search span of it
        // (0.6 s each side: 12 of the 0.1 s samples, 13 with the bracketing
        // IMU samples) is left out, and the lead is the same.
        let mut holed = imu.clone();
        holed[5000] = f64::NAN;
        let h = estimate_lean_lead(&t, &balance, &imu_t, &holed, &LeanLeadConfig::default())
            .expect("a lead");
        let gone = l.samples - h.samples;
        assert!((11..=13).contains(&gone), "{gone} samples left out");
        assert!((h.lead_s - 0.17).abs() < 1e-3, "{h:?}");
    }

    /// The IMU roll is the balance smoothed over 0.12 s and 0.17 s ahead:
    /// both come back, and each takes away its part of the mismatch.
    #[test]
    fn finds_a_known_smoothing_with_the_lead() {
        // Corners entered over 0.4 s: sharp enough for a 0.12 s smoothing
        // to show.
        let rise = |x: f64| 0.5 * (1.0 + (x / 0.2).tanh());
        let bal = |t: f64| corners(t, |x| 0.6 * rise(x + 2.0) * rise(2.0 - x));
        let dt = 0.01;
        let fine: Vec<f64> = (-100..11_100).map(|i| i as f64 * dt).collect();
        let sigma = 0.12;
        let smooth = |t: f64| {
            let (mut s, mut w) = (0.0, 0.0);
            for k in -60..=60 {
                let x = k as f64 * 0.005;
                let wk = (-0.5 * (x / sigma).powi(2)).exp();
                s += wk * bal(t + x);
                w += wk;
            }
            s / w
        };
        let imu_t: Vec<f64> = fine.iter().copied().filter(|&t| t >= 0.0).collect();
        let imu: Vec<f64> = imu_t.iter().map(|&t| smooth(t + 0.17)).collect();
        let balance: Vec<f64> = fine.iter().map(|&t| bal(t)).collect();
        let l = estimate_lean_lead(&fine, &balance, &imu_t, &imu, &LeanLeadConfig::default())
            .expect("a lead");
        assert!((l.lead_s - 0.17).abs() < 2e-3, "{l:?}");
        assert!((l.smoothing_s - sigma).abs() < 5e-3, "{l:?}");
        assert!(l.rmse_led_deg < 0.5 * l.rmse_no_lead_deg, "{l:?}");
        assert!(l.rmse_smoothed_deg < 0.1 * l.rmse_led_deg, "{l:?}");
        // Without the smoothing search: the same lead, no smoothing.
        let lead_only = LeanLeadConfig {
            max_smoothing: 0.0,
            ..LeanLeadConfig::default()
        };
        let m = estimate_lean_lead(&fine, &balance, &imu_t, &imu, &lead_only).expect("a lead");
        assert!(
            (m.lead_s - 0.17).abs() < 2e-3 && m.smoothing_s == 0.0,
            "{m:?}"
        );
        assert_eq!(m.rmse_smoothed_deg, m.rmse_led_deg);
        // A hole in the balance: every sample within the widest
        // smoothing's reach of it (3 x 0.3 s each side: 181 samples at
        // 100 Hz) is left out, and both come back the same.
        let mut holed = balance.clone();
        holed[5000] = f64::NAN;
        let h = estimate_lean_lead(&fine, &holed, &imu_t, &imu, &LeanLeadConfig::default())
            .expect("a lead");
        assert_eq!(l.samples - h.samples, 181, "{h:?}");
        assert!((h.lead_s - l.lead_s).abs() < 1e-3, "{h:?}");
        assert!((h.smoothing_s - l.smoothing_s).abs() < 1e-3, "{h:?}");
    }

    /// The walking window finds a minimum far from where it starts, on
    /// either side, to the parabola's sub-step; a minimum at the grid's
    /// edge is refused.
    #[test]
    fn the_walking_search_moves_to_the_minimum() {
        for (target, start) in [(37.3, 0), (-62.6, 5), (0.2, 0)] {
            let f = |j: i64| (j as f64 - target).powi(2);
            let (j, v, shift) = grid_min(f, -100, 100, start, 10).expect("a minimum");
            assert_eq!(j, target.round() as i64, "{target}");
            assert!(
                (j as f64 + shift - target).abs() < 1e-12,
                "{target}: {shift}"
            );
            assert_eq!(v, f(j));
        }
        assert!(grid_min(|j| -(j as f64), -100, 100, 0, 10).is_none());
        assert!(grid_min(|j| j as f64, -100, 100, 90, 10).is_none());
    }

    #[test]
    fn refuses_too_few_fixes_and_edge_minima() {
        let imu_t: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
        let imu: Vec<f64> = imu_t.iter().map(|&t| t.sin()).collect();
        let t = [3.0, 4.0, 5.0];
        let s = [3f64.sin(), 4f64.sin(), 5f64.sin()];
        let cfg = LeanLeadConfig::default();
        assert!(estimate_lean_lead(&t, &s, &imu_t, &imu, &cfg).is_none());
        // A steady ramp: the mismatch falls all the way to the search's edge.
        let t: Vec<f64> = (1..9).map(|i| i as f64).collect();
        let ramp: Vec<f64> = imu_t.clone();
        let s: Vec<f64> = t.iter().map(|&t| t - 5.0).collect();
        let few = LeanLeadConfig {
            min_samples: 3,
            ..cfg
        };
        assert!(estimate_lean_lead(&t, &s, &imu_t, &ramp, &few).is_none());
        let bad = LeanLeadConfig { step: 0.0, ..cfg };
        assert!(estimate_lean_lead(&t, &s, &imu_t, &ramp, &bad).is_none());
        // A smoothing grid too fine to search is refused, not allocated,
        // on a ride whose lead the default grid finds.
        let bumps: Vec<f64> = imu_t
            .iter()
            .map(|&t| (-((t - 5.0) / 1.2).powi(2)).exp())
            .collect();
        let led: Vec<f64> = imu_t
            .iter()
            .map(|&t| (-((t + 0.1 - 5.0) / 1.2).powi(2)).exp())
            .collect();
        let ok = estimate_lean_lead(&imu_t, &bumps, &imu_t, &led, &cfg);
        assert!(ok.is_some_and(|l| (l.lead_s - 0.1).abs() < 1e-3), "{ok:?}");
        let fine = LeanLeadConfig {
            smoothing_step: 1e-12,
            ..cfg
        };
        assert!(estimate_lean_lead(&imu_t, &bumps, &imu_t, &led, &fine).is_none());
    }
}
