//! Where the GPS-only OCP's roll error exceeds the steady baseline's
//! (issue 20): per 1 Hz bicycle tune draw, the OCP's and steady's peak
//! |error| against `roll_ref` at the fix's stamp, and the fixes around the
//! OCP's peak with the truth, both rolls, speed, curvature and source.
//!
//! ```text
//! cargo run --release -p leanest-eval --example gps_peak -- \
//!     [--draws 20] [--families bicycle-descent,..] [--context 6] [--worst 8]
//! ```
//!
//! Experiments (diagnostic only) override the preset from the environment:
//! `GPSPEAK_WSPEED`, `GPSPEAK_WLAT`, `GPSPEAK_WPOWER` (cost weights),
//! `GPSPEAK_DEPARTURE` (m/s), `GPSPEAK_LEAD` (the lean lead, s);
//! `GPSPEAK_GCV=1` asks the position fit for its cross-validated `lambda`
//! (`SmoothConfig::lambda_from_fixes`; the pipeline still turns it off
//! for rides with Doppler course and for fixes closer than 0.9 s).
//!
//! Only tune seeds are ridden; the truth is read here only to score.

use leanest_core::series::interp_clamped;
use leanest_eval::bench::split::gps::{fixes_of, one_hz, tune_draws, vehicle_preset, RATE_HZ};
use leanest_pipeline::gps::{estimate, GpsMethod, GpsOptions};
use leanest_sim::population::Draw;
use leanest_track::clothoid::FitMethod;
use leanest_track::vehicle::preset;

type Res<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

struct Peak {
    draw: String,
    ocp_peak: f64,
    steady_peak: f64,
    ocp_rmse: f64,
    steady_rmse: f64,
    lines: Vec<String>,
}

fn run(d: &Draw, context: usize) -> Res<Peak> {
    let ride = d.simulate(RATE_HZ, &mut |_| ())?;
    let col = |n: &str| ride.column(n).ok_or_else(|| format!("no column {n}"));
    let (t, roll) = (col("t")?, col("roll_ref")?);
    let fixes = fixes_of(&ride, d.family)?;
    let mut params = preset(vehicle_preset(d.machine.class)).ok_or("no preset")?;
    // Experiments: cost weights from the environment (diagnostic only).
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    if let Some(x) = env("GPSPEAK_WSPEED") {
        params.weights.speed = x;
    }
    if let Some(x) = env("GPSPEAK_WLAT") {
        params.weights.lateral = x;
    }
    if let Some(x) = env("GPSPEAK_DEPARTURE") {
        params.speed_departure = x;
    }
    if let Some(x) = env("GPSPEAK_WPOWER") {
        params.weights.power_rate = x;
    }
    if let Some(x) = env("GPSPEAK_LEAD") {
        params.lean_lead = x;
    }
    let mut fit = FitMethod::default();
    if let FitMethod::Smooth(c) = &mut fit {
        c.lambda_from_fixes = std::env::var("GPSPEAK_GCV").is_ok_and(|v| v == "1");
    }
    let opts = |method| GpsOptions {
        method,
        params,
        fit,
        ..GpsOptions::default()
    };
    let o = estimate(&fixes, &opts(GpsMethod::Ocp))?;
    let s = estimate(&fixes, &opts(GpsMethod::Steady))?;
    let truth: Vec<f64> =
        o.t.iter()
            .map(|x| interp_clamped(t, roll, x + fixes.time_origin))
            .collect();
    let err = |r: &[f64]| -> Vec<f64> { r.iter().zip(&truth).map(|(a, b)| a - b).collect() };
    let (eo, es) = (err(&o.roll), err(&s.roll));
    let peak = |e: &[f64]| {
        e.iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map_or((0, 0.0), |(i, x)| (i, x.abs().to_degrees()))
    };
    let rmse = |e: &[f64]| {
        (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64)
            .sqrt()
            .to_degrees()
    };
    let (io, po) = peak(&eo);
    let (_, ps) = peak(&es);
    let mut lines = Vec::new();
    let seg = o
        .summary
        .segments
        .iter()
        .find(|g| o.t[io] >= g.t_start && o.t[io] <= g.t_end);
    if let Some(c) = &o.convergence {
        lines.push(format!(
            "  converged {} iterations {} cost {:.1} predicted {:.2e}",
            c.converged, c.iterations, c.cost, c.predicted_decrease
        ));
    }
    if let Some(g) = seg {
        lines.push(format!(
            "  segment {:.0}-{:.0} s, {:.0}-{:.0} m, windows {}, fallbacks {}, end {:?}",
            g.t_start,
            g.t_end,
            g.s_start,
            g.s_end,
            g.windows,
            g.fallbacks.len(),
            g.end
        ));
    }
    lines.push(format!(
        "  {:>6} {:>7} {:>5} {:>8} {:>3} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
        "t", "s", "v", "k", "src", "truth", "ocp", "stdy", "v_ocp", "acc_l", "n", "W_n"
    ));
    let sol_at = |c: fn(&leanest_track::ocp::Solution) -> &Vec<f64>, x: f64| {
        o.solution
            .as_ref()
            .map_or(f64::NAN, |sol| interp_clamped(&sol.s, c(sol), x))
    };
    #[allow(clippy::needless_range_loop)] // eight columns by the same index
    for i in io.saturating_sub(context)..(io + context + 1).min(o.t.len()) {
        lines.push(format!(
            "  {:>6.1} {:>7.1} {:>5.2} {:>8.5} {:>3} {:>6.1} {:>6.1} {:>6.1} {:>6.2} {:>6.2} {:>6.2} {:>6.3}{}",
            o.t[i],
            o.s[i],
            s.speed[i],
            o.curvature[i],
            o.source[i],
            truth[i].to_degrees(),
            o.roll[i].to_degrees(),
            s.roll[i].to_degrees(),
            o.speed[i],
            o.acc_lat[i],
            sol_at(|x| &x.n, o.s[i]),
            sol_at(|x| &x.power, o.s[i]),
            if i == io { " <" } else { "" }
        ));
    }
    Ok(Peak {
        draw: format!(
            "{} {} {} {}",
            d.family,
            d.seed,
            d.gnss.name(),
            if d.config.sensors.gnss.doppler {
                "doppler"
            } else {
                "positions"
            }
        ),
        ocp_peak: po,
        steady_peak: ps,
        ocp_rmse: rmse(&eo),
        steady_rmse: rmse(&es),
        lines,
    })
}

