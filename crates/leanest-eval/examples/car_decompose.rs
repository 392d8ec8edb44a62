//! What dominates the car slope error, measured on the `tune` half (issue
//! 20): each draw is scored as the bench scores it, then again with one
//! error source removed at a time, so the drop is that source's share.
//!
//! ```sh
//! cargo run --release -p leanest-eval --example car_decompose -- [DRAWS] [METHOD]
//! cargo run --release -p leanest-eval --example car_decompose -- sweep DRAWS METHOD F1 F2 ..
//! ```
//!
//! `sweep` scores the default (calibrated) method with `slope_accel` times
//! each factor instead (median / p95 of the slope RMSE per family); `kx`
//! (same arguments) with each value as the tyres' `slip_stiffness`; `walk`
//! with the torque calibration's random walks (`q_gain`, `q_offset`)
//! times each factor.
//!
//! Variants (diagnostic only: the truth is handed over here to *measure*,
//! never to an estimator's default):
//! * `as drawn`: the bench's case (preset model, drawn payload unknown);
//! * `mass known`: the model is given the drawn payload;
//! * `torque exact`: the drive-torque channel without offset and scale error;
//! * `both`: mass known and torque exact (what is left: transients, tyre slip,
//!   sensor noise; drag and rolling resistance are not drawn, so their error
//!   is zero by construction).
//!
//! * `calibrated`: as drawn, with the online torque calibration
//!   ([`leanest_core::observer::TorqueCalibration`], the default); the
//!   four variants above run without it (`torque_cal: None`).
//!
//! Prints the median over each family's draws of the slope RMSE and of the
//! mean slope error (the bias), deg.

use leanest_core::observer::{CarMethod, TorqueCalTuning, Tuning};
use leanest_eval::bench::car::SCORE_FROM;
use leanest_pipeline::car::run_observer;
use leanest_sim::car::CarParams;
use leanest_sim::population::{CarDraw, CAR_FAMILIES};
use leanest_sim::ride::SimulatedRide;

mod common;
use common::{median, par_map, sweep_line, tune_draws};

/// `(rmse, bias)` in deg for each variant of one draw.
fn one(d: &CarDraw, method: CarMethod) -> Vec<(f64, f64)> {
    let nominal = CarParams::preset(d.preset).expect("preset").model();
    let truth = d.config.vehicle.model();
    let mut exact = d.clone();
    exact.config.sensors.torque.bias_max = 0.0;
    exact.config.sensors.torque.scale_max = 0.0;
    let ride = d.simulate(100.0, &mut |_| ()).expect("sim");
    let ride_exact = exact.simulate(100.0, &mut |_| ()).expect("sim");
    let cal = Tuning::default();
    let raw = Tuning {
        torque_cal: None,
        ..cal
    };
    let mut out = Vec::new();
    for (r, m) in [
        (&ride, nominal),
        (&ride, truth),
        (&ride_exact, nominal),
        (&ride_exact, truth),
    ] {
        out.push(err(r, m, method, raw));
    }
    out.push(err(&ride, nominal, CarMethod::Accel, raw));
    out.push(err(&ride, nominal, method, cal));
    out.push(err(&ride_exact, truth, method, cal));
    out
}

/// Slope `(rmse, mean error)`, deg, after [`SCORE_FROM`].
fn err(
    r: &SimulatedRide,
    m: leanest_core::observer::CarModel,
    method: CarMethod,
    t: Tuning,
) -> (f64, f64) {
    let get = |n: &str| r.column(n);
    let tr = run_observer(&get, m, method, t, false).expect("run");
    let truth = r.column("slope_ref").expect("slope_ref");
    let from = tr.t.partition_point(|&x| x < SCORE_FROM);
    let e: Vec<f64> = tr.slope[from..]
        .iter()
        .zip(&truth[from..])
        .map(|(a, b)| (a - b).to_degrees())
        .collect();
    let n = e.len().max(1) as f64;
    let mean = e.iter().sum::<f64>() / n;
    let rms = (e.iter().map(|x| x * x).sum::<f64>() / n).sqrt();
    (rms, mean)
}

/// `sweep`: the calibrated method's slope RMSE median / p95 per family at
/// `slope_accel` times each factor (the Levant gain), on tune.
fn sweep(n: usize, method: CarMethod, factors: &[f64], what: &str) {
    let d = Tuning::default();
    for fam in CAR_FAMILIES {
        let draws = tune_draws(fam, n);
        let one = |dr: &CarDraw| -> Vec<f64> {
            let m = CarParams::preset(dr.preset).expect("preset").model();
            let ride = dr.simulate(100.0, &mut |_| ()).expect("sim");
            factors
                .iter()
                .map(|f| {
                    let t = if what == "kx" {
                        Tuning {
                            slip_stiffness: *f,
                            ..d
                        }
                    } else if what == "walk" {
                        let c = d.torque_cal.unwrap_or_default();
                        Tuning {
                            torque_cal: Some(TorqueCalTuning {
                                q_gain: f * c.q_gain,
                                q_offset: f * c.q_offset,
                                ..c
                            }),
                            ..d
                        }
                    } else {
                        Tuning {
                            slope_accel: f * d.slope_accel,
                            ..d
                        }
                    };
                    err(&ride, m, method, t).0
                })
                .collect()
        };
        let res = par_map(&draws, one);
        println!(
            "{}",
            sweep_line(fam.name, &res, |i| format!("x{}", factors[i]))
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let what = args.first().cloned().unwrap_or_default();
    if what == "sweep" || what == "kx" || what == "walk" {
        let n = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(20);
        let method = args
            .get(2)
            .and_then(|m| CarMethod::from_name(m))
            .unwrap_or(CarMethod::Levant);
        let f: Vec<f64> = args[3.min(args.len())..]
            .iter()
            .filter_map(|a| a.parse().ok())
            .collect();
        sweep(
            n,
            method,
            if f.is_empty() { &[1.0, 2.0, 4.0] } else { &f },
            &what,
        );
        return;
    }
    let n: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(20);
    let method = args
        .get(1)
        .and_then(|m| CarMethod::from_name(m))
        .unwrap_or(CarMethod::Levant);
    let labels = [
        "as drawn",
        "mass known",
        "torque exact",
        "both",
        "accel (as drawn)",
        "calibrated",
        "calibrated, both",
    ];
    for fam in CAR_FAMILIES {
        let res = par_map(&tune_draws(fam, n), |d| one(d, method));
        println!("{} ({} draws, {}):", fam.name, res.len(), method.name());
        for (i, l) in labels.iter().enumerate() {
            let rm = median(res.iter().map(|r| r[i].0).collect());
            let bm = median(res.iter().map(|r| r[i].1.abs()).collect());
            println!("  {l:<18} slope RMSE {rm:.3}  |bias| {bm:.3}");
        }
    }
}
