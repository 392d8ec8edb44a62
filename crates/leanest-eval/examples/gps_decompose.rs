//! Oracle decomposition of the GPS-only OCP roll error on 1 Hz bicycle
//! draws (issue 20): which input the error comes from, per draw, per
//! receiver class, and where along the ride the tail's error sits.
//!
//! ```text
//! cargo run --release -p leanest-eval --example gps_decompose -- \
//!     [--draws 20] [--families bicycle-descent,..] [--worst 8] [--per-draw] [--quick]
//! ```
//!
//! Only tune seeds are ridden. The truth is read here to swap it in as an
//! oracle, never by the estimator the bench scores. Every column is the
//! OCP roll's RMSE, deg, against `roll_ref` at the fix's time stamp (the
//! split bench's headline), over every fix:
//!
//! - `ocp`: the pipeline as `bench gps --split` runs it;
//! - `F`: the tracker re-solved here on the pipeline's own fitted track
//!   (curvature, GPS speed and slope at the fixes' stations, one segment),
//!   read as the pipeline reads it (the preset's lead): should be `ocp`;
//! - `F-rider`: `F` read with the rider's drawn lead plus the receiver's
//!   latency, and the rider's drawn smoothing (what a perfect lead prior
//!   would give on the fitted track);
//! - `F-best`, `lead*`: `F` read at the single lead that minimises its
//!   RMSE, and that lead, s;
//! - `T`: the true curvature and speed over the true distance, the fixes
//!   placed at the instant they describe, read with the preset's lead;
//! - `T-rider`: `T` with the drawn lead + latency and smoothing: what is
//!   left is the tracker's model against the simulator's rider;
//! - `K`: the true curvature with the fitted speed (the true-distance
//!   track, the fit's speed at each fix placed there);
//! - `V`: the fitted curvature with the true speed;
//! - `raw` (bike computers): the pipeline on the same draw re-ridden with
//!   the receiver's own alpha-beta smoothing turned off (`smoothing_alpha`
//!   1): what that smoothing costs;
//! - `nolat`: the pipeline on the draw re-ridden with no receiver latency;
//! - `undo`: the pipeline with the position fit's
//!   `undo_receiver_smoothing` on (`leanest_track::receiver_smoothing`);
//!   `steady`, `st-undo`: the steady method without and with it; `a-hat`:
//!   the receiver smoothing's alpha the fixes show (1: none found).
//!
//! `--quick` skips the oracle columns (`F` to `nolat`, NaN), for a sweep;
//! `--alpha-only` prints only the drawn and the read smoothing per draw.
//!
//! Per group (family x receiver x Doppler) the median and p95 (nearest
//! rank) of each column; then the `--worst` draws by `ocp`, with the 20 s
//! stretch holding the largest share of that draw's squared error, the
//! mean |curvature| and speed there and the columns' RMSE over it.

mod gps_common;

use gps_common::{
    best_shift, class, group_names, groups, mesh_for, monotone, par_map, rmse_deg, stat, Res,
    Ridden,
};
use leanest_core::series::interp_clamped;
use leanest_eval::bench::split::gps::{one_hz, tune_draws};
use leanest_pipeline::gps::{estimate, GpsMethod, GpsOptions};
use leanest_sim::population::Draw;
use leanest_track::clothoid::{FitMethod, SmoothConfig};
use leanest_track::ocp::pipeline::Estimate;
use leanest_track::ocp::window::solve_windowed;
use leanest_track::ocp::{rider_lean, Params, Track};
use leanest_track::plane::local_track;
use leanest_track::receiver_smoothing;

const COLS: [&str; 15] = [
    "ocp", "F", "F-rider", "F-best", "lead*", "T", "T-rider", "K", "V", "raw", "nolat", "undo",
    "steady", "st-undo", "a-hat",
];

/// Length of the stretch the tail is located by, s.
const STRETCH: f64 = 20.0;

struct Row {
    draw: Draw,
    cols: Vec<f64>,
    /// Start of the worst stretch (s from the first fix), its share of the
    /// squared error, mean |k| (1/m) and speed there, and `ocp`, `F`,
    /// `T` RMSE over it.
    stretch: [f64; 7],
}

