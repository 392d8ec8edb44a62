//! The Whipple-Carvallo benchmark bicycle's eigenvalues over speed
//! (Meijaard et al. 2007): where weave and capsize change stability.
//!
//! ```sh
//! cargo run --release -p leanest --example whipple_sweep
//! ```

use leanest::sim::whipple::{eigen_table, BenchmarkParams, LinearModel};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = LinearModel::from_params(&BenchmarkParams::default())?;
    let speeds: Vec<f64> = (0..=20).map(|i| 0.5 * i as f64).collect();
    println!("speed m/s  real parts of the four eigenvalues, 1/s");
    for row in eigen_table(&model, &speeds) {
        let re: Vec<String> = row
            .eigenvalues
            .iter()
            .map(|e| format!("{:8.3}", e.re))
            .collect();
        println!("{:9.1}  {}", row.speed, re.join(" "));
    }
    // The paper's table 2: weave 4.292 m/s, capsize 6.024 m/s.
    let (weave, capsize) = (model.weave_speed()?, model.capsize_speed()?);
    println!("self-stable from {weave:.4} m/s (weave) to {capsize:.4} m/s (capsize)");
    assert!((weave - 4.2924).abs() < 1e-3 && (capsize - 6.0243).abs() < 1e-3);
    Ok(())
}
