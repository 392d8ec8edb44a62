//! A car's road slope and bank by the default sliding-mode observer, on a
//! simulated drive, scored against the simulator's truth.
//!
//! ```sh
//! cargo run --release -p leanest --example car_observer
//! ```

use leanest::io::log::Log;
use leanest::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The hilly drive at 100 Hz, seed 1: wheel speeds, drive torque, IMU,
    // and the truth beside them (`slope_ref`, `bank_ref`).
    let ride = leanest::sim::car::simulate_named("car-hills", None, 1, 100.0, &mut |_| {})?;
    let log = Log::from_columns("car-hills", ride.names, ride.columns)?;

    let opts = CarOptions::default();
    let est = leanest::car::estimate(&log, &opts)?;
    let trace = &est.trace;

    let rmse = |est: &[f64], truth: &str| -> Result<f64, Box<dyn std::error::Error>> {
        let truth = log
            .column(truth)
            .ok_or(format!("the ride has no {truth}"))?;
        let (sq, n) = est
            .iter()
            .zip(truth)
            .zip(&trace.valid)
            .filter(|((e, r), &ok)| ok > 0.5 && e.is_finite() && r.is_finite())
            .fold((0.0, 0usize), |(s, n), ((e, r), _)| {
                (s + (e - r).powi(2), n + 1)
            });
        Ok((sq / n.max(1) as f64).sqrt().to_degrees())
    };
    println!(
        "car-hills, {:?} observer: slope RMSE {:.2} deg, bank RMSE {:.2} deg over {:.0} s",
        opts.method,
        rmse(&trace.slope, "slope_ref")?,
        rmse(&trace.bank, "bank_ref")?,
        trace.t.last().copied().unwrap_or(0.0) - trace.t.first().copied().unwrap_or(0.0),
    );
    Ok(())
}
