//! End to end: simulate a car ride, write it as a canonical log, run
//! `leanest estimate car` on it, and check the output.

use leanest_io::log::Log;
use std::path::PathBuf;
use std::process::Command;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("leanest-car-cli-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn write_ride(name: &str, path: &PathBuf) {
    let ride =
        leanest_sim::car::simulate_named(name, None, 1, 100.0, &mut |_| {}).expect("simulate");
    let log = Log::from_columns("ride", ride.names.clone(), ride.columns.clone()).expect("log");
    log.write_path(path).expect("write");
}

#[test]
fn estimate_car_writes_slope_and_bank_for_every_method() {
    let d = dir("methods");
    let ride = d.join("hills.csv");
    write_ride("car-hills", &ride);
    for m in ["smo", "super-twisting", "levant", "accel", "kalman"] {
        let out = d.join(format!("est-{m}.csv"));
        let status = Command::new(env!("CARGO_BIN_EXE_leanest"))
            .args(["--quiet", "estimate", "car"])
            .arg(&ride)
            .arg("-o")
            .arg(&out)
            .args(["--method", m])
            .status()
            .expect("run leanest");
        assert!(status.success(), "{m}");
        let est = Log::read_path(&out, &leanest_io::log::ColumnMapping::identity()).expect("read");
        for c in ["t", "slope", "bank", "speed", "accel", "fx", "valid"] {
            assert!(est.has(c), "{m}: no column {c}");
        }
        let slope = est.column("slope").expect("slope");
        assert!(slope.iter().all(|v| v.is_finite()), "{m}: NaN slope");
    }
    if std::env::var_os("LEANEST_KEEP").is_none() {
        let _ = std::fs::remove_dir_all(&d);
    } else {
        eprintln!("kept {}", d.display());
    }
}

#[test]
fn faulty_wheel_speeds_give_finite_estimates_flagged_invalid() {
    // FL missing (empty cells) 25-27 s, a hard brake that locks the wheels
    // 40-41 s: the estimate holds (finite), says so (valid = 0), recovers.
    let faults = "[[faults.dropouts]]\nwheel = 0\nstart = 25.0\nduration = 2.0\nnan = true\n\
                  [[faults.torque]]\nstart = 40.0\nduration = 1.0\ntorque = -9000.0\n";
    let d = dir("faults");
    let path = d.join("hills-faults.csv");
    let ride = leanest_sim::car::simulate_named("car-hills", Some(faults), 1, 100.0, &mut |_| {})
        .expect("simulate");
    let log = Log::from_columns("ride", ride.names.clone(), ride.columns.clone()).expect("log");
    log.write_path(&path).expect("write");
    for m in ["smo", "super-twisting", "levant", "accel", "kalman"] {
        let out = d.join(format!("est-{m}.csv"));
        let status = Command::new(env!("CARGO_BIN_EXE_leanest"))
            .args(["--quiet", "estimate", "car"])
            .arg(&path)
            .arg("-o")
            .arg(&out)
            .args(["--method", m])
            .status()
            .expect("run leanest");
        assert!(status.success(), "{m}");
        let est = Log::read_path(&out, &leanest_io::log::ColumnMapping::identity()).expect("read");
        let (t, slope, valid) = (
            est.column("t").expect("t"),
            est.column("slope").expect("slope"),
            est.column("valid").expect("valid"),
        );
        assert!(slope.iter().all(|v| v.is_finite()), "{m}: NaN slope");
        let at = |a: f64, b: f64| {
            t.iter()
                .zip(valid)
                .filter(|(t, _)| **t >= a && **t < b)
                .map(|(_, v)| *v)
                .collect::<Vec<f64>>()
        };
        assert!(
            at(40.3, 41.0).iter().all(|v| *v == 0.0),
            "{m}: lock not flagged"
        );
        let tail = at(100.0, f64::INFINITY);
        assert!(
            tail.iter().filter(|v| **v == 1.0).count() * 10 > tail.len() * 9,
            "{m}: not recovered"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_bad_vehicle_is_a_clear_error() {
    let d = dir("vehicle");
    let ride = d.join("banked.csv");
    write_ride("car-banked", &ride);
    let out = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "estimate", "car"])
        .arg(&ride)
        .args(["-o", "/dev/null", "--vehicle", "no-such-car"])
        .output()
        .expect("run leanest");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bmw-320i"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bench_car_sweep_scores_every_method_at_every_bound() {
    let out = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "bench", "car", "--sweep", "--seeds", "1"])
        .args(["--rate", "50", "--bounds", "0.04,0.06", "--json"])
        .output()
        .expect("run leanest");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let points = v["points"].as_array().expect("points");
    // smo, super-twisting, levant at two bounds each.
    assert_eq!(points.len(), 6);
    for p in points {
        assert_eq!(p["rides"], 3, "{p}");
        for k in ["slope_rmse", "slope_tv", "bank_rmse", "bank_tv"] {
            let x = p[k].as_f64().unwrap_or(f64::NAN);
            assert!(x.is_finite() && x > 0.0, "{k} in {p}");
        }
    }
    // A two-state observer's slope moves by 1.1 L dt on every noisy
    // sample: its TV is the gain, 1.1 * bound * (slope per d), i.e. 1.5
    // times larger at 0.06 than at 0.04 within the drag term's share.
    let tv = |m: &str, b: f64| {
        points
            .iter()
            .find(|p| p["method"] == m && (p["bound"].as_f64().unwrap_or(0.0) - b).abs() < 1e-12)
            .and_then(|p| p["slope_tv"].as_f64())
            .unwrap_or(f64::NAN)
    };
    for m in ["smo", "super-twisting"] {
        let r = tv(m, 0.06) / tv(m, 0.04);
        assert!((r - 1.5).abs() < 0.01, "{m}: TV ratio {r}");
    }
    let bad = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "bench", "car", "--sweep", "--bounds", "0.05,-1"])
        .output()
        .expect("run leanest");
    assert!(!bad.status.success());
}

