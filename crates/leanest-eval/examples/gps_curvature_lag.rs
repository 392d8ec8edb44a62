//! How the position fit's path compares with the truth's on 1 Hz
//! positions-only bicycle draws (issue 20): the delay and the amplitude
//! of the fitted curvature and lateral acceleration, per receiver kind,
//! beside the plain smoothing spline's.
//!
//! ```text
//! cargo run --release -p leanest-eval --example gps_curvature_lag -- \
//!     [--draws 20] [--lambda M3,..] [--per-draw]
//! ```
//!
//! Only tune seeds are ridden; the truth is read here to measure, never
//! passed to the estimate. For each signal `x(t)` against the truth's
//! `y(t)` at the fixes' stamps, the shift `d` in [-3, 3] s that
//! maximises the correlation of `x(t)` with `y(t - d)` (`d > 0`: `x` is
//! late), the amplitude `cov(x, y_d) / var(y_d)` there and the
//! correlation. Signals: `k` the fit's curvature against `curvature_ref`,
//! `a` its lateral acceleration `v^2 k` (the steady method's GPS speed)
//! against `speed_ref^2 curvature_ref`, and `spl` the spline baseline's
//! `g tan(lean)` against the same. `st` and `sp`: the steady method's and
//! the spline's roll RMSE at the stamp, deg. One block per `--lambda`
//! (the fit's curvature-rate penalty, m^3; the default's first).

use leanest_core::series::interp_clamped;
use leanest_eval::bench::split::gps::{
    fixes_of, one_hz, tune_draws, vehicle_preset, RATE_HZ, SPLINE_CUTOFF_HZ,
};
use leanest_pipeline::gps::{estimate, GpsMethod, GpsOptions};
use leanest_sim::population::{Draw, GnssGrade, FAMILIES};
use leanest_track::baseline::spline_lean;
use leanest_track::clothoid::{FitMethod, SmoothConfig};
use leanest_track::plane::local_track;
use leanest_track::vehicle::preset;

type Res<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

const G: f64 = 9.81;

/// Lag (s), amplitude and correlation of `x` against `y` sampled at `t`
/// (module docs); `y` is read off the truth at `t - d`.
fn lag_amp(x: &[f64], truth: impl Fn(f64) -> f64, t: &[f64]) -> [f64; 3] {
    let mut best = [f64::NAN, f64::NAN, -2.0];
    for k in -60..=60 {
        let d = f64::from(k) * 0.05;
        let y: Vec<f64> = t.iter().map(|&u| truth(u - d)).collect();
        let n = x.len() as f64;
        let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
        let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
        for (a, b) in x.iter().zip(&y) {
            sxy += (a - mx) * (b - my);
            sxx += (a - mx).powi(2);
            syy += (b - my).powi(2);
        }
        let r = sxy / (sxx * syy).sqrt();
        if r > best[2] {
            best = [d, sxy / syy, r];
        }
    }
    best
}

fn rmse_deg(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len()).max(1) as f64;
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / n)
        .sqrt()
        .to_degrees()
}

/// Per draw: for each lambda `[k lag, k amp, k r, a lag, a amp, a r, st]`,
/// then the spline's `[lag, amp, r, sp]`.
fn score(d: &Draw, lambdas: &[f64]) -> Res<Vec<f64>> {
    let ride = d.simulate(RATE_HZ, &mut |_| ())?;
    let col = |n: &str| ride.column(n).ok_or_else(|| format!("no column {n}"));
    let (t, roll) = (col("t")?, col("roll_ref")?);
    let (v_ref, k_ref) = (col("speed_ref")?, col("curvature_ref")?);
    let fixes = fixes_of(&ride, d.family)?;
    let params = preset(vehicle_preset(d.machine.class)).ok_or("no preset")?;
    let k_true = |u: f64| interp_clamped(t, k_ref, u);
    let a_true = |u: f64| interp_clamped(t, v_ref, u).powi(2) * interp_clamped(t, k_ref, u);
    let mut out = Vec::new();
    for &lambda in lambdas {
        let opts = GpsOptions {
            method: GpsMethod::Steady,
            params,
            fit: FitMethod::Smooth(SmoothConfig {
                lambda,
                ..SmoothConfig::default()
            }),
            ..GpsOptions::default()
        };
        let est = estimate(&fixes, &opts)?;
        let ts: Vec<f64> = est.t.iter().map(|x| x + fixes.time_origin).collect();
        let a_fit: Vec<f64> = est
            .speed
            .iter()
            .zip(&est.curvature)
            .map(|(v, k)| v * v * k)
            .collect();
        let truth: Vec<f64> = ts.iter().map(|&u| interp_clamped(t, roll, u)).collect();
        out.extend(lag_amp(&est.curvature, k_true, &ts));
        out.extend(lag_amp(&a_fit, a_true, &ts));
        out.push(rmse_deg(&est.roll, &truth));
    }
    let local = local_track(&fixes);
    let tf: Vec<f64> = fixes.records.iter().map(|r| r.t).collect();
    let lean = spline_lean(&tf, &local.points, SPLINE_CUTOFF_HZ);
    let a_spl: Vec<f64> = lean.iter().map(|l| G * l.tan()).collect();
    let tabs: Vec<f64> = tf.iter().map(|x| x + fixes.time_origin).collect();
    let truth: Vec<f64> = tabs.iter().map(|&u| interp_clamped(t, roll, u)).collect();
    out.extend(lag_amp(&a_spl, a_true, &tabs));
    out.push(rmse_deg(&lean, &truth));
    Ok(out)
}

