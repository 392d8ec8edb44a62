//! `gps_floor`'s estimator-free floors: the truth through an ideal
//! low-pass, the draw re-ridden with rider terms out, and `--lead-scan`,
//! the floor at fixed population-wide leads.
//!
//! The truth is read here as an oracle only, never by an estimator.

use crate::gps_common::{at, rmse_deg, Res};
use leanest_eval::bench::split::gps::RATE_HZ;
use leanest_sim::population::Draw;
use leanest_sim::ride::SimulatedRide;

/// Half length of the low-pass's window, s: several periods of the
/// lowest cut-off, so its ripple is far below the lean's.
pub const LP_HALF: f64 = 6.0;

/// The simulated log's column `n`.
pub fn col<'a>(r: &'a SimulatedRide, n: &str) -> Res<&'a [f64]> {
    Ok(r.column(n).ok_or_else(|| format!("no column {n}"))?)
}

/// The draw re-ridden with `edit`; an error if its path or speed moved (the
/// edited terms must not reach the speed plan, or the methods' input would
/// change with the truth).
pub fn reride(d: &Draw, base: &SimulatedRide, edit: impl Fn(&mut Draw)) -> Res<SimulatedRide> {
    let mut d2 = d.clone();
    edit(&mut d2);
    let r = d2.simulate(RATE_HZ, &mut |_| ())?;
    for n in ["distance_ref", "speed_ref", "curvature_ref"] {
        let (a, b) = (col(base, n)?, col(&r, n)?);
        let off = a.len() != b.len() || a.iter().zip(b).any(|(x, y)| (x - y).abs() > 1e-9);
        if off {
            return Err(format!("{} {}: re-ride moved {n}", d.family, d.seed).into());
        }
    }
    Ok(r)
}

/// `x` (sampled at `t`, evenly) through an ideal low-pass at `fc` Hz, at
/// each of `ts`: `sum x_j h(ts - t_j) / sum h`, `h(tau) = sinc(2 fc tau)`
/// times a Blackman window over `+-LP_HALF` (the normalisation keeps a
/// constant exact). `None` at a stamp with no sample inside the window
/// (shifted more than `LP_HALF` past the log), where the ratio is 0/0.
pub fn lowpass_at(t: &[f64], x: &[f64], ts: &[f64], fc: f64) -> Vec<Option<f64>> {
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let half = (LP_HALF / dt).ceil() as isize;
    let n = t.len() as isize;
    ts.iter()
        .map(|&tc| {
            let c = ((tc - t[0]) / dt).round() as isize;
            let (mut acc, mut wsum) = (0.0, 0.0);
            for j in (c - half).max(0)..=(c + half).min(n - 1) {
                let tau = tc - t[j as usize];
                if tau.abs() > LP_HALF {
                    continue;
                }
                let arg = std::f64::consts::PI * 2.0 * fc * tau;
                let sinc = if arg.abs() < 1e-12 {
                    1.0
                } else {
                    arg.sin() / arg
                };
                let u = std::f64::consts::PI * tau / LP_HALF;
                let blackman = 0.42 + 0.5 * u.cos() + 0.08 * (2.0 * u).cos();
                acc += sinc * blackman * x[j as usize];
                wsum += sinc * blackman;
            }
            (wsum > 1e-9).then(|| acc / wsum)
        })
        .collect()
}

/// RMSE (deg) of [`lowpass_at`] against `truth` over the stamps the
/// filter covers; the stamps it does not are skipped and added to
/// `skipped` (NaN if all are).
pub fn lowpass_rmse(
    t: &[f64],
    x: &[f64],
    ts: &[f64],
    fc: f64,
    truth: &[f64],
    skipped: &mut usize,
) -> f64 {
    let lp = lowpass_at(t, x, ts, fc);
    let (e, r): (Vec<f64>, Vec<f64>) = lp
        .iter()
        .zip(truth)
        .filter_map(|(a, &b)| Some(((*a)?, b)))
        .unzip();
    *skipped += lp.len().min(truth.len()) - e.len();
    if e.is_empty() {
        return f64::NAN;
    }
    rmse_deg(&e, &r)
}

/// The draw re-ridden with the rider's sway, smoothing and body lean out
/// ([`reride`]): `bal`'s truth.
pub fn bare(d: &Draw, base: &SimulatedRide) -> Res<SimulatedRide> {
    reride(d, base, |x| {
        let r = &mut x.config.rider;
        r.roll_oscillation_deg = 0.0;
        r.lean_smoothing = 0.0;
        r.body_lean_deg = 0.0;
    })
}

/// The stamps of the log's fixes (its rows with a position); an error
/// naming draw `d` for fewer than 10.
pub fn fix_stamps(d: &Draw, r: &SimulatedRide) -> Res<Vec<f64>> {
    let (t, lat) = (col(r, "t")?, col(r, "lat")?);
    let ts: Vec<f64> = (0..t.len())
        .filter(|&i| lat[i].is_finite())
        .map(|i| t[i])
        .collect();
    if ts.len() < 10 {
        return Err(format!("{} {}: {} fixes", d.family, d.seed, ts.len()).into());
    }
    Ok(ts)
}

/// Fixed leads `--lead-scan` tries, s.
pub const SCAN_LEADS: [f64; 9] = [0.0, 0.2, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0, 1.2];

/// `bal.5` read at each fixed lead of [`SCAN_LEADS`] (the floor with one
/// population-wide lead): the bare truth shifted as `gps_floor`'s
/// `bal.5a`. One column a lead, in order.
pub fn lead_scan(d: &Draw) -> Res<Vec<f64>> {
    let base = d.simulate(RATE_HZ, &mut |_| ())?;
    let bare = bare(d, &base)?;
    let t = col(&base, "t")?;
    let ts = fix_stamps(d, &base)?;
    let truth = at(t, col(&base, "roll_ref")?, &ts, 0.0);
    let bare_roll = col(&bare, "roll_ref")?;
    let own = d.config.rider.lean_lead + d.config.sensors.gnss.latency;
    let mut skipped = 0;
    let cols: Vec<f64> = SCAN_LEADS
        .iter()
        .map(|l| {
            let ts_l: Vec<f64> = ts.iter().map(|x| x + l - own).collect();
            lowpass_rmse(t, bare_roll, &ts_l, 0.5, &truth, &mut skipped)
        })
        .collect();
    if skipped > 0 {
        eprintln!(
            "note: {} {}: {skipped} low-pass stamps past the log skipped",
            d.family, d.seed
        );
    }
    Ok(cols)
}
