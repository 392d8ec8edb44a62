//! GNSS latency from the cross-correlation of heading changes.
//!
//! A fix logged at `t_k` describes the antenna at `t_k - L`. Between two
//! consecutive fixes the course over ground turns by
//! `g_k = wrap(c_{k+1} - c_k)`; the gyros say the heading turned by
//! `i_k(tau) = Psi(t_{k+1} - tau) - Psi(t_k - tau)`, with `Psi` the running
//! integral of the IMU world yaw rate. Both are averages of the yaw rate
//! over the same one-fix window, so no filter is needed to compare them, and
//! the Pearson correlation
//!
//! ```text
//! rho(tau) = corr_k( g_k, i_k(tau) )
//! ```
//!
//! peaks at `tau = L`. It is evaluated on a grid of step `h` (the IMU sample
//! period) over `[-max_lag, max_lag]`, always over the same set of fix
//! pairs (those whose shifted windows stay inside the IMU record for every
//! lag), and the peak is refined by the parabola through its three points:
//!
//! ```text
//! L = tau_0 + h * (rho_- - rho_+) / (2 (rho_- - 2 rho_0 + rho_+))
//! ```
//!
//! **Standard error.** Near the peak `g_k = a + b i_k(L) + e_k`; linearising
//! in `L` (`d i_k / d tau = -(r(t_{k+1} - tau) - r(t_k - tau))`, `r` the
//! yaw rate) gives the least-squares standard error
//! `sigma_L = sigma_e / (|b| sqrt(sum_k (d_k - mean d)^2))`, with `sigma_e` the
//! residual of the linear fit at the peak.
//!
//! **Antenna ahead of the yaw axis.** A bicycle's frame turns about its rear
//! contact point; an antenna `a` metres ahead of it moves sideways at `a r`,
//! so its course is `psi + a r / v`: it leads the heading by `a / v`
//! (0.024 s for the simulator's 0.3 m at 12.5 m/s), which would read as a
//! latency `a / v` too short. With [`LatencyConfig::antenna_ahead`] set, the
//! gyro side predicts the antenna's course, `Psi + a r / v`, instead of the
//! heading `Psi`.
//!
//! Only pairs with both fixes at `gnss_speed >= min_speed` count: below
//! it the course is noise (or frozen by the receiver).

use leanest_core::kinematics::wrap_pi;

use super::error::ReferenceError;
use super::series::{parabola_vertex, pearson};
use leanest_core::series::{interp_within, median_positive_step, trapezoid_cumulative};

/// Settings of the latency search.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LatencyConfig {
    /// Lags searched: `[-max_lag, max_lag]`, s.
    pub max_lag: f64,
    /// Weakest peak correlation accepted.
    pub min_corr: f64,
    /// Both fixes of a pair must be at least this fast, m/s.
    pub min_speed: f64,
    /// Fix pairs needed.
    pub min_pairs: usize,
    /// Antenna distance ahead of the rear contact point (the yaw axis), m
    /// (module docs); 0 when unknown.
    pub antenna_ahead: f64,
}

impl Default for LatencyConfig {
    /// +-2 s (phone GNSS is 0.1-1 s late), correlation >= 0.6 (the course
    /// explains at least 36 % of the gyro heading-change variance), 2 m/s,
    /// 30 pairs, antenna on the yaw axis.
    fn default() -> Self {
        LatencyConfig {
            max_lag: 2.0,
            min_corr: 0.6,
            min_speed: 2.0,
            min_pairs: 30,
            antenna_ahead: 0.0,
        }
    }
}

/// The latency found.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LatencyEstimate {
    /// GNSS latency `L`, s (the fix at `t` describes `t - L`).
    pub latency: f64,
    /// Correlation at the grid peak.
    pub peak_corr: f64,
    /// Least-squares standard error of `latency`, s (module docs).
    pub std_err: f64,
    /// Grid step `h`, s.
    pub step: f64,
    /// Fix pairs correlated.
    pub pairs: usize,
}

use super::error::LatencyOptionError;

