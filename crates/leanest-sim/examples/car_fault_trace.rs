//! Trace a car observer's cascade through the fault ride of the
//! `car_physics` fault test (`car-hills` seed 1 with a hard brake at 40 s
//! and a hard launch at 70 s): slope, validity, wheel status, torque
//! calibration and its covariance.
//!
//! `cargo run --release -p leanest-sim --example car_fault_trace -- smo [cal|slip|both|none] [t0 t1 step]`

use leanest_core::observer::{
    CarColumns, CarMethod, CarObserver, TorqueCalTuning, Tuning, DEFAULT_SLIP_STIFFNESS,
};
use leanest_sim::car::{simulate_named, CarParams};

/// The `car_physics` fault tests' faults.
const FAULTS: &str = include_str!("../tests/data/car_faults.toml");

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let method = CarMethod::from_name(args.first().map_or("smo", |s| s)).expect("method");
    let mode = args.get(1).map_or("both", |s| s.as_str());
    let num = |i: usize, d: f64| args.get(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (t0, t1, step) = (num(2, 65.0), num(3, 80.0), num(4, 0.25));
    let faults = if args.get(5).map(String::as_str) == Some("clean") {
        None
    } else {
        Some(FAULTS)
    };
    let tuning = Tuning {
        torque_cal: matches!(mode, "cal" | "both").then(TorqueCalTuning::default),
        slip_stiffness: if matches!(mode, "slip" | "both") {
            DEFAULT_SLIP_STIFFNESS
        } else {
            0.0
        },
        ..Tuning::default()
    };
    let ride = simulate_named("car-hills", faults, 1, 100.0, &mut |_| {}).expect("ride");
    let col = |n: &str| ride.column(n).expect(n).to_vec();
    let t = col("t");
    let tq = col("drive_torque");
    let cols = CarColumns::from_fn(&|n| ride.column(n)).expect("car columns");
    let (sref, vref) = (col("slope_ref"), col("speed_ref"));
    let mut obs = CarObserver::new(CarParams::bmw_320i().model(), method, tuning);
    let mut next = t0;
    println!("t slope ref err valid status v v_ref accel torque a c sa sc");
    for k in 0..t.len() {
        let dt = if k == 0 { 0.0 } else { t[k] - t[k - 1] };
        let s = cols.sample(k);
        let e = obs.update(&s, dt);
        if t[k] + 1e-9 >= next && t[k] <= t1 {
            next += step;
            let (a, c, sa, sc) = obs.torque_calibration().map_or((1.0, 0.0, 0.0, 0.0), |c| {
                let (a, c0) = c.params();
                let p = c.covariance();
                (a, c0, p[0][0].sqrt(), p[1][1].sqrt())
            });
            println!(
                "{:6.2} {:7.3} {:7.3} {:6.3} {} {:?} {:6.2} {:6.2} {:6.2} {:7.0} {:.4} {:.4} {:.4} {:.4}",
                t[k],
                e.slope.to_degrees(),
                sref[k].to_degrees(),
                (e.slope - sref[k]).to_degrees(),
                e.valid as u8,
                e.status,
                e.speed,
                vref[k],
                e.accel,
                tq[k],
                a,
                c,
                sa,
                sc
            );
        }
    }
}
