//! The antenna relation of `leanest_track::antenna` against the simulator,
//! whose receiver sits on the leaning bike (0.3 m ahead of the rear contact
//! point, 0.9 m up) and reports the antenna's velocity with white noise
//! `speed_sigma` per axis.
//!
//! At every fix the course error against the path's heading at the instant
//! the fix describes is `atan2(w, u)` (module docs) plus the receiver's
//! noise, about `speed_sigma / v` rad. With the true curvature, lean and
//! lean rate, taking the relation out must leave just that noise.

use leanest_core::kinematics::wrap_pi;
use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_sim::scenario::find;
use leanest_track::antenna::{path_velocity, AntennaMount};

#[test]
fn the_relation_explains_the_simulated_course_error() {
    let sc = find("bicycle-criterium").expect("scenario");
    let cfg = SimConfig::for_scenario(sc);
    let rate = 100.0;
    let sim = simulate(sc, &cfg, 4, rate, &mut |_| {}).expect("simulate");
    let c = |n: &str| sim.column(n).expect("column");
    let (course, gs) = (c("course"), c("gnss_speed"));
    let (pn, pe) = (c("pos_n_ref"), c("pos_e_ref"));
    let (roll, k, v) = (c("roll_ref"), c("curvature_ref"), c("speed_ref"));
    let arm = cfg.sensors.mount.gnss_lever_arm;
    let mount = AntennaMount {
        ahead: arm[0],
        height: -arm[2],
    };
    let lag = (cfg.sensors.gnss.latency * rate).round() as usize;
    let (mut raw, mut fixed, mut noise) = (Vec::new(), Vec::new(), Vec::new());
    for i in (0..course.len()).filter(|&i| course[i].is_finite()) {
        let j = i.saturating_sub(lag);
        if j < 1 || j + 1 >= course.len() || v[j] < 3.0 {
            continue;
        }
        // The path's heading and the lean rate by central differences.
        let heading = (pe[j + 1] - pe[j - 1]).atan2(pn[j + 1] - pn[j - 1]);
        let rate_j = (roll[j + 1] - roll[j - 1]) * rate / 2.0;
        let (theta, _) = path_velocity(course[i], gs[i], k[j], roll[j], rate_j, &mount);
        raw.push(wrap_pi(course[i] - heading));
        fixed.push(wrap_pi(theta - heading));
        noise.push(cfg.sensors.gnss.speed_sigma / v[j]);
    }
    let rms = |x: &[f64]| (x.iter().map(|e| e * e).sum::<f64>() / x.len() as f64).sqrt();
    let (r, f, n) = (rms(&raw), rms(&fixed), rms(&noise));
    eprintln!(
        "{} fixes: course error {:.2} deg, corrected {:.2} deg, receiver noise {:.2} deg",
        raw.len(),
        r.to_degrees(),
        f.to_degrees(),
        n.to_degrees()
    );
    assert!(raw.len() > 300);
    // What is left is the receiver's noise: the RMS of ~380 draws is within
    // 12 % of its sigma (3 standard errors of 1 / sqrt(2 * 380) = 3.6 %).
    assert!((f / n - 1.0).abs() < 0.12, "corrected {f} vs noise {n}");
    assert!(r > 1.3 * f, "raw {r} vs corrected {f}");
}