/// A tracker solved on `(k, slope, v)` given at the stations `s` (sorted),
/// read at station `s_i` with speed `v_i` as the pipeline reads it:
/// `machine_lean(rider_lean(atan(roll(s_i + v_i d)), lead, smoothing))`.
struct Solved {
    s: Vec<f64>,
    roll: Vec<f64>,
}

fn solve_on(s: &[f64], k: &[f64], slope: &[f64], v: &[f64], p: &Params) -> Res<Solved> {
    let s0 = s[0];
    let len = s[s.len() - 1] - s0;
    let track = Track::sample(len, mesh_for(v), |x| {
        let x = x + s0;
        (
            interp_clamped(s, k, x).clamp(-0.9, 0.9),
            interp_clamped(s, slope, x).clamp(-0.45, 0.45),
            interp_clamped(s, v, x).max(0.5),
        )
    })?;
    let w = solve_windowed(&track, p, &mut |_, _| {})?;
    Ok(Solved {
        s: w.solution.s.iter().map(|x| x + s0).collect(),
        roll: w.solution.roll,
    })
}

impl Solved {
    fn read(&self, s: &[f64], v: &[f64], lead: f64, smoothing: f64, p: &Params) -> Vec<f64> {
        s.iter()
            .zip(v)
            .map(|(&si, &vi)| {
                let model = |d: f64| interp_clamped(&self.s, &self.roll, si + vi * d).atan();
                p.machine_lean(rider_lean(model, lead, smoothing))
            })
            .collect()
    }
}

fn pipeline_ocp(d: &Draw, p: &Params) -> Res<(Estimate, Vec<f64>)> {
    let r = Ridden::of(d)?;
    let opts = GpsOptions {
        method: GpsMethod::Ocp,
        params: *p,
        ..GpsOptions::default()
    };
    let est = estimate(&r.fixes, &opts)?;
    let ts = r.stamps(&est.t);
    Ok((est, ts))
}

