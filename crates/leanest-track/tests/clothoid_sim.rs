//! Accuracy of both spline fits on the simulated `bicycle-criterium`
//! (1 Hz GNSS, ~1.5 m time-correlated errors): curvature RMSE against the
//! simulator's truth, and fit residuals. This is the benchmark that picks
//! the default method.

use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_track::clothoid::{ClothoidSpline, FitMethod, SmoothConfig};
use leanest_track::ride::{Ride, RideRecord};

struct Case {
    points: Vec<[f64; 2]>,
    kappa: Vec<f64>,
}

fn criterium(seed: u64) -> Case {
    let scn = leanest_sim::scenario::find("bicycle-criterium").expect("scenario");
    let cfg = SimConfig::for_scenario(scn);
    let sim = simulate(scn, &cfg, seed, 1.0, &mut |_| {}).expect("simulate");
    let (t, lat, lon) = (
        sim.column("t").unwrap(),
        sim.column("lat").unwrap(),
        sim.column("lon").unwrap(),
    );
    let kref = sim.column("curvature_ref").unwrap();
    let mut recs = Vec::new();
    let mut kappa = Vec::new();
    for i in 0..sim.len() {
        if lat[i].is_finite() && lon[i].is_finite() {
            recs.push(RideRecord::at(t[i], lat[i], lon[i]));
            kappa.push(kref[i]);
        }
    }
    let ride = Ride::from_records("sim", recs, vec![]).expect("ride");
    assert_eq!(
        ride.records.len(),
        kappa.len(),
        "no fix dropped: {:?}",
        ride.repairs
    );
    let track = leanest_track::plane::local_track(&ride);
    Case {
        points: track.points,
        kappa,
    }
}

/// Curvature RMSE at the fixes (away from the ends, where either fit has
/// only one-sided data) and the residual RMS.
fn score(case: &Case, method: FitMethod) -> (f64, f64, ClothoidSpline) {
    let sp = ClothoidSpline::fit(&case.points, method).expect("fit");
    let n = case.points.len();
    let (a, b) = (n / 50, n - n / 50);
    let se: f64 = (a..b)
        .map(|i| (sp.curvature(sp.fix_s()[i]) - case.kappa[i]).powi(2))
        .sum();
    ((se / (b - a) as f64).sqrt(), sp.residual_rms(), sp)
}

#[test]
fn smoothing_beats_interpolation_on_the_criterium() {
    let mut report = Vec::new();
    for seed in [1u64, 2] {
        let case = criterium(seed);
        let kr = (case.kappa.iter().map(|k| k * k).sum::<f64>() / case.kappa.len() as f64).sqrt();
        let (ki, ri, _) = score(&case, FitMethod::interpolate());
        let (ks, rs, sp) = score(&case, FitMethod::smooth());
        eprintln!(
            "seed {seed}: {} fixes, RMS true curvature {kr:.5} 1/m; curvature RMSE interpolate {ki:.5}, smooth {ks:.5} 1/m; residual RMS interpolate {ri:.3} m, smooth {rs:.3} m; {} iterations, max gap {:.2e} m",
            case.points.len(), sp.iterations(), sp.max_gap()
        );
        report.push((ki, ks, rs));
        // The smoothing fit must beat interpolation clearly and get the
        // curvature error under half the curvature signal. Residuals stay well
        // below the 1.5 m error level because the errors are time-correlated
        // (a slowly wandering offset looks like road, and no fit can see it).
        assert!(ks < 0.5 * ki, "smooth {ks} vs interpolate {ki}");
        assert!(ks < 0.5 * kr, "smooth {ks} vs signal {kr}");
        assert!(rs < 3.0, "residual {rs}");
        assert!(sp.max_gap() < 1e-2);
    }
    let _ = report;
}

/// Sweep of the smoothing parameters (run with `--ignored --nocapture`).
#[test]
#[ignore]
fn lambda_sweep() {
    let case = criterium(1);
    for h in [5.0, 10.0] {
        for lambda in [1e1, 1e2, 3e2, 1e3, 3e3] {
            let m = FitMethod::Smooth(SmoothConfig {
                knot_spacing: h,
                lambda,
                ..SmoothConfig::default()
            });
            let (k, r, sp) = score(&case, m);
            eprintln!(
                "h {h:>4} lambda {lambda:>8.0e}: curvature RMSE {k:.5}, residual {r:.3}, iters {}",
                sp.iterations()
            );
        }
    }
}
