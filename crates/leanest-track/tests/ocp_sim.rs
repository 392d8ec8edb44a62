//! The OCP pipeline on simulated bicycle rides: it converges with the
//! default parameters, and a told antenna mount is taken out of the courses.

mod common;

use common::{rmse, sim_ride, steady_on};
use leanest_track::ocp::Params;

/// With the default parameters (the paper's, but 10 kW braking; no
/// pedalling above 15 degrees) the tracker converges on both simulated
/// bicycle rides (the accuracy is `leanest bench gps`'s business).
#[test]
fn converges_on_the_bicycle_scenarios() {
    use leanest_track::clothoid::{CourseFitConfig, FitMethod};
    use leanest_track::ocp::pipeline::{estimate_with_courses, Courses, GpsMethod};
    let mut failed = Vec::new();
    for name in ["bicycle-descent", "bicycle-criterium"] {
        let sr = sim_ride(name, 1);
        let courses = Courses {
            course: &sr.course,
            config: CourseFitConfig {
                speed_sigma: sr.speed_sigma,
                ..CourseFitConfig::default()
            },
        };
        let p = Params::default();
        let t0 = std::time::Instant::now();
        let est = estimate_with_courses(
            &sr.ride,
            courses,
            GpsMethod::Ocp,
            FitMethod::default(),
            0.5,
            &p,
            &mut |_, _| {},
        )
        .expect("estimate");
        let secs = t0.elapsed().as_secs_f64();
        let conv = est.convergence.expect("ocp report");
        let g = leanest_core::G;
        eprintln!(
            "{name}: {} iterations, converged {}, KKT {:.2e}, {secs:.2} s; roll RMSE ocp {:.2} steady {:.2} deg; acc_long {:.3} g, acc_lat ocp {:.3} steady {:.3} g; warnings {:?}",
            conv.iterations, conv.converged, conv.kkt_residual,
            rmse(&est.roll, &sr.roll).to_degrees(), rmse(&est.roll_steady, &sr.roll).to_degrees(),
            rmse(&est.acc_long, &sr.acc_long) / g,
            rmse(&est.acc_lat, &sr.acc_lat) / g,
            rmse(&est.speed.iter().zip(&est.curvature).map(|(v, k)| v * v * k).collect::<Vec<_>>(), &sr.acc_lat) / g,
            est.warnings
        );
        if !conv.converged {
            failed.push(format!("{name}: {conv:?}"));
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}

/// The simulated receiver sits 0.3 m ahead of the rear contact point and
/// 0.9 m up: in a corner it runs on the inside and its course leads the
/// road's by `ahead k`. Told the mount, the pipeline takes that out of the
/// courses and speeds, and the steady lateral acceleration (the road's
/// `v^2 k`) comes closer to the truth on the descent.
#[test]
fn the_antenna_mount_is_taken_out_of_the_courses() {
    let sr = sim_ride("bicycle-descent", 4);
    let plain = steady_on(&sr, (0.0, 0.0), true, 0.0).expect("estimate");
    let told = steady_on(&sr, (0.3, 0.9), true, 0.0).expect("estimate");
    let g = leanest_core::G;
    let (a, b) = (
        rmse(&plain.acc_lat, &sr.acc_lat) / g,
        rmse(&told.acc_lat, &sr.acc_lat) / g,
    );
    eprintln!("descent seed 4 steady acc_lat RMSE: {a:.4} g, antenna told {b:.4} g");
    assert!(b < a, "{a} -> {b}");
    // A mount off the bike is refused, naming the antenna.
    let err = steady_on(&sr, (0.0, -1.0), true, 0.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("antenna height"), "{err}");
}
