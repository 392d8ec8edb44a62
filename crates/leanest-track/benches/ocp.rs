//! Solve time of the optimal-control tracker against ride length (1-100 km
//! at the 0.5 m mesh) on [`Track::synthetic`]. `cargo bench -p leanest-track
//! --bench ocp [-- KM...]` prints one line per length; `OCP_PARAMS=FILE.toml`
//! overrides the defaults (same format as `--params`).

use std::time::Instant;

use leanest_track::ocp::{solve, Params, Track};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let kms = if args.is_empty() {
        vec![1.0, 3.0, 10.0, 30.0, 100.0]
    } else {
        args
    };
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
        let track = match Track::synthetic(km * 1000.0, 0.5) {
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
