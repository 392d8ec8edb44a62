//! The comma2k19 preset on the real segment in `../shared/data` (skipped
//! with a note when absent), the `.npy` reader on bad files, and the
//! pose-to-reference conversion on a synthetic pose.

use leanest_io::log::{ColumnMapping, Log};
use leanest_io::preset::pose_reference::{quat_to_matrix, road_reference, Pose, ReferenceOptions};
use leanest_io::preset::{self, PresetError, PresetOptions};
use std::path::{Path, PathBuf};
use std::process::Command;

const SEGMENT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/car/comma2k19-segment"
);

fn segment() -> Option<PathBuf> {
    let p = PathBuf::from(SEGMENT);
    if p.is_dir() {
        Some(p)
    } else {
        eprintln!("note: {SEGMENT} is absent; comma2k19 test skipped");
        None
    }
}

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("leanest-comma-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

#[test]
fn reads_the_segment_into_a_car_log_with_a_sane_mount() {
    let Some(dir) = segment() else { return };
    let (log, rep) = preset::load("comma2k19", &[dir], &PresetOptions::default()).expect("load");
    for c in [
        "t",
        "gyro_x",
        "gyro_y",
        "gyro_z",
        "acc_x",
        "acc_y",
        "acc_z",
        "speed",
        "wheel_speed_fl",
        "wheel_speed_fr",
        "wheel_speed_rl",
        "wheel_speed_rr",
        "lat",
        "lon",
        "alt",
        "gnss_speed",
        "course",
        "slope_ref",
        "bank_ref",
    ] {
        assert!(log.has(c), "no column {c}");
    }
    assert!(!log.has("drive_torque"));
    assert!((log.duration() - 60.0).abs() < 1.0, "{} s", log.duration());
    let rate = |name: &str| {
        rep.sensors
            .iter()
            .find(|s| s.sensor == name)
            .map(|s| s.rate_hz)
            .unwrap_or(0.0)
    };
    assert!((rate("gyroscope") - 104.0).abs() < 2.0);
    assert!((rate("gnss") - 10.0).abs() < 0.5);
    assert!((rate("pose") - 20.0).abs() < 0.5);
    assert!((80.0..100.0).contains(&rate("can speed")));
    // The device frame is FRD already, tilted a few degrees in the car.
    let m = &rep.mount_estimate;
    assert_eq!(m.nearest_axes, "x,y,z");
    assert!(m.off_axis_deg < 8.0, "{}", m.off_axis_deg);
    // Level at rest would read -9.81; on the drive the mean is near it.
    let az = log.column("acc_z").expect("acc_z");
    let mean_az = az.iter().sum::<f64>() / az.len() as f64;
    assert!((mean_az + 9.81).abs() < 0.3, "{mean_az}");
    // Wheel speeds in rad/s give the CAN speed back through 0.344 m.
    let (v, w) = (
        log.column("speed").unwrap(),
        log.column("wheel_speed_fl").unwrap(),
    );
    let k = log.len() / 2;
    assert!((w[k] * preset::WHEEL_RADIUS - v[k]).abs() < 0.5);
    // The reference is a few degrees of slope on SF streets, bank near the crown.
    let s = log.column("slope_ref").unwrap();
    assert!(s.iter().filter(|x| x.is_finite()).all(|x| x.abs() < 0.15));
    let b = log.column("bank_ref").unwrap();
    let fb: Vec<f64> = b.iter().copied().filter(|x| x.is_finite()).collect();
    let mean_b = fb.iter().sum::<f64>() / fb.len() as f64;
    assert!((mean_b - preset::MEAN_BANK.atan()).abs() < 1e-3, "{mean_b}");
}

#[test]
fn estimate_car_runs_every_method_on_the_segment() {
    let Some(dir) = segment() else { return };
    let d = temp("estimate");
    for m in ["smo", "super-twisting", "levant", "accel", "kalman"] {
        let out = d.join(format!("est-{m}.csv"));
        let run = Command::new(env!("CARGO_BIN_EXE_leanest"))
            .args(["estimate", "car", "--preset", "comma2k19", "--method", m])
            .arg(&dir)
            .arg("-o")
            .arg(&out)
            .output()
            .expect("run leanest");
        assert!(
            run.status.success(),
            "{m}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(err.contains("substituted from acc_x"), "{m}: {err}");
        let est = Log::read_path(&out, &ColumnMapping::identity()).expect("read");
        assert!(est.len() > 6000);
        for c in ["slope", "bank"] {
            let x = est.column(c).expect(c);
            assert!(x.iter().all(|v| v.is_finite()), "{m}: non-finite {c}");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

fn write_npy(path: &Path, header: &str, values: &[f64]) {
    let mut h = header.to_string();
    while !(10 + h.len() + 1).is_multiple_of(16) {
        h.push(' ');
    }
    h.push('\n');
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    b.extend_from_slice(&(h.len() as u16).to_le_bytes());
    b.extend_from_slice(h.as_bytes());
    for v in values {
        b.extend_from_slice(&v.to_le_bytes());
    }
    std::fs::write(path, b).expect("write npy");
}

#[test]
fn a_truncated_npy_is_refused_naming_the_file() {
    let d = temp("npy");
    let good = d.join("t");
    write_npy(
        &good,
        "{'descr': '<f8', 'fortran_order': False, 'shape': (4,), }",
        &[0.0, 1.0, 2.0, 3.0],
    );
    assert_eq!(preset::npy::read(&good).expect("good").data.len(), 4);
    let cut = d.join("value");
    write_npy(
        &cut,
        "{'descr': '<f8', 'fortran_order': False, 'shape': (4, 3), }",
        &[0.0; 11],
    );
    let e = preset::npy::read(&cut).expect_err("truncated");
    let text = e.to_string();
    assert!(matches!(e, PresetError::Npy { .. }));
    assert!(
        text.contains(&cut.display().to_string()) && text.contains("truncated"),
        "{text}"
    );
    let junk = d.join("junk");
    std::fs::write(&junk, b"not an array at all").expect("write");
    let text = preset::npy::read(&junk).expect_err("junk").to_string();
    assert!(text.contains("junk") && text.contains("magic"), "{text}");

    // Through the preset: a segment whose gyro values are cut off.
    let seg = d.join("segment");
    let imu = seg.join("processed_log/IMU/gyro");
    std::fs::create_dir_all(&imu).expect("dirs");
    write_npy(
        &imu.join("t"),
        "{'descr': '<f8', 'fortran_order': False, 'shape': (4,), }",
        &[0.0, 1.0, 2.0, 3.0],
    );
    write_npy(
        &imu.join("value"),
        "{'descr': '<f8', 'fortran_order': False, 'shape': (4, 3), }",
        &[0.0; 7],
    );
    let e = preset::load("comma2k19", &[seg], &PresetOptions::default()).expect_err("cut");
    assert!(e.to_string().contains("gyro/value"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

/// Quaternion `[w, x, y, z]` of a rotation matrix (Shepperd, trace > 0
/// branch is enough for the small attitudes here).
fn quat(r: &[[f64; 3]; 3]) -> [f64; 4] {
    let w = 0.5 * (1.0 + r[0][0] + r[1][1] + r[2][2]).sqrt();
    [
        w,
        (r[2][1] - r[1][2]) / (4.0 * w),
        (r[0][2] - r[2][0]) / (4.0 * w),
        (r[1][0] - r[0][1]) / (4.0 * w),
    ]
}

fn mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}
fn tr(a: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[j][i];
        }
    }
    r
}

#[test]
fn a_synthetic_pose_gives_back_its_slope_and_bank() {
    // A car on a plane road of constant slope and bank, heading 30 deg, at
    // constant velocity (no suspension motion), its camera pitched -3.8,
    // yawed 1.2 and rolled 0.7 deg in it; the pose as comma writes it
    // (ECEF, device to ECEF). With the true mean bank as the assumption the
    // conversion must return slope and bank exactly.
    let (slope, bank, yaw): (f64, f64, f64) = (0.06, 0.03, 30f64.to_radians());
    // Road frame, project order: pitch of the forward axis so that
    // sin(slope) = cos(bank) sin(pitch).
    let pitch = (slope.sin() / bank.cos()).asin();
    // The project's Rz Rx Ry from leanest-core, not the reference's own
    // rx/ry/rz: the test then also checks their conventions agree.
    use leanest_core::kinematics::{rotation, Attitude};
    let r_road = rotation(Attitude {
        yaw,
        roll: bank,
        pitch,
    });
    // Device relative to body M (v_body = M v_dev), so R_dev = R_body M.
    let m = rotation(Attitude {
        yaw: 1.2f64.to_radians(),
        roll: 0.7f64.to_radians(),
        pitch: -3.8f64.to_radians(),
    });
    let r_dev = mul(&r_road, &m);
    let origin = leanest_core::geodesy::Geodetic {
        lat_deg: 37.72,
        lon_deg: -122.47,
        alt: 30.0,
    };
    let plane = leanest_core::geodesy::LocalNed::new(origin);
    let rn = plane.rotation();
    let rn_t = tr(&rn);
    let p0 = leanest_core::geodesy::to_ecef(origin);
    let q = quat(&mul(&rn_t, &r_dev));
    let v_ned = [0, 1, 2].map(|i| 15.0 * r_road[i][0]);
    let v_ecef = [0, 1, 2].map(|i| (0..3).map(|k| rn_t[i][k] * v_ned[k]).sum::<f64>());
    let poses: Vec<Pose> = (0..200)
        .map(|k| {
            let t = k as f64 * 0.05;
            Pose {
                t,
                ecef: [
                    p0.x + v_ecef[0] * t,
                    p0.y + v_ecef[1] * t,
                    p0.z + v_ecef[2] * t,
                ],
                quat: q,
                vel: v_ecef,
            }
        })
        .collect();
    assert!((quat_to_matrix(q)[0][0] - mul(&rn_t, &r_dev)[0][0]).abs() < 1e-12);
    let opts = ReferenceOptions {
        mean_bank: bank,
        pitch_gradient: preset::PITCH_GRADIENT,
        roll_gradient: preset::ROLL_GRADIENT,
    };
    let r = road_reference(&poses, &opts).expect("reference");
    for k in 0..r.t.len() {
        assert!(
            (r.slope[k] - slope).abs() < 1e-9,
            "slope {} at {k}",
            r.slope[k]
        );
        assert!((r.bank[k] - bank).abs() < 1e-9, "bank {} at {k}", r.bank[k]);
    }
    // The altitude profile of a straight constant climb is the slope too.
    let alt: Vec<f64> = r
        .slope_alt
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    assert!(!alt.is_empty());
    assert!(
        alt.iter().all(|a| (a - slope).abs() < 1e-8),
        "{:?}",
        &alt[..3]
    );
    let [p, y, ro] = r.mount_pitch_yaw_roll.map(f64::to_degrees);
    assert!(
        (p + 3.8).abs() < 1e-9 && (y - 1.2).abs() < 1e-9 && (ro - 0.7).abs() < 1e-9,
        "{p} {y} {ro}"
    );
}
