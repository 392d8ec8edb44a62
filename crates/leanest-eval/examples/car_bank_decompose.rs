//! What dominates the car bank error, measured on the `tune` half (issue
//! 20): each draw is scored as the bench scores it, then again with one
//! error source removed from the *input* at a time (diagnostic only: the
//! truth is handed over here to measure, never to an estimator's default).
//!
//! ```sh
//! cargo run --release -p leanest-eval --example car_bank_decompose -- [DRAWS] [METHOD]
//! cargo run --release -p leanest-eval --example car_bank_decompose -- fc DRAWS METHOD F1 F2 ..
//! cargo run --release -p leanest-eval --example car_bank_decompose -- grad DRAWS METHOD G1 G2 ..
//! cargo run --release -p leanest-eval --example car_bank_decompose -- kr DRAWS METHOD K1 K2 ..
//! cargo run --release -p leanest-eval --example car_bank_decompose -- q DRAWS METHOD Q1 Q2 ..
//! ```
//!
//! `fc`, `grad` and `kr`: see [`sweep`]; `q`: see [`gradient_fit`].
//!
//! Variants (`(v beta)'` is the side slip's share of the roll source's
//! lateral kinematics `v r - ay = g sin(phi) - (v beta)'`, see
//! `leanest_core::observer::roll_source`):
//! * `no slip model`: the preset model without its single-track side slip
//!   (`rear_cornering: 0`, the roll source before issue 20's fix);
//! * `as drawn`: the bench's case (preset model, drawn car unknown), with
//!   the preset's single-track side slip;
//! * `roll model true`: as drawn, with the drawn car's roll model (its roll
//!   stiffness, damping, sprung mass with the payload): (a) the body roll
//!   gradient mismatch;
//! * `slip coeff true`: as drawn, with the drawn car's rear cornering
//!   coefficient;
//! * `true (v beta)'`: no slip model, and the yaw-rate channel is given
//!   `beta' + beta a / v` on top, so `v r` carries the true `(v beta)'`: (b);
//! * `true (v beta)', roll model true`: (a) and (b);
//! * `and ideal IMU`: and the noise- and bias-free `gyro_x`, `gyro_z`,
//!   `acc_y` (the `_ref` columns): (c) sensor grade;
//! * `roll_fc x0.5`, `x2`: as drawn with the roll blend's cut-off scaled;
//! * `accel, as drawn`: the accel baseline (static bank) as drawn.
//!
//! For each it prints the median over the family's draws of the bank RMSE,
//! of the absolute-roll RMSE (`roll` against `roll_ref`) and of the mean
//! bank error, deg. Also the median `|chi_c - chi|` RMSE (the wheelbase-
//! averaged bank the body sits on against the road's own, which no
//! estimator on the body sees), and per draw, worst first, what was drawn
//! (vehicle, sensor grade, payload, pace, road unevenness, roll gradient)
//! with its bank RMSE as drawn, with the drawn roll model, and with the
//! ideal IMU too.

use leanest_core::observer::{CarMethod, CarModel, Tuning};
use leanest_eval::bench::car::SCORE_FROM;
use leanest_pipeline::car::run_observer;
use leanest_sim::car::CarParams;
use leanest_sim::population::{CarDraw, CAR_FAMILIES};
use leanest_sim::ride::SimulatedRide;
use std::collections::HashMap;

mod common;
use common::{median, par_map, sweep_line, tune_draws};

fn rms_from(t: &[f64], e: impl Iterator<Item = f64>) -> f64 {
    let from = t.partition_point(|&x| x < SCORE_FROM);
    let e: Vec<f64> = e.skip(from).collect();
    let n = e.len().max(1) as f64;
    (e.iter().map(|x| x * x).sum::<f64>() / n).sqrt()
}