/// Estimate the latency of fixes (`fix_t`, `course` rad, `gnss_speed` m/s)
/// against the IMU yaw rate `yaw_rate` (rad/s) and speed `imu_speed` (m/s,
/// only read when `cfg.antenna_ahead != 0`) at `imu_t` (same clock).
pub fn estimate_latency(
    fix_t: &[f64],
    course: &[f64],
    gnss_speed: &[f64],
    imu_t: &[f64],
    yaw_rate: &[f64],
    imu_speed: &[f64],
    cfg: &LatencyConfig,
) -> Result<LatencyEstimate, ReferenceError> {
    if !(cfg.max_lag.is_finite() && cfg.max_lag > 0.0) {
        return Err(LatencyOptionError::MaxLag(cfg.max_lag).into());
    }
    if !(-1.0..=1.0).contains(&cfg.min_corr) {
        return Err(LatencyOptionError::MinCorr(cfg.min_corr).into());
    }
    if !cfg.antenna_ahead.is_finite() {
        return Err(LatencyOptionError::AntennaAhead(cfg.antenna_ahead).into());
    }
    let (it, ir): (Vec<f64>, Vec<f64>) = imu_t
        .iter()
        .zip(yaw_rate)
        .filter(|(t, r)| t.is_finite() && r.is_finite())
        .map(|(t, r)| (*t, *r))
        .unzip();
    // Speed on the same rows; slower than min_speed is clamped (the lead
    // a/v would blow up at a standstill, where no pair is used anyway).
    let iv: Vec<f64> = imu_t
        .iter()
        .zip(yaw_rate)
        .zip(imu_speed.iter().chain(std::iter::repeat(&f64::NAN)))
        .filter(|((t, r), _)| t.is_finite() && r.is_finite())
        .map(|(_, v)| {
            if v.is_finite() {
                v.max(cfg.min_speed.max(0.1))
            } else {
                f64::NAN
            }
        })
        .collect();
    let too_few = |found| ReferenceError::TooFewPairs {
        found,
        need: cfg.min_pairs,
        min_speed: cfg.min_speed,
    };
    let h = median_positive_step(&it, &mut vec![0.0; it.len()]).ok_or_else(|| too_few(0))?;
    let mut psi = vec![0.0; it.len().min(ir.len())];
    trapezoid_cumulative(&it, &ir, &mut psi);
    if cfg.antenna_ahead != 0.0 {
        for ((p, r), v) in psi.iter_mut().zip(&ir).zip(&iv) {
            if v.is_finite() {
                *p += cfg.antenna_ahead * r / v;
            }
        }
    }
    // Every lag needs the IMU record on both sides of each fix pair, so a
    // search wider than half the record has nothing to correlate, and the
    // lag grid (2 max_lag / h + 1 points) stays bounded by the record's size.
    let span = it[it.len() - 1] - it[0];
    if cfg.max_lag > 0.5 * span {
        return Err(LatencyOptionError::MaxLagOverRecord {
            max_lag: cfg.max_lag,
            span,
        }
        .into());
    }
    let (t_lo, t_hi) = (it[0] + cfg.max_lag, it[it.len() - 1] - cfg.max_lag);
    let fixes: Vec<usize> = (0..fix_t.len())
        .filter(|&k| fix_t[k].is_finite() && course[k].is_finite() && gnss_speed[k].is_finite())
        .collect();
    let fixes_t: Vec<f64> = fixes.iter().map(|&k| fix_t[k]).collect();
    let fix_step =
        median_positive_step(&fixes_t, &mut vec![0.0; fixes_t.len()]).ok_or_else(|| too_few(0))?;
    // Pairs of consecutive fixes, moving, no dropout between, inside the IMU record at every lag.
    let pairs: Vec<(f64, f64, f64)> = fixes
        .windows(2)
        .filter_map(|w| {
            let (a, b) = (w[0], w[1]);
            let ok = gnss_speed[a] >= cfg.min_speed
                && gnss_speed[b] >= cfg.min_speed
                && fix_t[b] - fix_t[a] <= 1.5 * fix_step
                && fix_t[a] >= t_lo
                && fix_t[b] <= t_hi;
            ok.then(|| (fix_t[a], fix_t[b], wrap_pi(course[b] - course[a])))
        })
        .collect();
    if pairs.len() < cfg.min_pairs.max(3) {
        return Err(too_few(pairs.len()));
    }
    let g: Vec<f64> = pairs.iter().map(|p| p.2).collect();
    let incr = |tau: f64| -> Vec<f64> {
        let at = |x: f64| interp_within(&it, &psi, x).unwrap_or(f64::NAN);
        pairs
            .iter()
            .map(|p| at(p.1 - tau) - at(p.0 - tau))
            .collect()
    };
    let m = (cfg.max_lag / h).floor() as i64;
    let lags: Vec<f64> = (-m..=m).map(|j| j as f64 * h).collect();
    let rho: Vec<f64> = lags
        .iter()
        .map(|&tau| pearson(&g, &incr(tau)).unwrap_or(f64::NAN))
        .collect();
    let Some((j0, &peak)) = rho
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))
    else {
        return Err(too_few(pairs.len()));
    };
    if peak < cfg.min_corr {
        return Err(ReferenceError::WeakCorrelation {
            peak,
            lag: lags[j0],
            min: cfg.min_corr,
        });
    }
    if j0 == 0 || j0 + 1 == lags.len() {
        return Err(ReferenceError::PeakAtEdge {
            lag: lags[j0],
            max_lag: cfg.max_lag,
        });
    }
    let (rm, rp) = (rho[j0 - 1], rho[j0 + 1]);
    let latency = lags[j0] + parabola_vertex(rm, peak, rp) * h;
    Ok(LatencyEstimate {
        latency,
        peak_corr: peak,
        std_err: std_err(&pairs, &g, &incr(latency), &it, &ir, latency),
        step: h,
        pairs: pairs.len(),
    })
}

/// The least-squares standard error of the latency (module docs).
fn std_err(
    pairs: &[(f64, f64, f64)],
    g: &[f64],
    i: &[f64],
    it: &[f64],
    ir: &[f64],
    tau: f64,
) -> f64 {
    let n = g.len() as f64;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (mg, mi) = (mean(g), mean(i));
    let sii: f64 = i.iter().map(|x| (x - mi).powi(2)).sum();
    let sgi: f64 = g.iter().zip(i).map(|(a, b)| (a - mg) * (b - mi)).sum();
    if sii <= 0.0 || n <= 2.0 {
        return f64::NAN;
    }
    let b = sgi / sii;
    let a = mg - b * mi;
    let sse: f64 = g.iter().zip(i).map(|(y, x)| (y - a - b * x).powi(2)).sum();
    let sigma_e = (sse / (n - 2.0)).sqrt();
    let r = |x: f64| interp_within(it, ir, x).unwrap_or(f64::NAN);
    let d: Vec<f64> = pairs
        .iter()
        .map(|p| -(r(p.1 - tau) - r(p.0 - tau)))
        .collect();
    let md = mean(&d);
    let sdd: f64 = d.iter().map(|x| (x - md).powi(2)).sum();
    sigma_e / (b.abs() * sdd.sqrt())
}