fn score(d: &Draw, quick: bool) -> Res<Row> {
    let r = Ridden::of(d)?;
    let p = r.params;
    let (t, roll) = (r.col("t")?, r.col("roll_ref")?);
    let (v_ref, k_ref, dist) = (
        r.col("speed_ref")?,
        r.col("curvature_ref")?,
        r.col("distance_ref")?,
    );
    let g = &d.config.sensors.gnss;
    let latency = g.latency;
    let fixes = &r.fixes;
    let opts = GpsOptions {
        method: GpsMethod::Ocp,
        params: p,
        ..GpsOptions::default()
    };
    let est = estimate(fixes, &opts)?;
    let ts = r.stamps(&est.t);
    let at = |c: &[f64], dt: f64| gps_common::at(t, c, &ts, dt);
    let truth = at(roll, 0.0);
    let steady = estimate(
        fixes,
        &GpsOptions {
            method: GpsMethod::Steady,
            ..opts.clone()
        },
    )?;
    let undo_fit = FitMethod::Smooth(SmoothConfig {
        undo_receiver_smoothing: true,
        ..SmoothConfig::default()
    });
    let with_undo = |method| -> Res<f64> {
        let e = estimate(
            fixes,
            &GpsOptions {
                method,
                fit: undo_fit,
                ..opts.clone()
            },
        )?;
        Ok(rmse_deg(&e.roll, &truth))
    };
    let undo = with_undo(GpsMethod::Ocp)?;
    let st_undo = with_undo(GpsMethod::Steady)?;
    let tf: Vec<f64> = fixes.records.iter().map(|r| r.t).collect();
    let a_hat = receiver_smoothing::estimate(&local_track(fixes).points, &tf)
        .filter(|e| e.is_smoothed())
        .map_or(1.0, |e| e.alpha);
    let tail = [undo, rmse_deg(&steady.roll, &truth), st_undo, a_hat];
    if quick {
        let mut cols = vec![rmse_deg(&est.roll, &truth)];
        cols.extend([f64::NAN; 10]);
        cols.extend(tail);
        return Ok(Row {
            draw: d.clone(),
            cols,
            stretch: [f64::NAN; 7],
        });
    }
    let lead = p.lean_lead;
    let rider_lead = d.config.rider.lean_lead + latency;
    let rider_smooth = d.config.rider.lean_smoothing;

    // The fitted track, as the pipeline hands it to the tracker.
    let s_fit = monotone(&steady.s);
    let fitted = solve_on(&s_fit, &steady.curvature, &steady.slope, &steady.speed, &p)?;
    let f = fitted.read(&s_fit, &steady.speed, lead, 0.0, &p);
    let f_rider = fitted.read(&s_fit, &steady.speed, rider_lead, rider_smooth, &p);
    let best = best_shift(|dl| rmse_deg(&fitted.read(&s_fit, &steady.speed, dl, 0.0, &p), &truth));

    // The true track over the true distance, fixes at the described instant.
    let d_fix = monotone(&at(dist, -latency));
    let (k_true, v_true) = (at(k_ref, -latency), at(v_ref, -latency));
    let true_track = solve_on(&d_fix, &k_true, &steady.slope, &v_true, &p)?;
    let tt = true_track.read(&d_fix, &v_true, lead, 0.0, &p);
    let tt_rider = true_track.read(&d_fix, &v_true, rider_lead, rider_smooth, &p);
    let k_only = solve_on(&d_fix, &k_true, &steady.slope, &steady.speed, &p)?;
    let kk = k_only.read(&d_fix, &steady.speed, lead, 0.0, &p);
    let v_only = solve_on(&s_fit, &steady.curvature, &steady.slope, &v_true, &p)?;
    let vv = v_only.read(&s_fit, &v_true, lead, 0.0, &p);

    // Re-ridden with one receiver error off.
    let rerun = |edit: &dyn Fn(&mut Draw)| -> Res<f64> {
        let mut d2 = d.clone();
        edit(&mut d2);
        let (e2, ts2) = pipeline_ocp(&d2, &p)?;
        let tr: Vec<f64> = ts2.iter().map(|&x| interp_clamped(t, roll, x)).collect();
        Ok(rmse_deg(&e2.roll, &tr))
    };
    let raw = if g.smoothing_alpha < 1.0 {
        rerun(&|x| x.config.sensors.gnss.smoothing_alpha = 1.0)?
    } else {
        f64::NAN
    };
    let nolat = rerun(&|x| x.config.sensors.gnss.latency = 0.0)?;

    // The worst stretch of the pipeline's answer.
    let t0 = ts[0];
    let err2: Vec<f64> = est
        .roll
        .iter()
        .zip(&truth)
        .map(|(a, b)| (a - b).powi(2))
        .collect();
    let total: f64 = err2.iter().sum::<f64>().max(1e-300);
    let mut worst = (0.0, 0usize, 0usize);
    for i in 0..ts.len() {
        let j = ts.partition_point(|&x| x < ts[i] + STRETCH);
        let sum: f64 = err2[i..j].iter().sum();
        if sum > worst.0 {
            worst = (sum, i, j);
        }
    }
    let (_, a, b) = worst;
    let over = |e: &[f64]| rmse_deg(&e[a..b], &truth[a..b]);
    let m = (b - a).max(1) as f64;
    let stretch = [
        ts[a] - t0,
        worst.0 / total,
        k_true[a..b].iter().map(|x| x.abs()).sum::<f64>() / m,
        v_true[a..b].iter().sum::<f64>() / m,
        over(&est.roll),
        over(&f),
        over(&tt),
    ];
    Ok(Row {
        draw: d.clone(),
        cols: vec![
            rmse_deg(&est.roll, &truth),
            rmse_deg(&f, &truth),
            rmse_deg(&f_rider, &truth),
            best.0,
            best.1,
            rmse_deg(&tt, &truth),
            rmse_deg(&tt_rider, &truth),
            rmse_deg(&kk, &truth),
            rmse_deg(&vv, &truth),
            raw,
            nolat,
            tail[0],
            tail[1],
            tail[2],
            tail[3],
        ],
        stretch,
    })
}