/// `q`: as drawn with [`Tuning::roll_gradient_noise`] at each value, from
/// the typical prior (0: fixed at the typical gradient); bank RMSE median / p95 per family, then the
/// median |learnt - drawn| roll gradient (deg/g) against the model's.
fn gradient_fit(n: usize, method: CarMethod, qs: &[f64]) {
    let tu = Tuning::default();
    for fam in CAR_FAMILIES {
        let draws = tune_draws(fam, n);
        let one = |d: &CarDraw| -> Vec<[f64; 2]> {
            let m = CarParams::preset(d.preset).expect("preset").model();
            let ride = d.simulate(100.0, &mut |_| ()).expect("sim");
            let truth = d.config.vehicle.roll_gradient_deg();
            let get = |c: &str| ride.column(c);
            qs.iter()
                .map(|&q| {
                    let t = Tuning {
                        roll_gradient_noise: q,
                        ..tu
                    };
                    let tr = run_observer(&get, m, method, t, false).expect("run");
                    let bank = ride.column("bank_ref").expect("bank_ref");
                    let e = rms_from(
                        &tr.t,
                        tr.bank.iter().zip(bank).map(|(a, b)| (a - b).to_degrees()),
                    );
                    if std::env::var("GRAD_DEBUG").is_ok() {
                        eprintln!(
                            "{} {} q {q}: drawn {truth:.2} model {:.2} learnt {:.2} bank {e:.3}",
                            d.family,
                            d.seed,
                            leanest_core::observer::roll_gradient::gradient_from_compliance(
                                m.roll_compliance()
                            ),
                            tr.roll_gradient
                        );
                    }
                    [e, (tr.roll_gradient - truth).abs()]
                })
                .collect()
        };
        let res = par_map(&draws, one);
        let bank: Vec<Vec<f64>> = res
            .iter()
            .map(|r| r.iter().map(|x| x[0]).collect())
            .collect();
        println!(
            "{}",
            sweep_line(fam.name, &bank, |i| format!("q {}", qs[i]))
        );
        for (i, q) in qs.iter().enumerate() {
            let g = median(res.iter().map(|r| r[i][1]).collect());
            println!("  q {q}: median |G - G_drawn| {g:.2} deg/g");
        }
    }
}

/// `(bank rmse, roll rmse, bank mean error)`, deg.
fn err(
    r: &SimulatedRide,
    over: &HashMap<&str, Vec<f64>>,
    m: CarModel,
    method: CarMethod,
    t: Tuning,
) -> [f64; 3] {
    let get = |n: &str| over.get(n).map(|v| v.as_slice()).or_else(|| r.column(n));
    let tr = run_observer(&get, m, method, t, false).expect("run");
    let bank = r.column("bank_ref").expect("bank_ref");
    let roll = r.column("roll_ref").expect("roll_ref");
    let from = tr.t.partition_point(|&x| x < SCORE_FROM);
    let eb = || tr.bank.iter().zip(bank).map(|(a, b)| (a - b).to_degrees());
    let n = (tr.t.len() - from).max(1) as f64;
    [
        rms_from(&tr.t, eb()),
        rms_from(
            &tr.t,
            tr.roll.iter().zip(roll).map(|(a, b)| (a - b).to_degrees()),
        ),
        eb().skip(from).sum::<f64>() / n,
    ]
}