fn median(mut x: Vec<f64>) -> f64 {
    x.retain(|v| v.is_finite());
    x.sort_by(f64::total_cmp);
    match x.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => x[n / 2],
        n => 0.5 * (x[n / 2 - 1] + x[n / 2]),
    }
}

fn main() -> Res<()> {
    let (mut draws, mut lambdas, mut per_draw) = (20, vec![SmoothConfig::default().lambda], false);
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut val = || it.next().ok_or_else(|| format!("{k} needs a value"));
        match k.as_str() {
            "--draws" => draws = val()?.parse()?,
            "--lambda" => {
                for x in val()?.split(',') {
                    lambdas.push(x.parse()?);
                }
            }
            "--per-draw" => per_draw = true,
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let bicycles: Vec<&str> = FAMILIES
        .iter()
        .map(|f| f.name)
        .filter(|n| n.starts_with("bicycle-"))
        .collect();
    let jobs = tune_draws(&bicycles, draws, |d| {
        one_hz(d) && !d.config.sensors.gnss.doppler
    })?;
    let rows: Vec<(usize, Res<Vec<f64>>)> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..2)
            .map(|w| {
                let (jobs, lambdas) = (&jobs, &lambdas);
                sc.spawn(move || {
                    (w..jobs.len())
                        .step_by(2)
                        .map(|i| (i, score(&jobs[i], lambdas)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        hs.into_iter()
            .flat_map(|h| h.join().unwrap_or_default())
            .collect()
    });
    let mut ok: Vec<(&Draw, Vec<f64>)> = Vec::new();
    for (i, r) in rows {
        match r {
            Ok(v) => ok.push((&jobs[i], v)),
            Err(e) => eprintln!("{} {}: {e}", jobs[i].family, jobs[i].seed),
        }
    }
    ok.sort_by_key(|(d, _)| (d.family, d.seed));
    let nl = lambdas.len();
    if per_draw {
        for (d, v) in &ok {
            let cells: Vec<String> = v.iter().map(|x| format!("{x:.2}")).collect();
            println!(
                "{} {} {} lat {:.2} alpha {:.2} lead {:.2} | {}",
                d.family,
                d.seed,
                d.gnss.name(),
                d.config.sensors.gnss.latency,
                d.config.sensors.gnss.smoothing_alpha,
                d.config.rider.lean_lead,
                cells.join(" ")
            );
        }
    }
    println!(
        "medians: per lambda k-lag k-amp k-r a-lag a-amp a-r steady-rmse; spline lag amp r rmse"
    );
    for kind in [GnssGrade::BikeComputer1Hz, GnssGrade::Phone1Hz] {
        for fam in [
            "bicycle-criterium",
            "bicycle-descent",
            "bicycle-mountain",
            "all",
        ] {
            let sel: Vec<&Vec<f64>> = ok
                .iter()
                .filter(|(d, _)| d.gnss == kind && (fam == "all" || d.family == fam))
                .map(|(_, v)| v)
                .collect();
            let med = |c: usize| median(sel.iter().map(|v| v[c]).collect());
            let mut line = format!("{:18} {:18} n={:2}", kind.name(), fam, sel.len());
            for (j, lambda) in lambdas.iter().enumerate() {
                let c: Vec<String> = (0..7).map(|k| format!("{:.2}", med(7 * j + k))).collect();
                line += &format!(" | l={lambda:.1e} {}", c.join(" "));
            }
            let c: Vec<String> = (0..4).map(|k| format!("{:.2}", med(7 * nl + k))).collect();
            line += &format!(" | spl {}", c.join(" "));
            println!("{line}");
        }
    }
    Ok(())
}
