//! Accuracy of both spline fits on the simulated `bicycle-criterium`
//! (1 Hz GNSS, ~1.5 m time-correlated errors): curvature RMSE against the
//! simulator's truth, and fit residuals. This is the benchmark that picks
//! the default method.

use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_track::clothoid::{
    ClothoidSpline, CourseCurvature, CourseFitConfig, FitMethod, SmoothConfig,
};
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
        assert!(sp.converged(), "smoothing fit hit its cap");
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

/// Error budget of the roll (run with `--ignored --nocapture`): see the
/// brief's step 1.
#[test]
#[ignore]
fn roll_error_budget() {
    for name in ["bicycle-descent", "bicycle-criterium"] {
        let scn = leanest_sim::scenario::find(name).expect("scenario");
        let cfg = SimConfig::for_scenario(scn);
        let lag = (cfg.sensors.gnss.latency * 10.0).round() as usize;
        let sim = simulate(scn, &cfg, 1, 10.0, &mut |_| {}).expect("simulate");
        let c = |n: &str| sim.column(n).unwrap();
        let (t, lat, lon, gs, course) = (c("t"), c("lat"), c("lon"), c("gnss_speed"), c("course"));
        let (roll, v, k) = (c("roll_ref"), c("speed_ref"), c("curvature_ref"));
        let rows: Vec<usize> = (0..t.len())
            .filter(|&i| lat[i].is_finite() && i >= lag)
            .collect();
        let recs = rows
            .iter()
            .map(|&i| RideRecord::at(t[i], lat[i], lon[i]))
            .collect();
        let ride = Ride::from_records("sim", recs, vec![]).expect("ride");
        let pts = leanest_track::plane::local_track(&ride).points;
        let sp = ClothoidSpline::fit(&pts, FitMethod::smooth()).expect("fit");
        let g = leanest_core::G;
        let st = |v: f64, k: f64| (v * v * k / g).atan();
        let rms = |f: &dyn Fn(usize, usize) -> f64| {
            let n = rows.len();
            let (a, b) = (n / 50, n - n / 50);
            ((a..b).map(|j| f(j, rows[j]).powi(2)).sum::<f64>() / (b - a) as f64).sqrt()
        };
        // Course-rate curvature: local regression of the unwrapped course on s over +-m fixes.
        let mut th: Vec<f64> = rows.iter().map(|&i| course[i]).collect();
        for j in 1..th.len() {
            th[j] = th[j - 1] + leanest_core::kinematics::wrap_pi(th[j] - th[j - 1]);
        }
        let sfix = sp.fix_s();
        let kc = |j: usize, m: usize| {
            let (a, b) = (j.saturating_sub(m), (j + m).min(th.len() - 1));
            let n = (b - a + 1) as f64;
            let ms = (a..=b).map(|q| sfix[q]).sum::<f64>() / n;
            let mt = (a..=b).map(|q| th[q]).sum::<f64>() / n;
            let sxy: f64 = (a..=b).map(|q| (sfix[q] - ms) * (th[q] - mt)).sum();
            let sxx: f64 = (a..=b).map(|q| (sfix[q] - ms).powi(2)).sum();
            if sxx > 0.0 {
                sxy / sxx
            } else {
                0.0
            }
        };
        let d = |_j: usize, i: usize| i - lag;
        eprintln!("{name}: {} fixes, latency {lag} rows", rows.len());
        eprintln!(
            "  roll RMS            {:.2} deg",
            rms(&|_, i| roll[i]).to_degrees()
        );
        eprintln!(
            "  model  (truth v,k)  {:.2} deg",
            rms(&|_, i| roll[i] - st(v[i], k[i])).to_degrees()
        );
        let ay = c("acc_lat_ref");
        eprintln!(
            "  truth roll vs atan(acc_lat_ref/g) {:.2} deg, vs acc_lat_ref/g (linear) {:.2} deg",
            rms(&|_, i| roll[i] - (ay[i] / g).atan()).to_degrees(),
            rms(&|_, i| roll[i] - ay[i] / g).to_degrees()
        );
        // Bounded pendulum response: two-sided exponential kernel, tau = sqrt(Ix/(m h g)).
        let tau = (77.0f64 / (85.0 * 9.81)).sqrt();
        let pend = |i: usize| {
            let (mut num, mut den) = (0.0, 0.0);
            let a = i.saturating_sub(30);
            for (q, aq) in ay.iter().enumerate().take((i + 30).min(ay.len())).skip(a) {
                let w = (-((q as f64 - i as f64).abs() * 0.1) / tau).exp();
                num += w * (aq / g).atan();
                den += w;
            }
            num / den
        };
        eprintln!(
            "  truth roll vs pendulum-smoothed atan(ay/g) {:.2} deg",
            rms(&|_, i| roll[i] - pend(i)).to_degrees()
        );
        // Both read the rider's 0.15 s lead ahead (1.5 rows at 10 Hz).
        let led = |f: &dyn Fn(usize) -> f64, i: usize| 0.5 * (f(i + 1) + f(i + 2));
        eprintln!(
            "  led 0.15 s: truth roll vs atan(ay/g) {:.2} deg, vs pendulum {:.2} deg",
            rms(&|_, i| roll[i] - led(&|q| (ay[q] / g).atan(), i)).to_degrees(),
            rms(&|_, i| roll[i] - led(&pend, i)).to_degrees()
        );
        eprintln!(
            "  truth ay vs v^2 k (truth) {:.3} g",
            rms(&|_, i| ay[i] - v[i] * v[i] * k[i]) / g
        );
        eprintln!(
            "  latency: roll(t) vs roll(t-lat) {:.2} deg",
            rms(&|_, i| roll[i] - roll[i - lag]).to_degrees()
        );
        let ksp = |j: usize| sp.curvature(sfix[j]);
        eprintln!(
            "  kappa RMSE spline   {:.5} 1/m (truth k RMS {:.5})",
            rms(&|j, i| ksp(j) - k[d(j, i)]),
            rms(&|_, i| k[i])
        );
        eprintln!(
            "  spline k, true v (described instant) {:.2} deg",
            rms(&|j, i| roll[d(j, i)] - st(v[d(j, i)], ksp(j))).to_degrees()
        );
        eprintln!(
            "  spline k, gnss v (described instant) {:.2} deg",
            rms(&|j, i| roll[d(j, i)] - st(gs[i], ksp(j))).to_degrees()
        );
        eprintln!(
            "  spline k, gnss v (fix time)          {:.2} deg",
            rms(&|j, i| roll[i] - st(gs[i], ksp(j))).to_degrees()
        );
        eprintln!(
            "  speed: gnss vs true v RMSE {:.3} m/s",
            rms(&|_, i| gs[i] - v[d(0, i)])
        );
        eprintln!(
            "  smooth fit: {} iterations, converged {}",
            sp.iterations(),
            sp.converged()
        );
        let sv = cfg.sensors.gnss.speed_sigma;
        let cs: Vec<f64> = rows.iter().map(|&i| course[i]).collect();
        let vs: Vec<f64> = rows.iter().map(|&i| gs[i]).collect();
        for h in [2.0, 4.0, 8.0] {
            for lambda in [1e1, 3e1, 1e2, CourseFitConfig::default().lambda] {
                let cc = CourseFitConfig {
                    knot_spacing: h,
                    lambda,
                    speed_sigma: sv,
                    ..CourseFitConfig::default()
                };
                let kf = CourseCurvature::fit(sfix, &cs, &vs, &cc, 0.0).expect("course fit");
                let k2 = |j: usize| kf.curvature(sfix[j]);
                eprintln!("  course fit h {h} lambda {lambda:e}: kappa RMSE {:.5}, roll (gnss v, described) {:.2} deg, (true v) {:.2}",
                    rms(&|j, i| k2(j) - k[d(j, i)]),
                    rms(&|j, i| roll[d(j, i)] - st(gs[i], k2(j))).to_degrees(),
                    rms(&|j, i| roll[d(j, i)] - st(v[d(j,i)], k2(j))).to_degrees());
            }
        }
        for m in [1usize, 2] {
            eprintln!(
                "  course-rate k (+-{m}): kappa RMSE {:.5}, roll (gnss v, described) {:.2} deg",
                rms(&|j, i| kc(j, m) - k[d(j, i)]),
                rms(&|j, i| roll[d(j, i)] - st(gs[i], kc(j, m))).to_degrees()
            );
        }
    }
}