fn one(d: &CarDraw, method: CarMethod) -> (Vec<[f64; 3]>, f64, f64, f64) {
    let nominal = CarParams::preset(d.preset).expect("preset").model();
    let truth = CarModel {
        rear_cornering: d.config.vehicle.rear_cornering_coefficient(),
        ..d.config.vehicle.model()
    };
    let ride = d.simulate(100.0, &mut |_| ()).expect("sim");
    let col = |n: &str| ride.column(n).expect(n).to_vec();
    let t = col("t");
    let beta = col("sideslip_ref");
    let acc = col("acc_long_ref");
    let v = col("speed_ref");
    let nb = beta.len();
    let slip_yaw = |gz: &[f64]| -> Vec<f64> {
        (0..nb)
            .map(|k| {
                let (a, b) = (k.saturating_sub(1), (k + 1).min(nb - 1));
                let rate = if b > a {
                    (beta[b] - beta[a]) / (t[b] - t[a])
                } else {
                    0.0
                };
                gz[k] + rate + beta[k] * acc[k] / v[k].max(1.0)
            })
            .collect()
    };
    let tu = Tuning::default();
    // The bank estimator takes the tuning's roll gradient prior (the
    // population-typical 5.5 deg/g) over the model's springs unless the
    // prior is NaN: the variants with the drawn car's roll model need that.
    let own = Tuning {
        roll_gradient_prior: f64::NAN,
        ..tu
    };
    let none = HashMap::new();
    let mut slip = HashMap::new();
    slip.insert("gyro_z", slip_yaw(&col("gyro_z")));
    let mut ideal = HashMap::new();
    ideal.insert("gyro_z", slip_yaw(&col("gyro_z_ref")));
    ideal.insert("gyro_x", col("gyro_x_ref"));
    ideal.insert("acc_y", col("acc_y_ref"));
    let off = CarModel {
        rear_cornering: 0.0,
        ..nominal
    };
    let roll_true = CarModel {
        cg_to_rear: nominal.cg_to_rear,
        rear_cornering: nominal.rear_cornering,
        ..truth
    };
    let slip_true = CarModel {
        rear_cornering: truth.rear_cornering,
        ..nominal
    };
    let fc = |f: f64| Tuning {
        roll_fc: f * tu.roll_fc,
        ..tu
    };
    let out = vec![
        err(&ride, &none, off, method, tu),
        err(&ride, &none, nominal, method, tu),
        err(&ride, &none, roll_true, method, own),
        err(&ride, &none, slip_true, method, tu),
        err(&ride, &slip, off, method, tu),
        err(
            &ride,
            &slip,
            CarModel {
                rear_cornering: 0.0,
                ..roll_true
            },
            method,
            own,
        ),
        err(
            &ride,
            &ideal,
            CarModel {
                rear_cornering: 0.0,
                ..roll_true
            },
            method,
            own,
        ),
        err(&ride, &none, nominal, method, fc(0.5)),
        err(&ride, &none, nominal, method, fc(2.0)),
        err(&ride, &none, nominal, CarMethod::Accel, tu),
    ];
    // chi_c - chi ~ road_roll_ref - body_roll_ref (roll relative to the
    // road's own bank minus the suspension's roll).
    let rr = col("road_roll_ref");
    let br = col("body_roll_ref");
    let avg = rms_from(&t, rr.iter().zip(&br).map(|(a, b)| (a - b).to_degrees()));
    let p = CarParams::preset(d.preset).expect("preset");
    (
        out,
        avg,
        d.config.vehicle.roll_gradient_deg(),
        p.roll_gradient_deg(),
    )
}