fn main() -> Res<()> {
    let mut draws = 20;
    let mut worst_n = 8;
    let mut per_draw = false;
    let mut quick = false;
    let mut alpha_only = false;
    let mut fams = gps_common::bicycle_families();
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut val = || it.next().ok_or_else(|| format!("{k} needs a value"));
        match k.as_str() {
            "--draws" => draws = val()?.parse()?,
            "--worst" => worst_n = val()?.parse()?,
            "--families" => fams = val()?.split(',').map(String::from).collect(),
            "--per-draw" => per_draw = true,
            "--quick" => quick = true,
            "--alpha-only" => alpha_only = true,
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let jobs = tune_draws(&fams, draws, one_hz)?;
    if alpha_only {
        // The smoothing the fixes show against the drawn one, per draw.
        for d in &jobs {
            let fixes = Ridden::of(d)?.fixes;
            let tf: Vec<f64> = fixes.records.iter().map(|r| r.t).collect();
            let e = receiver_smoothing::estimate(&local_track(&fixes).points, &tf);
            println!(
                "{} {} {} drawn {:.2} read {:?}",
                d.family,
                d.seed,
                class(d),
                d.config.sensors.gnss.smoothing_alpha,
                e
            );
        }
        return Ok(());
    }
    let results = par_map(&jobs, |d| score(d, quick));
    let mut rows = Vec::new();
    for (d, r) in jobs.iter().zip(results) {
        match r {
            Ok(r) => rows.push(r),
            Err(e) => eprintln!("{} {}: {e}", d.family, d.seed),
        }
    }
    let describe = |r: &Row| {
        let c = &r.draw.config;
        format!(
            "{} {} {:18} lat {:.2} lead {:.2} sm {:.2} alpha {:.2} white {:.1} gm {:.1}",
            r.draw.family,
            r.draw.seed,
            class(&r.draw),
            c.sensors.gnss.latency,
            c.rider.lean_lead,
            c.rider.lean_smoothing,
            c.sensors.gnss.smoothing_alpha,
            c.sensors.gnss.horizontal_white,
            c.sensors.gnss.horizontal_sigma
        )
    };
    let cells = |v: &[f64]| -> String {
        v.iter()
            .map(|x| format!("{x:6.2}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    if per_draw {
        println!(
            "{:80} | {}",
            "draw",
            COLS.map(|c| format!("{c:>6}")).join(" ")
        );
        for r in &rows {
            println!("{:80} | {}", describe(r), cells(&r.cols));
        }
    }
    let names = group_names(rows.iter().map(|r| &r.draw));
    println!(
        "\nmedian / p95 per group: {}",
        COLS.map(|c| format!("{c:>13}")).join(" ")
    );
    for g in &names {
        let sel: Vec<&Row> = rows
            .iter()
            .filter(|r| groups(&r.draw).contains(g))
            .collect();
        let line: Vec<String> = (0..COLS.len())
            .map(|c| {
                let x: Vec<f64> = sel.iter().map(|r| r.cols[c]).collect();
                format!("{:6.2}/{:6.2}", stat(x.clone(), 0.5), stat(x, 0.95))
            })
            .collect();
        println!("{g:38} n={:2} {}", sel.len(), line.join(" "));
    }
    let mut by_ocp: Vec<&Row> = rows.iter().collect();
    by_ocp.sort_by(|a, b| b.cols[0].total_cmp(&a.cols[0]));
    println!(
        "\nworst {worst_n} by ocp: draw | {} | stretch: t0 share |k| v ocp F T",
        COLS.join(" ")
    );
    for r in by_ocp.iter().take(worst_n) {
        let s = r.stretch;
        println!(
            "{} | {} | {:.0} {:.2} {:.4} {:.1} {:.1} {:.1} {:.1}",
            describe(r),
            cells(&r.cols),
            s[0],
            s[1],
            s[2],
            s[3],
            s[4],
            s[5],
            s[6]
        );
    }
    Ok(())
}
