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
//! A gyro's low-pass filter delays the IMU roll and the yaw rate alike, so
//! its delay cancels. The IMU roll's slow part is itself built from
//! `v w_z / g` by the speed-based and blended estimators, which pulls the
//! measured lead towards zero; the lead lives in the fast part, which
//! comes from the integrated roll rate. On a slope the body's yaw rate is
//! not the path's heading rate (their difference, `asin(tan(phi)
//! tan(sigma))`, moves with the roll rate), which shortens the measured
//! lead: 0.12 s on the simulated descent for a rider who leads by 0.15 s.

use super::series::{interp, parabola_vertex};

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
}

impl Default for LeanLeadConfig {
    /// +-0.6 s in 5 ms steps (a lean 0.6 s ahead at 12 m/s is 7 m ahead),
    /// at least 100 samples, at most 20 000.
    fn default() -> Self {
        LeanLeadConfig {
            max_lead: 0.6,
            step: 0.005,
            min_samples: 100,
            max_samples: 20_000,
        }
    }
}

/// A measured lean lead.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LeanLead {
    /// The lead, s (positive: the lean runs ahead of the balance).
    pub lead_s: f64,
    /// RMS of balance minus IMU roll with no lead, deg.
    pub rmse_no_lead_deg: f64,
    /// The same with the lead, deg.
    pub rmse_led_deg: f64,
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
    if !(cfg.step > 0.0 && cfg.max_lead > cfg.step) {
        return None;
    }
    // Samples whose IMU roll is finite over the whole span of leads
    // searched (no NaN between the IMU samples bracketing it), so every
    // candidate is scored on the same samples.
    let m = imu_t.len().min(imu_roll.len());
    let mut bad = vec![0usize; m + 1];
    for k in 0..m {
        bad[k + 1] = bad[k] + usize::from(!imu_roll[k].is_finite());
    }
    let finite_over = |lo: f64, hi: f64| {
        if m == 0 || !(lo >= imu_t[0] && hi <= imu_t[m - 1]) {
            return false;
        }
        let a = imu_t[..m].partition_point(|&x| x < lo).saturating_sub(1);
        let b = imu_t[..m].partition_point(|&x| x <= hi).min(m - 1);
        bad[b + 1] == bad[a]
    };
    let all: Vec<usize> = (0..t.len().min(balance.len()))
        .filter(|&i| {
            balance[i].is_finite() && finite_over(t[i] - cfg.max_lead, t[i] + cfg.max_lead)
        })
        .collect();
    let stride = all.len().div_ceil(cfg.max_samples.max(1)).max(1);
    let fixes: Vec<usize> = all.into_iter().step_by(stride).collect();
    if fixes.len() < cfg.min_samples.max(3) {
        return None;
    }
    let sse = |tau: f64| -> f64 {
        fixes
            .iter()
            .map(|&i| {
                let r = interp(imu_t, imu_roll, t[i] - tau).unwrap_or(f64::NAN);
                (balance[i] - r).powi(2)
            })
            .sum()
    };
    let k = (cfg.max_lead / cfg.step).floor() as i64;
    let grid: Vec<(f64, f64)> = (-k..=k)
        .map(|j| {
            let tau = j as f64 * cfg.step;
            (tau, sse(tau))
        })
        .collect();
    let best = (0..grid.len())
        .filter(|&j| grid[j].1.is_finite())
        .min_by(|&a, &b| grid[a].1.total_cmp(&grid[b].1))?;
    if best == 0 || best == grid.len() - 1 {
        return None;
    }
    // Vertex of the parabola through the best point and its neighbours.
    let shift = parabola_vertex(grid[best - 1].1, grid[best].1, grid[best + 1].1);
    let lead = grid[best].0 + shift * cfg.step;
    let n = fixes.len() as f64;
    Some(LeanLead {
        lead_s: lead,
        rmse_no_lead_deg: (sse(0.0) / n).sqrt().to_degrees(),
        rmse_led_deg: (sse(lead) / n).sqrt().to_degrees(),
        samples: fixes.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Corners as smooth bumps; the IMU roll is the balance 0.17 s ahead,
    /// scored at instants off the IMU's grid: the lead comes back to well
    /// under the search's step, and leading removes the mismatch.
    #[test]
    fn finds_a_known_lead() {
        let bal = |t: f64| {
            (0..8)
                .map(|c| {
                    let tc = 10.0 + 12.0 * c as f64;
                    let sign = if c % 2 == 0 { 1.0 } else { -1.0 };
                    sign * 0.5 * (-((t - tc) / 1.2).powi(2)).exp()
                })
                .sum::<f64>()
        };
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
    }
}