/// `fc`: as drawn with `roll_fc` times each factor; `grad`: as drawn with
/// the model's roll stiffness set to each steady roll gradient (deg/g,
/// `Kr = Ms h / k(G)` with `k` of
/// `leanest_core::observer::roll_gradient::compliance_from_gradient`, the
/// simulator's `set_roll_gradient`, for the preset's sprung mass); `kr`: as drawn with the model's rear cornering
/// coefficient set to each value (1/rad). Bank RMSE median / p95 per family.
fn sweep(n: usize, method: CarMethod, what: &str, xs: &[f64]) {
    let tu = Tuning::default();
    for fam in CAR_FAMILIES {
        let draws = tune_draws(fam, n);
        let one = |d: &CarDraw| -> Vec<f64> {
            let m = CarParams::preset(d.preset).expect("preset").model();
            let ride = d.simulate(100.0, &mut |_| ()).expect("sim");
            let none = HashMap::new();
            xs.iter()
                .map(|&x| {
                    if what == "fc" {
                        let t = Tuning {
                            roll_fc: x * tu.roll_fc,
                            ..tu
                        };
                        err(&ride, &none, m, method, t)[0]
                    } else if what == "kr" {
                        let g = CarModel {
                            rear_cornering: x,
                            ..m
                        };
                        err(&ride, &none, g, method, tu)[0]
                    } else {
                        let k = leanest_core::observer::roll_gradient::compliance_from_gradient(x);
                        let g = CarModel {
                            roll_stiffness: m.sprung_mass * m.roll_arm / k,
                            ..m
                        };
                        // NaN prior: the model's own Kr (not the typical).
                        let own = Tuning {
                            roll_gradient_prior: f64::NAN,
                            ..tu
                        };
                        err(&ride, &none, g, method, own)[0]
                    }
                })
                .collect()
        };
        let res = par_map(&draws, one);
        println!(
            "{}",
            sweep_line(fam.name, &res, |i| format!("{what} {}", xs[i]))
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(what) = args
        .first()
        .filter(|a| *a == "fc" || *a == "grad" || *a == "kr" || *a == "q")
    {
        let n = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(20);
        let method = args
            .get(2)
            .and_then(|m| CarMethod::from_name(m))
            .unwrap_or(CarMethod::Levant);
        let xs: Vec<f64> = args[3.min(args.len())..]
            .iter()
            .filter_map(|a| a.parse().ok())
            .collect();
        if what == "q" {
            gradient_fit(n, method, &xs);
        } else {
            sweep(n, method, what, &xs);
        }
        return;
    }
    let n: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(20);
    let method = args
        .get(1)
        .and_then(|m| CarMethod::from_name(m))
        .unwrap_or(CarMethod::Levant);
    let labels = [
        "no slip model",
        "as drawn",
        "roll model true",
        "slip coeff true",
        "true (v beta)'",
        "true (v beta)', roll model true",
        "and ideal IMU",
        "roll_fc x0.5",
        "roll_fc x2",
        "accel, as drawn",
    ];
    for fam in CAR_FAMILIES {
        let res = par_map(&tune_draws(fam, n), |d| one(d, method));
        println!("{} ({} draws, {}):", fam.name, res.len(), method.name());
        for (i, l) in labels.iter().enumerate() {
            let b = median(res.iter().map(|r| r.0[i][0]).collect());
            let ro = median(res.iter().map(|r| r.0[i][1]).collect());
            let bias = median(res.iter().map(|r| r.0[i][2].abs()).collect());
            println!("  {l:<32} bank RMSE {b:.3}  roll RMSE {ro:.3}  |bias| {bias:.3}");
        }
        let avg = median(res.iter().map(|r| r.1).collect());
        println!("  wheelbase-averaged bank against bank_ref: RMSE {avg:.3}");
        // Per draw, worst as drawn first: where the tail comes from.
        println!("  seed   preset       grade      payload  pace  Gd(n0)   G drawn/preset  bank RMSE as drawn / roll model true / ideal IMU, bias as drawn");
        let draws = tune_draws(fam, n);
        let mut order: Vec<usize> = (0..res.len()).collect();
        order.sort_by(|&a, &b| res[b].0[1][0].total_cmp(&res[a].0[1][0]));
        for i in order {
            let (r, d) = (&res[i], &draws[i]);
            println!(
                "  {} {:<12} {:<10} {:>5.0} kg {:.2} {:.1e}  {:.1}/{:.1}  {:.3} / {:.3} / {:.3}, {:+.3}",
                d.seed,
                d.preset,
                format!("{:?}", d.grade),
                d.payload,
                d.pace,
                d.unevenness_gd,
                r.2,
                r.3,
                r.0[1][0],
                r.0[2][0],
                r.0[6][0],
                r.0[1][2]
            );
        }
    }
}
