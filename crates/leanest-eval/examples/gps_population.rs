//! Diagnostic of the GPS-only roll over population draws (issue 20): where
//! the error of `bench gps --split` comes from, per family and receiver.
//!
//! ```text
//! cargo run --release -p leanest-eval --example gps_population -- \
//!     [--draws 20] [--families bicycle-descent,..] [--ocp] [--per-draw] \
//!     [--sigma M|0] [--lambda M3] [--knot M] [--lead S]
//! ```
//!
//! Only tune seeds are ridden: this tool is for deciding things. Per draw,
//! RMSE in deg against the machine's `roll_ref` at the fix's stamp (the
//! split bench's headline) unless said otherwise, over the fixes the
//! pipeline keeps:
//!
//! - `steady` (and `ocp` with `--ocp`): the method as the bench runs it;
//! - `spl.2/.35/.5`: the plain smoothing-spline baseline at that cut-off, Hz;
//! - `path`: `atan(v^2 k / g)` from the estimate's speed and curvature
//!   against the same from the truth's at the instant the fix describes
//!   (stamp minus the drawn latency): the curvature and speed estimate's
//!   own error, nothing of the rider or the receiver's delay;
//! - `ideal`: the truth's `atan(v^2 k / g)` at the stamp against `roll_ref`:
//!   what a perfect path fit with no lead scores, i.e. the rider's drawn
//!   lead and smoothing (and the body lean's share);
//! - `ideal-lat`: the same at the described instant: the receiver's
//!   latency added (a perfect fit of the fixes as logged);
//! - `best-d`: the shift `d` (s) that minimises the RMSE of the truth's
//!   `atan(v^2 k / g)` at `stamp + d` against `roll_ref`: the lead a
//!   perfect estimator would need (latency + rider lead, in effect);
//! - `sig-hat`: the fixes' noise as the position fit reads it
//!   (`clothoid::fix_noise`), m; the per-draw rows also print the drawn
//!   white error and the receiver's smoothing gain.
//!
//! The truth is only read here, to measure; nothing of it reaches the
//! estimate.

mod gps_common;

use gps_common::{
    best_shift, class, group_names, groups, par_map, rmse_deg as rmse, stat, Res, Ridden,
};
use leanest_core::series::interp_clamped;
use leanest_eval::bench::split::gps::tune_draws;
use leanest_pipeline::gps::{estimate, GpsMethod, GpsOptions};
use leanest_sim::population::{family, Draw};
use leanest_track::baseline::spline_lean;
use leanest_track::clothoid::{fix_noise, FitMethod, SmoothConfig};
use leanest_track::plane::local_track;
use leanest_track::steady::steady_roll;

struct Args {
    draws: usize,
    families: Vec<String>,
    ocp: bool,
    per_draw: bool,
    smooth: SmoothConfig,
    lead: f64,
    dump: Option<(String, u64)>,
    /// Extra settings to score the steady method with, each
    /// `sigma,lambda,knot,lead` (printed as `v1`, `v2`, ..).
    variants: Vec<(SmoothConfig, f64)>,
}

