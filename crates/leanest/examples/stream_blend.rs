//! Stream the blended roll estimator over a canonical CSV log, one sample
//! at a time, as firmware would.
//!
//! ```sh
//! cargo run --release -p leanest --example stream_blend [LOG.csv]
//! ```
//!
//! With no file it simulates the `motorcycle-city` scenario at 100 Hz,
//! writes it to a CSV in the system's temporary folder and streams that.
//! Where the log carries the truth (`roll_ref`), the RMSE is printed.

use leanest::core::kinematics::Body;
use leanest::core::roll::{BlendConfig, BlendedRoll, ImuSample, RollEstimator};
use leanest::io::log::{ColumnMapping, Log};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = match std::env::args().nth(1) {
        Some(p) => PathBuf::from(p),
        None => simulated_csv()?,
    };
    let log = Log::read_path(&path, &ColumnMapping::identity())?;
    let column = |name: &str| log.column(name);
    let gyro_x = column("gyro_x").ok_or("the log has no gyro_x")?;
    let (gyro_y, gyro_z, speed) = (column("gyro_y"), column("gyro_z"), column("speed"));
    let acc = [column("acc_x"), column("acc_y"), column("acc_z")];
    let at = |c: Option<&[f64]>, i: usize| c.map(|c| c[i]).filter(|v| !v.is_nan());

    let mut est = BlendedRoll::new(BlendConfig::default());
    let (t, truth) = (log.t(), column("roll_ref"));
    let (mut sq, mut n) = (0.0, 0usize);
    for i in 0..log.len() {
        let dt = if i == 0 { 0.0 } else { t[i] - t[i - 1] };
        let acc = match acc.map(|c| at(c, i)) {
            [Some(x), Some(y), Some(z)] => Some(Body { x, y, z }),
            _ => None,
        };
        let sample = ImuSample {
            dt,
            gyro_x: gyro_x[i],
            gyro_y: at(gyro_y, i),
            gyro_z: at(gyro_z, i),
            acc,
            speed: at(speed, i),
            ..ImuSample::default()
        };
        let roll = est.update(&sample).roll;
        if i % 1000 == 0 {
            println!("t {:7.2} s  roll {:6.1} deg", t[i], roll.to_degrees());
        }
        // Score after the first 20 s, once the gyro calibration has settled.
        if let Some(r) = truth.map(|c| c[i]).filter(|_| t[i] - t[0] > 20.0) {
            sq += (roll - r).powi(2);
            n += 1;
        }
    }
    if n > 0 {
        println!(
            "{}: {} samples, roll RMSE {:.2} deg against roll_ref",
            path.display(),
            log.len(),
            (sq / n as f64).sqrt().to_degrees()
        );
    }
    Ok(())
}

/// The `motorcycle-city` scenario at 100 Hz, written as a canonical CSV.
fn simulated_csv() -> Result<PathBuf, Box<dyn std::error::Error>> {
    use leanest::sim::{config::SimConfig, ride::simulate, scenario};
    let sc = scenario::find("motorcycle-city").ok_or("no motorcycle-city scenario")?;
    let ride = simulate(sc, &SimConfig::for_scenario(sc), 1, 100.0, &mut |_| {})?;
    let log = Log::from_columns("motorcycle-city", ride.names, ride.columns)?;
    let path = std::env::temp_dir().join("leanest-example-motorcycle-city.csv");
    log.write_path(&path)?;
    Ok(path)
}