/// `leanest estimate car` on `ride` with `flags`: the output log.
fn estimate_with(ride: &PathBuf, out: &PathBuf, flags: &[&str]) -> Log {
    let o = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "estimate", "car"])
        .arg(ride)
        .arg("-o")
        .arg(out)
        .args(flags)
        .output()
        .expect("run leanest");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    Log::read_path(out, &leanest_io::log::ColumnMapping::identity()).expect("read")
}

/// Mean of `f(k)` over the rows after 10 s that both runs call valid.
fn mean_valid(a: &Log, b: &Log, f: impl Fn(usize) -> f64) -> f64 {
    let (t, va, vb) = (
        a.column("t").expect("t"),
        a.column("valid").expect("valid"),
        b.column("valid").expect("valid"),
    );
    let rows: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] > 10.0 && va[k] == 1.0 && vb[k] == 1.0)
        .collect();
    assert!(rows.len() > t.len() / 2, "too few valid rows");
    rows.iter().map(|&k| f(k)).sum::<f64>() / rows.len() as f64
}

#[test]
fn no_torque_cal_lets_a_torque_scale_error_through_as_derived() {
    // A torque sensor reading 10 % high adds dFx = 0.1 T / Re to the force
    // balance M v' = Fx - drag - M g (sin sigma + Crr cos sigma), so a
    // cascade that takes the torque as given reads a slope higher by
    // d sigma = 0.1 T / (Re M g) (small angles). The cascade passes a
    // steady input with unit gain, so over the ride the mean slope
    // difference between the scaled and the clean log is the mean of that
    // term. The calibration learns the gain against acc_x and takes most
    // of it out again.
    let d = dir("torque-cal");
    let mut ride =
        leanest_sim::car::simulate_named("car-hills", None, 1, 100.0, &mut |_| {}).expect("sim");
    let clean = d.join("clean.csv");
    Log::from_columns("ride", ride.names.clone(), ride.columns.clone())
        .expect("log")
        .write_path(&clean)
        .expect("write");
    let it = ride
        .names
        .iter()
        .position(|n| n == "drive_torque")
        .expect("torque");
    let torque = ride.columns[it].clone();
    for x in ride.columns[it].iter_mut() {
        *x *= 1.1;
    }
    let scaled = d.join("scaled.csv");
    Log::from_columns("ride", ride.names.clone(), ride.columns.clone())
        .expect("log")
        .write_path(&scaled)
        .expect("write");
    let car = leanest_sim::car::CarParams::preset("bmw-320i").expect("preset");
    let mg_re = car.mass * 9.81 * car.wheel_radius;
    let off = ["--no-torque-cal", "--method", "levant"];
    let a = estimate_with(&clean, &d.join("a.csv"), &off);
    let b = estimate_with(&scaled, &d.join("b.csv"), &off);
    let (sa, sb) = (a.column("slope").expect("s"), b.column("slope").expect("s"));
    let got = mean_valid(&a, &b, |k| sb[k] - sa[k]);
    let want = mean_valid(&a, &b, |k| 0.1 * torque[k] / mg_re);
    assert!(
        want.abs() > 2e-3 && (got - want).abs() < 0.1 * want.abs(),
        "mean slope shift {got:.5} rad, derived {want:.5}"
    );
    let on = ["--method", "levant"];
    let c = estimate_with(&clean, &d.join("c.csv"), &on);
    let e = estimate_with(&scaled, &d.join("e.csv"), &on);
    let (sc, se) = (c.column("slope").expect("s"), e.column("slope").expect("s"));
    let cal = mean_valid(&c, &e, |k| se[k] - sc[k]);
    eprintln!("slope shift {got:.5} rad without calibration (derived {want:.5}), {cal:.5} with");
    assert!(
        cal.abs() < 0.5 * want.abs(),
        "calibrated shift {cal:.5} rad"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn slip_stiffness_zero_leaves_the_wheel_speed_uncorrected_as_derived() {
    // The slip term reads the car's speed as Re omega / (1 + k) with
    // k = T / (Re Kx M g) (the raw torque with --no-torque-cal). With
    // Kx = 0 the cascade takes Re omega itself, so its speed is higher by
    // v k (to first order in k); the speed state follows its measurement
    // with unit gain, so the means over the ride agree.
    let d = dir("slip");
    let ride = d.join("hills.csv");
    write_ride("car-hills", &ride);
    let log = Log::read_path(&ride, &leanest_io::log::ColumnMapping::identity()).expect("read");
    let torque = log.column("drive_torque").expect("torque");
    let car = leanest_sim::car::CarParams::preset("bmw-320i").expect("preset");
    let kx = 20.0;
    let mg_re = car.mass * 9.81 * car.wheel_radius;
    let with = estimate_with(
        &ride,
        &d.join("with.csv"),
        &["--no-torque-cal", "--slip-stiffness", "20"],
    );
    let raw = estimate_with(
        &ride,
        &d.join("raw.csv"),
        &["--no-torque-cal", "--slip-stiffness", "0"],
    );
    let (vw, vr) = (
        with.column("speed").expect("v"),
        raw.column("speed").expect("v"),
    );
    let got = mean_valid(&with, &raw, |k| vr[k] - vw[k]);
    let want = mean_valid(&with, &raw, |k| {
        vw[k] * (torque[k] / (mg_re * kx)).clamp(-0.05, 0.05)
    });
    eprintln!("speed shift {got:.5} m/s (derived {want:.5})");
    assert!(
        want.abs() > 1e-3 && (got - want).abs() < 0.1 * want.abs(),
        "mean speed shift {got:.5} m/s, derived {want:.5}"
    );
    // And the slope changes: the term is not a no-op.
    let (sw, sr) = (
        with.column("slope").expect("s"),
        raw.column("slope").expect("s"),
    );
    assert!(sw.iter().zip(sr).any(|(a, b)| (a - b).abs() > 1e-4));
    // A negative stiffness is refused with a clear message.
    let o = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "estimate", "car"])
        .arg(&ride)
        .args(["-o", "/dev/null", "--slip-stiffness=-1"])
        .output()
        .expect("run leanest");
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains(">= 0"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn rear_cornering_zero_turns_the_side_slip_term_off() {
    // The roll source reads the bank from a_y - v r - (v beta)', with the
    // single-track model's steady v beta = r (lr - v^2 / (kr g)); on a
    // banked road's curves at speed the skipped (v beta)' is a bank error
    // of (v beta)' / g. With the default, population-typical kr the bank
    // is closer to the road's; with `--rear-cornering 0` the term is off
    // and the old, larger error comes back (README car tables: tune
    // median 0.36 -> 0.19 deg on banked roads).
    let d = dir("rear-cornering");
    let ride = d.join("banked.csv");
    write_ride("car-banked", &ride);
    let log = Log::read_path(&ride, &leanest_io::log::ColumnMapping::identity()).expect("read");
    let truth = log.column("bank_ref").expect("bank_ref");
    let on = estimate_with(&ride, &d.join("on.csv"), &["--method", "levant"]);
    let off = estimate_with(
        &ride,
        &d.join("off.csv"),
        &["--method", "levant", "--rear-cornering", "0"],
    );
    let (bon, boff) = (
        on.column("bank").expect("b"),
        off.column("bank").expect("b"),
    );
    let rms = |b: &[f64]| mean_valid(&on, &off, |k| (b[k] - truth[k]).powi(2)).sqrt();
    let (e_on, e_off) = (rms(bon), rms(boff));
    eprintln!("bank RMSE {e_on:.5} rad with the term, {e_off:.5} without");
    assert!(e_on < e_off, "bank RMSE {e_on:.5} with, {e_off:.5} without");
    let o = Command::new(env!("CARGO_BIN_EXE_leanest"))
        .args(["--quiet", "estimate", "car"])
        .arg(&ride)
        .args(["-o", "/dev/null", "--rear-cornering=nan"])
        .output()
        .expect("run leanest");
    assert!(!o.status.success());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn roll_gradient_flags_fix_or_keep_the_bank_estimators_roll_model() {
    // The named car-banked scenario's BMW has its preset's springs, 7.3
    // deg/g, so `--roll-gradient vehicle` is its true roll model; a fixed
    // 3 deg/g reads `(7.3 - 3) deg/g * a_y / g` of suspension roll as bank
    // in every curve, a larger error. The default starts from the typical
    // 5.5 deg/g.
    let d = dir("roll-gradient");
    let ride = d.join("banked.csv");
    write_ride("car-banked", &ride);
    let log = Log::read_path(&ride, &leanest_io::log::ColumnMapping::identity()).expect("read");
    let truth = log.column("bank_ref").expect("bank_ref");
    let run = |name: &str, flags: &[&str]| estimate_with(&ride, &d.join(name), flags);
    let own = run("own.csv", &["--roll-gradient", "vehicle"]);
    let soft = run("soft.csv", &["--roll-gradient", "3"]);
    let fixed = run("fixed.csv", &[]);
    let rms = |a: &Log| {
        let b = a.column("bank").expect("bank");
        mean_valid(a, &own, |k| (b[k] - truth[k]).powi(2)).sqrt()
    };
    let (e_own, e_soft, e_fixed) = (rms(&own), rms(&soft), rms(&fixed));
    eprintln!("bank RMSE {e_own:.5} own springs, {e_soft:.5} at 3 deg/g, {e_fixed:.5} at 5.5");
    assert!(
        e_own < e_fixed && e_fixed < e_soft,
        "{e_own} {e_fixed} {e_soft}"
    );
    // The output says which roll model and tuning it was made with.
    let meta = |name: &str| {
        leanest_io::log::read_metadata(d.join(name))
            .expect("readable sidecar")
            .expect("a sidecar beside the CSV")
    };
    let (m_soft, m_fixed) = (meta("soft.csv"), meta("fixed.csv"));
    // The gradient goes through the model's roll stiffness and back, so it
    // comes out to rounding.
    let gradient = |m: &leanest_io::log::Metadata| -> f64 {
        m.get("leanest.param.roll_gradient_deg_per_g")
            .expect("the roll gradient in the metadata")
            .parse()
            .expect("a number")
    };
    let typical = leanest_core::observer::roll_gradient::TYPICAL_GRADIENT_DEG;
    assert!((gradient(&m_soft) - 3.0).abs() < 1e-9);
    assert!((gradient(&m_fixed) - typical).abs() < 1e-9);
    assert_eq!(
        m_fixed.get("leanest.param.roll_gradient_fit"),
        Some("false")
    );
    assert_eq!(m_fixed.get("leanest.param.torque_cal"), Some("true"));
    for key in ["slip_stiffness", "rear_cornering", "cal_time", "mass"] {
        assert!(
            m_fixed.get(&format!("leanest.param.{key}")).is_some(),
            "{key}"
        );
    }
    for bad in ["--roll-gradient=-1", "--roll-gradient=stiff"] {
        let o = Command::new(env!("CARGO_BIN_EXE_leanest"))
            .args(["--quiet", "estimate", "car"])
            .arg(&ride)
            .args(["-o", "/dev/null", bad])
            .output()
            .expect("run leanest");
        assert!(!o.status.success(), "{bad}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("--roll-gradient"));
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn help_texts_take_their_defaults_from_the_constants() {
    let help = |cmd: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_leanest"))
            .args(["estimate", cmd, "--help"])
            .output()
            .expect("run leanest");
        assert!(o.status.success());
        // Wrapped to the terminal: compare words.
        String::from_utf8_lossy(&o.stdout)
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
    };
    let car = help("car");
    let typical = leanest_core::observer::roll_gradient::TYPICAL_GRADIENT_DEG;
    let (lo, hi) = leanest_core::observer::roll_gradient::GRADIENT_RANGE_DEG;
    assert!(
        car.contains(&format!("population-typical {typical} deg/g")),
        "{car}"
    );
    assert!(
        car.contains(&format!("typical {typical} deg/g (experimental")),
        "{car}"
    );
    assert!(car.contains(&format!("({lo}-{hi} deg/g)")), "{car}");
    let imu = help("imu");
    let grade = leanest_pipeline::imu_pipeline::DEFAULT_GRADE_TIME;
    assert!(
        imu.contains(&format!("[default: {grade}, the tune")),
        "{imu}"
    );
}