fn parse() -> Res<Args> {
    let mut a = Args {
        draws: 20,
        families: gps_common::bicycle_families(),
        ocp: false,
        per_draw: false,
        smooth: SmoothConfig::default(),
        lead: 0.0,
        dump: None,
        variants: Vec::new(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut val = || it.next().ok_or_else(|| format!("{k} needs a value"));
        match k.as_str() {
            "--draws" => a.draws = val()?.parse()?,
            "--families" => a.families = val()?.split(',').map(String::from).collect(),
            "--ocp" => a.ocp = true,
            "--per-draw" => a.per_draw = true,
            "--sigma" => {
                // A fixed sigma, or 0: read from the fixes (the default).
                a.smooth.sigma = val()?.parse()?;
                a.smooth.sigma_from_fixes = a.smooth.sigma <= 0.0;
                if a.smooth.sigma_from_fixes {
                    a.smooth.sigma = SmoothConfig::default().sigma;
                }
            }
            "--lambda" => a.smooth.lambda = val()?.parse()?,
            "--knot" => a.smooth.knot_spacing = val()?.parse()?,
            "--lead" => a.lead = val()?.parse()?,
            "--variant" => {
                let v: Vec<f64> = val()?
                    .split(',')
                    .map(str::parse)
                    .collect::<Result<_, _>>()?;
                let [sigma, lambda, knot, lead] = v[..] else {
                    return Err("--variant sigma,lambda,knot,lead".into());
                };
                // sigma 0: read from the fixes.
                let cfg = SmoothConfig {
                    sigma: if sigma > 0.0 {
                        sigma
                    } else {
                        SmoothConfig::default().sigma
                    },
                    sigma_from_fixes: sigma <= 0.0,
                    lambda,
                    knot_spacing: knot,
                    ..SmoothConfig::default()
                };
                a.variants.push((cfg, lead));
            }
            "--dump" => {
                let v = val()?;
                let (f, s) = v.split_once(':').ok_or("--dump FAMILY:SEED")?;
                a.dump = Some((f.to_string(), s.parse()?));
            }
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    Ok(a)
}

/// The columns of a draw's row, in print order.
const COLS: [&str; 11] = [
    "steady",
    "ocp",
    "spl.2",
    "spl.35",
    "spl.5",
    "path",
    "ideal",
    "ideal-lat",
    "best-d",
    "km",
    "sig-hat",
];

fn score(d: &Draw, args: &Args) -> Res<Vec<f64>> {
    let r = Ridden::of(d)?;
    let (t, roll) = (r.col("t")?, r.col("roll_ref")?);
    let (v_ref, k_ref) = (r.col("speed_ref")?, r.col("curvature_ref")?);
    let dist = r.col("distance_ref")?;
    let latency = d.config.sensors.gnss.latency;
    let fixes = &r.fixes;
    let mut params = r.params;
    params.lean_lead = args.lead;
    let mut opts = GpsOptions {
        method: GpsMethod::Steady,
        params,
        fit: FitMethod::Smooth(args.smooth),
        ..GpsOptions::default()
    };
    let est = estimate(fixes, &opts)?;
    let ts = r.stamps(&est.t);
    let at = |c: &[f64], dt: f64| gps_common::at(t, c, &ts, dt);
    let truth = at(roll, 0.0);
    let balance = |dt: f64| -> Vec<f64> {
        at(v_ref, dt)
            .iter()
            .zip(at(k_ref, dt))
            .map(|(v, k)| steady_roll(*v, k))
            .collect()
    };
    if args.dump.is_some() {
        // The fixes around the worst error, for a bug hunt (any seed).
        let worst = (0..ts.len())
            .max_by(|&a, &b| {
                (est.roll[a] - truth[a])
                    .abs()
                    .total_cmp(&(est.roll[b] - truth[b]).abs())
            })
            .unwrap_or(0);
        let pts = &local_track(fixes).points;
        let chord = |min: f64| {
            let (mut len, mut last) = (0.0, pts[0]);
            for p in pts {
                let d = (p[0] - last[0]).hypot(p[1] - last[1]);
                if d >= min {
                    len += d;
                    last = *p;
                }
            }
            len
        };
        println!(
            "truth {:.1} m, chords {:.1} / thinned 2 m {:.1} / 5 m {:.1} / 10 m {:.1}, fit s end {:.1}",
            dist.last().unwrap_or(&0.0) - interp_clamped(t, dist, ts[0]),
            chord(0.0),
            chord(2.0),
            chord(5.0),
            chord(10.0),
            est.s.last().unwrap_or(&0.0)
        );
        println!("i t s speed curvature roll_est roll_ref source lat lon");
        let (a, b) = (worst.saturating_sub(15), (worst + 15).min(ts.len()));
        for (i, tr) in truth.iter().enumerate().take(b).skip(a) {
            println!(
                "{i} {:.2} {:.2} {:.2} {:.5} {:.1} {:.1} {} {:.7} {:.7}",
                est.t[i],
                est.s[i],
                est.speed[i],
                est.curvature[i],
                est.roll[i].to_degrees(),
                tr.to_degrees(),
                est.source[i],
                est.lat[i],
                est.lon[i]
            );
        }
    }
    let ocp = if args.ocp {
        opts.method = GpsMethod::Ocp;
        rmse(&estimate(fixes, &opts)?.roll, &truth)
    } else {
        f64::NAN
    };
    let local = local_track(fixes);
    let tf: Vec<f64> = fixes.records.iter().map(|r| r.t).collect();
    let spl = |c: f64| rmse(&spline_lean(&tf, &local.points, c), &truth);
    let path_est: Vec<f64> = est
        .speed
        .iter()
        .zip(&est.curvature)
        .map(|(v, k)| steady_roll(*v, *k))
        .collect();
    let best = best_shift(|dd| rmse(&balance(dd), &truth));
    let mut out = vec![
        rmse(&est.roll, &truth),
        ocp,
        spl(0.2),
        spl(0.35),
        spl(0.5),
        rmse(&path_est, &balance(-latency)),
        rmse(&balance(0.0), &truth),
        rmse(&balance(-latency), &truth),
        best.1,
        dist.last().copied().unwrap_or(0.0) / 1000.0,
        fix_noise(&local.points, &tf, 1.0).unwrap_or(f64::NAN),
    ];
    for (cfg, lead) in &args.variants {
        opts.method = GpsMethod::Steady;
        opts.fit = FitMethod::Smooth(*cfg);
        opts.params.lean_lead = *lead;
        out.push(rmse(&estimate(fixes, &opts)?.roll, &truth));
    }
    Ok(out)
}

fn main() -> Res<()> {
    let args = parse()?;
    if let Some((f, s)) = &args.dump {
        let fam = family(f).ok_or_else(|| format!("no family {f}"))?;
        let d = fam.draw(*s);
        println!("{:?}", score(&d, &args)?);
        return Ok(());
    }
    let jobs = tune_draws(&args.families, args.draws, |_| true)?;
    let results = par_map(&jobs, |d| score(d, &args));
    let mut rows: Vec<(String, &Draw, Vec<f64>)> = Vec::new();
    for (d, r) in jobs.iter().zip(results) {
        match r {
            Ok(v) => rows.push((class(d), d, v)),
            Err(e) => eprintln!("{} {}: {e}", d.family, d.seed),
        }
    }
    rows.sort_by_key(|r| (r.1.family, r.1.seed));
    if args.per_draw {
        println!(
            "family seed grade lat lead smooth white alpha | {}",
            COLS.join(" ")
        );
        for (g, d, v) in &rows {
            let c = &d.config;
            let cells: Vec<String> = v.iter().map(|x| format!("{x:.2}")).collect();
            println!(
                "{} {} {g} {:.2} {:.2} {:.2} {:.2} {:.2} | {}",
                d.family,
                d.seed,
                c.sensors.gnss.latency,
                c.rider.lean_lead,
                c.rider.lean_smoothing,
                c.sensors.gnss.horizontal_white,
                c.sensors.gnss.smoothing_alpha,
                cells.join(" ")
            );
        }
    }
    let names = group_names(rows.iter().map(|r| r.1));
    println!(
        "median (p95) per group: {} v1..v{}",
        COLS.join(" "),
        args.variants.len()
    );
    for k in &names {
        let sel: Vec<&Vec<f64>> = rows
            .iter()
            .filter(|(_, d, _)| groups(d).contains(k))
            .map(|r| &r.2)
            .collect();
        let cells: Vec<String> = (0..sel.first().map_or(0, |v| v.len()))
            .map(|c| {
                let x: Vec<f64> = sel.iter().map(|v| v[c]).collect();
                format!("{:.2}({:.2})", stat(x.clone(), 0.5), stat(x, 0.95))
            })
            .collect();
        println!("{k:40} n={:2} {}", sel.len(), cells.join(" "));
    }
    Ok(())
}
