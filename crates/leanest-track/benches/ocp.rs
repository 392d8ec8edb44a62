//! Solve time of the optimal-control tracker against ride length (1-100 km
//! at the 0.5 m mesh) on a synthetic road of clothoid-entered corners every
//! 400 m, speed varying between 9 and 15 m/s. `cargo bench -p leanest-track
//! --bench ocp [-- KM...]` prints one line per length.

use std::time::Instant;

use leanest_track::ocp::{solve, Params, Track};

/// Corner `i` of the synthetic road: curvature (signed) of its arc.
fn corner(i: u64) -> f64 {
    let radius = 25.0 + ((i * 37) % 11) as f64 * 8.0;
    if i.is_multiple_of(2) {
        1.0 / radius
    } else {
        -1.0 / radius
    }
}

/// (curvature, slope, speed) at arc length s: 150 m straight, 25 m clothoid
/// in, 50 m arc, 25 m clothoid out, 150 m straight.
fn road(s: f64) -> (f64, f64, f64) {
    let i = (s / 400.0) as u64;
    let x = s - 400.0 * i as f64;
    let ramp = ((x - 150.0) / 25.0).clamp(0.0, 1.0) - ((x - 225.0) / 25.0).clamp(0.0, 1.0);
    let k = corner(i) * ramp;
    let v = 15.0 - 6.0 * ramp;
    (k, 0.02 * (s / 700.0).sin(), v)
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let kms = if args.is_empty() {
        vec![1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0]
    } else {
        args
    };
    // OCP_PARAMS=FILE.toml overrides the defaults (same format as --params).
    let p = match std::env::var("OCP_PARAMS") {
        Ok(path) => match std::fs::read_to_string(&path)
            .map_err(|e| e.to_string())
            .and_then(|t| Params::from_toml(&t).map_err(|e| e.to_string()))
        {
            Ok(p) => p,
            Err(e) => {
                eprintln!("{path}: {e}");
                return;
            }
        },
        Err(_) => Params::default(),
    };
    println!("| km | nodes | iterations | solve s | s per km | KKT residual |");
    println!("|---:|---:|---:|---:|---:|---:|");
    for km in kms {
        let track = match Track::sample(km * 1000.0, 0.5, road) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("{e}");
                continue;
            }
        };
        let t0 = Instant::now();
        let result = solve(&track, &p, &mut |_, _| {});
        let dt = t0.elapsed().as_secs_f64();
        match result {
            Ok(sol) => println!(
                "| {km} | {} | {} | {dt:.3} | {:.3} | {:.2e} |",
                track.curvature.len(),
                sol.convergence.iterations,
                dt / km,
                sol.convergence.kkt_residual
            ),
            Err(e) => println!(
                "| {km} | {} | - | {dt:.3} | - | {e} |",
                track.curvature.len()
            ),
        }
    }
}