fn main() -> Res<()> {
    let (mut draws, mut context, mut worst) = (20, 6, 8);
    let mut fams: Vec<String> = ["bicycle-descent", "bicycle-criterium", "bicycle-mountain"]
        .map(String::from)
        .to_vec();
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut val = || it.next().ok_or_else(|| format!("{k} needs a value"));
        match k.as_str() {
            "--draws" => draws = val()?.parse()?,
            "--context" => context = val()?.parse()?,
            "--worst" => worst = val()?.parse()?,
            "--families" => fams = val()?.split(',').map(String::from).collect(),
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let jobs = tune_draws(&fams, draws, one_hz)?;
    let mut rows: Vec<Peak> = std::thread::scope(|sc| {
        let hs: Vec<_> = jobs
            .iter()
            .map(|d| sc.spawn(move || run(d, context)))
            .collect();
        hs.into_iter()
            .filter_map(|h| match h.join() {
                Ok(Ok(p)) => Some(p),
                Ok(Err(e)) => {
                    eprintln!("draw failed: {e}");
                    None
                }
                Err(_) => None,
            })
            .collect()
    });
    rows.sort_by(|a, b| (b.ocp_peak - b.steady_peak).total_cmp(&(a.ocp_peak - a.steady_peak)));
    println!("draw | peak ocp / steady deg | rmse ocp / steady deg");
    for r in &rows {
        println!(
            "{:<40} {:>6.1} {:>6.1}   {:>5.2} {:>5.2}",
            r.draw, r.ocp_peak, r.steady_peak, r.ocp_rmse, r.steady_rmse
        );
    }
    for fam in &fams {
        let pick = |f: fn(&Peak) -> f64| {
            let mut v: Vec<f64> = rows
                .iter()
                .filter(|r| r.draw.starts_with(fam.as_str()))
                .map(f)
                .collect();
            v.sort_by(f64::total_cmp);
            let q = |p: f64| {
                v.get(((p * v.len() as f64).ceil() as usize).clamp(1, v.len().max(1)) - 1)
                    .copied()
                    .unwrap_or(f64::NAN)
            };
            (q(0.5), q(0.95))
        };
        let (a, b) = (pick(|r| r.ocp_rmse), pick(|r| r.steady_rmse));
        let (c, d) = (pick(|r| r.ocp_peak), pick(|r| r.steady_peak));
        println!(
            "SUMMARY {fam}: rmse ocp {:.2}/{:.2} steady {:.2}/{:.2}; peak ocp {:.1}/{:.1} steady {:.1}/{:.1} (median/p95)",
            a.0, a.1, b.0, b.1, c.0, c.1, d.0, d.1
        );
    }
    for r in rows.iter().take(worst) {
        println!(
            "\n{}: peak ocp {:.1} steady {:.1}",
            r.draw, r.ocp_peak, r.steady_peak
        );
        for l in &r.lines {
            println!("{l}");
        }
    }
    Ok(())
}
