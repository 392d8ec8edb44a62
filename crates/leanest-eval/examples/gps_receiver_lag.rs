//! Per 1 Hz bicycle tune draw: statistics of the fixes that could tell a
//! receiver-smoothed log from a raw one (lag-1 autocorrelations of the
//! second and third differences, the ratios of the third to the second
//! and the fourth to the third difference mean squares, ungated; and the
//! pipeline's own verdict, `leanest_track::fix_smoothing`), beside the
//! drawn receiver (truth, printed only), and the OCP roll RMSE (deg, vs
//! `roll_ref` at the stamp) with `Params::smoothed_fix_lead` set to each
//! value given.
//!
//! ```text
//! [ONLY_BC=1] cargo run --release -p leanest-eval --example gps_receiver_lag -- DRAWS [LEAD..]
//! ```
//!
//! `ONLY_BC` keeps the bike computers only. Lines print as draws finish.
use leanest_core::series::interp_clamped;
use leanest_eval::bench::split::gps::{fixes_of, tune_draws, vehicle_preset, RATE_HZ};
use leanest_pipeline::gps::{estimate, GpsMethod, GpsOptions};
use leanest_sim::population::{GnssGrade, FAMILIES};
use leanest_track::plane::local_track;
use leanest_track::vehicle::preset;

type Res<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

fn diffs(x: &[f64], k: usize) -> Vec<f64> {
    let mut d = x.to_vec();
    for _ in 0..k {
        d = d.windows(2).map(|w| w[1] - w[0]).collect();
    }
    d
}
fn acf1(d: &[f64]) -> f64 {
    let m = d.iter().sum::<f64>() / d.len() as f64;
    let c0: f64 = d.iter().map(|x| (x - m).powi(2)).sum();
    let c1: f64 = d.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum();
    c1 / c0
}
fn var(d: &[f64]) -> f64 {
    d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64
}

fn main() -> Res<()> {
    let draws: usize = std::env::args().nth(1).map_or(Ok(20), |s| s.parse())?;
    let leads: Vec<f64> = std::env::args()
        .skip(2)
        .map(|s| s.parse().unwrap())
        .collect();
    let bicycles: Vec<&str> = FAMILIES
        .iter()
        .map(|f| f.name)
        .filter(|n| n.starts_with("bicycle-"))
        .collect();
    let only_bc = std::env::var("ONLY_BC").is_ok();
    let jobs = tune_draws(&bicycles, draws, |d| {
        matches!(d.gnss, GnssGrade::BikeComputer1Hz)
            || (!only_bc && matches!(d.gnss, GnssGrade::Phone1Hz))
    })?;
    let out: Vec<String> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..2)
            .map(|w| {
                let jobs = &jobs;
                let leads = &leads;
                sc.spawn(move || {
                    let mut lines = Vec::new();
                    for d in jobs.iter().skip(w).step_by(2) {
                        let r: Res<String> = (|| {
                            let ride = d.simulate(RATE_HZ, &mut |_| ())?;
                            let fixes = fixes_of(&ride, d.family)?;
                            let pts = local_track(&fixes).points;
                            let mut st = [0.0; 4];
                            for ax in 0..2 {
                                let x: Vec<f64> = pts.iter().map(|p| p[ax]).collect();
                                let d2 = diffs(&x, 2);
                                let d3 = diffs(&x, 3);
                                let d4 = diffs(&x, 4);
                                st[0] += 0.5 * acf1(&d2);
                                st[1] += 0.5 * acf1(&d3);
                                st[2] += 0.5 * var(&d3) / var(&d2);
                                st[3] += 0.5 * var(&d4) / var(&d3);
                            }
                            let g = &d.config.sensors.gnss;
                            let col = |n: &str| ride.column(n).unwrap();
                            let (t, roll) = (col("t"), col("roll_ref"));
                            let p0 = preset(vehicle_preset(d.machine.class)).unwrap();
                            let mut rm = Vec::new();
                            for &l in leads {
                                let mut p = p0;
                                // `l`: the smoothed-fix lead on top of the preset's.
                                p.smoothed_fix_lead = l;
                                let opts = GpsOptions {
                                    method: GpsMethod::Ocp,
                                    params: p,
                                    ..GpsOptions::default()
                                };
                                let e = estimate(&fixes, &opts)?;
                                let n = e.t.len();
                                let s: f64 = (0..n)
                                    .map(|i| {
                                        let tr = interp_clamped(t, roll, e.t[i] + fixes.time_origin);
                                        (e.roll[i] - tr).powi(2)
                                    })
                                    .sum();
                                rm.push(format!("{:.2}", (s / n as f64).sqrt().to_degrees()));
                            }
                            Ok(format!(
                                "{} {} {} dop={} smoothed={} alpha={:.2} lat={:.2} rl={:.2} sig={:.1} acf2={:.3} acf3={:.3} q32={:.3} q43={:.3} | {}",
                                d.family, d.seed, d.gnss.name(), g.doppler as u8,
                                leanest_track::fix_smoothing::receiver_smoothed(&pts, &fixes.records.iter().map(|r| r.t).collect::<Vec<_>>()) as u8,
                                g.smoothing_alpha,
                                g.latency, d.config.rider.lean_lead, g.horizontal_white,
                                st[0], st[1], st[2], st[3], rm.join(" ")
                            ))
                        })();
                        let line = r.unwrap_or_else(|e| format!("{} {} error {e}", d.family, d.seed));
                        println!("{line}");
                        lines.push(line);
                    }
                    lines
                })
            })
            .collect();
        hs.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    let _ = out;
    Ok(())
}
