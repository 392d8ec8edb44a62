//! Re-check a default on the `tune` half against alternatives (issue 20:
//! every default is chosen on `tune` only, never on `test`).
//!
//! ```sh
//! cargo run --release -p leanest-eval --example tune_check -- car [DRAWS]
//! cargo run --release -p leanest-eval --example tune_check -- imu [DRAWS]
//! ```
//!
//! `car`: the observers' `slope_rate` and `slope_accel` bounds at their
//! defaults and at half and twice them. `imu`: the frequency split's
//! cut-off `fc` of the blend and the speed method at the default and two
//! alternatives. Prints the median / p95 over each family's draws of the
//! slope / roll RMSE, one line per variant.

use leanest_core::observer::Tuning;
use leanest_eval::bench::split::{car, imu, Split, SplitOptions, SplitReport};
use leanest_pipeline::imu_pipeline::{EstimatorOptions, ImuMethod};

fn print(label: &str, r: &SplitReport, metric: &str) {
    let mut line = format!("{label:<20}");
    for s in r.summary.iter().filter(|s| s.metric == metric) {
        line += &format!(
            " {} {}: {:.3} / {:.3} |",
            s.family, s.method, s.spread.median, s.spread.p95
        );
    }
    println!("{line}");
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let system = args.first().map(String::as_str).unwrap_or("car");
    let draws: usize = args.get(1).map(|d| d.parse()).transpose()?.unwrap_or(20);
    let opts = SplitOptions::new(Split::Tune, draws);
    let quiet = |_: usize, _: usize, _: &str| {};
    match system {
        "car" => {
            let d = Tuning::default();
            let variants = [
                ("default", d),
                (
                    "slope_rate x0.5",
                    Tuning {
                        slope_rate: 0.5 * d.slope_rate,
                        ..d
                    },
                ),
                (
                    "slope_rate x2",
                    Tuning {
                        slope_rate: 2.0 * d.slope_rate,
                        ..d
                    },
                ),
                (
                    "slope_accel x0.5",
                    Tuning {
                        slope_accel: 0.5 * d.slope_accel,
                        ..d
                    },
                ),
                (
                    "slope_accel x2",
                    Tuning {
                        slope_accel: 2.0 * d.slope_accel,
                        ..d
                    },
                ),
            ];
            for (label, t) in variants {
                let r = car::run_tuned(&opts, t, &quiet)?;
                print(label, &r, "slope_rmse_deg");
            }
        }
        "imu" => {
            for fc in [0.1, 0.15, 0.25] {
                let make = move |_w| {
                    [("blend", ImuMethod::Blend), ("speed", ImuMethod::Speed)]
                        .into_iter()
                        .map(|(l, m)| {
                            (
                                l,
                                EstimatorOptions {
                                    method: m,
                                    fc_hz: fc,
                                    ..EstimatorOptions::default()
                                },
                            )
                        })
                        .collect()
                };
                let r = imu::run_entries(&opts, &make, &quiet)?;
                print(&format!("fc {fc} Hz"), &r, "roll_rmse_deg");
            }
        }
        other => return Err(format!("unknown system {other} (car or imu)").into()),
    }
    Ok(())
}
