//! A ride file (FIT, GPX, TCX, ...) through the GPS estimator to Parquet.
//!
//! ```sh
//! cargo run --release -p leanest --example fit_to_parquet -- RIDE.fit OUT.parquet
//! ```
//!
//! Reads the ride, estimates roll and road-plane accelerations with the
//! defaults (the bike-rider optimal control on a road bike), and writes
//! one row per fix with the method and its parameters in the file's
//! footer.

use leanest::io::log::Metadata;
use leanest::prelude::*;
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (Some(input), Some(output)) = (args.next(), args.next()) else {
        return Err("usage: fit_to_parquet RIDE OUT.parquet".into());
    };
    let ride = read_ride(Path::new(&input))?;
    let opts = GpsOptions::default();
    let est = leanest::gps::estimate(&ride, &opts)?;
    for w in &est.warnings {
        eprintln!("warning: {w}");
    }

    // One row per fix, every column in SI units (angles in rad); `t` from
    // the first fix, `t_log` the file's clock; `source`: 2 = the optimal
    // control gave the roll, 1 = the steady fallback, 0 = standing.
    let log = leanest::gps::to_log(&est, ride.time_origin, &input)?;
    let meta = Metadata::new()
        .method(format!("{:?}", opts.method).to_lowercase())
        .param("mesh", opts.mesh);
    log.write_path_with(&output, &meta)?;
    let s = &est.summary;
    println!(
        "{input}: {} fixes, {:.1} km moving, OCP on {:.1} % of it -> {output}",
        s.fixes,
        s.moving_distance / 1000.0,
        100.0 * s.ocp_coverage
    );
    Ok(())
}
