//! comma2k19 segments (comma.ai's dataset of commutes recorded with a comma
//! EON): one folder per minute of driving, NumPy `.npy` arrays without the
//! extension, every `t` on one clock (s, the device's boot time).
//!
//! What the arrays are, checked on `Example_1/.../40` (shapes there):
//!
//! | path | shape | content |
//! |---|---|---|
//! | `processed_log/IMU/gyro/{t,value}` | 6256, 6256x3 | rad/s, bias-removed (`gyro_uncalibrated - gyro_bias` exactly), 104 Hz |
//! | `processed_log/IMU/accelerometer/{t,value}` | 6256x3 | m/s^2, specific force (z = -9.7 at rest: +9.81 upward is `-z`), same times |
//! | `processed_log/CAN/speed/{t,value}` | 4974x1 | m/s, the car's speed, ~89 Hz, jittery steps |
//! | `processed_log/CAN/wheel_speed/{t,value}` | 4974x4 | m/s of each wheel, FL FR RL RR |
//! | `processed_log/GNSS/live_gnss_ublox/{t,value}` | 579x6 | lat, lon (deg), speed (m/s), UTC (ms), altitude (m), bearing (deg: it matches the pose's course of 2 deg, not radians), 10 Hz |
//! | `global_pose/frame_{times,positions,orientations,velocities}` | 1200(x3, x4) | 20 Hz, ECEF m, quaternion `[w,x,y,z]` device to ECEF, ECEF m/s |
//!
//! The IMU axes are the device frame of openpilot (x out of the road camera,
//! y right, z down): the pose's rotation takes the mean specific force to
//! NED down within the drive's slopes, so the IMU and the camera share one
//! frame. That frame is tilted in the car (about -3.8 deg in pitch on this
//! segment); the mounting is estimated by [`super::mount::estimate_car`]
//! from the IMU, CAN speed and GNSS altitude, never from the pose, so the
//! estimators do not lean on their own reference.
//!
//! The canonical log: `t` on the gyro's samples (from its first), `gyro_*`,
//! `acc_*` in body FRD, `speed` (CAN), `wheel_speed_fl/fr/rl/rr` in rad/s
//! (CAN m/s divided by [`WHEEL_RADIUS`], the radius every vehicle preset
//! uses, so `Re omega` gives the CAN speed back), `lat lon alt gnss_speed
//! course`, and the reference `slope_ref`, `bank_ref` from the pose
//! ([`super::pose_reference`]). There is no drive torque on this CAN.

use super::assemble::{sensor_report, valid_interp, GAP_FACTOR};
use super::join;
use super::mount::{self, Mount};
use super::npy::{self, Npy};
use super::pose_reference::{road_reference, Pose, ReferenceOptions};
use super::{PresetError, PresetReport};
use crate::log::Log;
use leanest_core::observer::CarColumns;
use std::path::Path;

/// Radius converting the CAN wheel speeds (m/s) to rad/s, m: the effective
/// rolling radius of every `--vehicle` preset (0.344 m).
pub const WHEEL_RADIUS: f64 = 0.344;
/// Mean road bank assumed over a drive, as a cross-fall (rise over run;
/// the bank is its `atan`): a normal crown of 2 % (the
/// 1.5-2 % AASHTO range for paved two-lane roads) falling to the right of
/// a car driving right of the crown. Not observable from the data.
pub const MEAN_BANK: f64 = 0.02;
/// Suspension pitch gradient, rad per m/s^2: 0.75 deg/g, the middle of the
/// 0.5-1 deg/g of passenger cars under braking and acceleration.
pub const PITCH_GRADIENT: f64 = 0.75 * std::f64::consts::PI / 180.0 / leanest_core::G;
/// Suspension roll gradient, rad per m/s^2: 5 deg/g (passenger cars have
/// 3-7 deg/g, Gillespie, Fundamentals of Vehicle Dynamics, ch. 8).
pub const ROLL_GRADIENT: f64 = 5.0 * std::f64::consts::PI / 180.0 / leanest_core::G;

fn array(dir: &Path, rel: &str, cols: usize) -> Result<Npy, PresetError> {
    let path = dir.join(rel);
    let a = npy::read(&path)?;
    if a.cols != cols {
        return Err(PresetError::Npy {
            file: path.display().to_string(),
            reason: npy::NpyError::Columns {
                expected: cols,
                found: a.cols,
            },
        });
    }
    Ok(a)
}

/// `t` and `value` of one stream, samples with a repeated or backwards
/// time dropped (counted).
struct Series {
    t: Vec<f64>,
    v: Npy,
    dropped: usize,
}

fn series(dir: &Path, stream: &str, cols: usize) -> Result<Series, PresetError> {
    let t = array(dir, &format!("{stream}/t"), 1)?;
    let mut v = array(dir, &format!("{stream}/value"), cols)?;
    if t.rows != v.rows {
        return Err(PresetError::Npy {
            file: dir.join(stream).display().to_string(),
            reason: npy::NpyError::Rows {
                what: "times, values",
                rows: vec![t.rows, v.rows],
            },
        });
    }
    let mut keep = Vec::with_capacity(t.rows);
    let mut last = f64::NEG_INFINITY;
    for (i, &x) in t.data.iter().enumerate() {
        if x.is_finite() && x > last {
            keep.push(i);
            last = x;
        }
    }
    let dropped = t.rows - keep.len();
    let tt = keep.iter().map(|&i| t.data[i]).collect();
    v.data = keep
        .iter()
        .flat_map(|&i| v.data[i * cols..(i + 1) * cols].to_vec())
        .collect();
    v.rows = keep.len();
    Ok(Series { t: tt, v, dropped })
}

fn xyz(v: &Npy) -> Vec<[f64; 3]> {
    v.data.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

/// Load a comma2k19 segment folder.
pub(crate) fn load(dir: &Path, given: Option<Mount>) -> Result<(Log, PresetReport), PresetError> {
    let file = dir.display().to_string();
    if !dir.is_dir() {
        return Err(PresetError::Inputs {
            preset: "comma2k19",
            reason: format!("{file} is not a folder (give the segment folder holding processed_log/ and global_pose/)"),
        });
    }
    let gyro = series(dir, "processed_log/IMU/gyro", 3)?;
    let acc = series(dir, "processed_log/IMU/accelerometer", 3)?;
    let speed = series(dir, "processed_log/CAN/speed", 1)?;
    let wheels = series(dir, "processed_log/CAN/wheel_speed", 4)?;
    let gnss = series(dir, "processed_log/GNSS/live_gnss_ublox", 6)?;
    if gyro.t.len() < 2 || acc.t.len() < 2 {
        return Err(PresetError::NoSamples {
            file,
            sensor: "IMU",
            hint: "the segment's processed_log/IMU arrays are empty".into(),
        });
    }
    let base = gyro.t.clone();
    let t0 = base[0];
    let mut report = PresetReport::new(
        "comma2k19",
        vec![
            format!("{file}/processed_log/{{IMU,CAN,GNSS}}"),
            format!("{file}/global_pose"),
        ],
    );
    report.time_base = "processed_log/IMU/gyro/t".into();
    report.t0 = t0;
    report.accelerometer = "m/s^2, specific force as is (device frame, z down)".into();
    let mut gaps = Vec::new();
    let on_base = |s: &Series, j: usize| -> Vec<f64> {
        let max = GAP_FACTOR * join::median_step_or_zero(&s.t);
        join::interpolate(&s.t, &s.v.column(j), &base, max)
    };
    for (name, s) in [
        ("gyroscope", &gyro),
        ("accelerometer", &acc),
        ("can speed", &speed),
        ("can wheel speed", &wheels),
        ("gnss", &gnss),
    ] {
        report.sensors.push(sensor_report(name, &s.t, s.dropped, 0));
        let max = GAP_FACTOR * join::median_step_or_zero(&s.t);
        let rel: Vec<f64> = s.t.iter().map(|x| x - t0).collect();
        gaps.extend(join::gaps(name, &rel, max));
    }
    report.gaps = gaps;
    let f_cols: Vec<Vec<f64>> = (0..3).map(|j| on_base(&acc, j)).collect();
    let f: Vec<[f64; 3]> = (0..base.len())
        .map(|i| [f_cols[0][i], f_cols[1][i], f_cols[2][i]])
        .collect();
    let w = xyz(&gyro.v);
    let v_can = on_base(&speed, 0);
    let g_max = GAP_FACTOR * join::median_step_or_zero(&gnss.t);
    let g_col = |j: usize| valid_interp(&gnss.t, &gnss.v.column(j), &base, g_max);
    let alt = g_col(4);

    let ok: Vec<usize> = (0..base.len())
        .filter(|&i| f[i][0].is_finite() && w[i][0].is_finite())
        .collect();
    let pick = |x: &[f64]| ok.iter().map(|&i| x[i]).collect::<Vec<f64>>();
    let (m, est) = match given {
        Some(m) => (m, m.given()),
        None => mount::estimate_car(
            &file,
            &pick(&base),
            &ok.iter().map(|&i| f[i]).collect::<Vec<_>>(),
            &ok.iter().map(|&i| w[i]).collect::<Vec<_>>(),
            &pick(&v_can),
            &pick(&alt),
            MEAN_BANK.atan(),
        )?,
    };
    report.mount = m;
    report.mount_estimate = est;

    let t: Vec<f64> = base.iter().map(|x| x - t0).collect();
    let mut log = Log::new(&file, t)?;
    let body_w: Vec<[f64; 3]> = w.iter().map(|&x| m.to_body(x)).collect();
    let body_f: Vec<[f64; 3]> = f.iter().map(|&x| m.to_body(x)).collect();
    for (k, name) in ["gyro_x", "gyro_y", "gyro_z"].iter().enumerate() {
        log.push_column(name, body_w.iter().map(|v| v[k]).collect())?;
    }
    for (k, name) in ["acc_x", "acc_y", "acc_z"].iter().enumerate() {
        log.push_column(name, body_f.iter().map(|v| v[k]).collect())?;
    }
    log.push_column("speed", v_can)?;
    for (j, name) in CarColumns::WHEEL_SPEED_NAMES.iter().enumerate() {
        let col = on_base(&wheels, j)
            .iter()
            .map(|v| v / WHEEL_RADIUS)
            .collect();
        log.push_column(name, col)?;
    }
    log.push_column("lat", g_col(0))?;
    log.push_column("lon", g_col(1))?;
    log.push_column("alt", alt)?;
    log.push_column("gnss_speed", g_col(2))?;
    let bearing: Vec<f64> = gnss.v.column(5);
    let course = join::interpolate(&gnss.t, &join::unwrap_deg(&bearing), &base, g_max)
        .into_iter()
        .map(|d| d.to_radians().rem_euclid(std::f64::consts::TAU))
        .collect();
    log.push_column("course", course)?;

    let (poses, pose_dropped) = read_poses(dir)?;
    report.sensors.push(sensor_report(
        "pose",
        &poses.iter().map(|p| p.t).collect::<Vec<_>>(),
        pose_dropped,
        0,
    ));
    let opts = ReferenceOptions {
        mean_bank: MEAN_BANK.atan(),
        pitch_gradient: PITCH_GRADIENT,
        roll_gradient: ROLL_GRADIENT,
    };
    let r = road_reference(&poses, &opts).map_err(|reason| PresetError::PoseReference {
        file: dir.join("global_pose").display().to_string(),
        reason,
    })?;
    let p_max = GAP_FACTOR * join::median_step_or_zero(&r.t);
    let slope_ref = join::interpolate(&r.t, &r.slope, &base, p_max);
    let bank_ref = join::interpolate(&r.t, &r.bank, &base, p_max);
    log.push_column("slope_ref", slope_ref)?;
    log.push_column("bank_ref", bank_ref)?;

    let [p, y, ro] = r.mount_pitch_yaw_roll.map(f64::to_degrees);
    report.notes.push(format!(
        "reference: camera pose relative to the car pitch {p:+.2} deg, yaw {y:+.2} deg (from its velocity), roll {ro:+.2} deg (set so the mean bank is a 2 % crown, {:.2} deg; not observable, +-1 deg)",
        MEAN_BANK.atan().to_degrees()
    ));
    let angle = (0..3)
        .map(|i| {
            let a = m.rows[i];
            let b = r.mount[i];
            (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).clamp(-1.0, 1.0)
        })
        .map(|c| c.acos().to_degrees())
        .fold(0.0, f64::max);
    report.notes.push(format!(
        "the IMU mounting is within {angle:.2} deg (per axis) of the camera's from the pose (IMU and camera share the device frame)"
    ));
    let pairs: Vec<(f64, f64)> = r
        .slope
        .iter()
        .zip(&r.slope_alt)
        .filter(|(_, b)| b.is_finite())
        .map(|(&a, &b)| (a, b))
        .collect();
    if !pairs.is_empty() {
        let n = pairs.len() as f64;
        let bias = pairs.iter().map(|(a, b)| b - a).sum::<f64>() / n;
        let rmse = (pairs.iter().map(|(a, b)| (b - a).powi(2)).sum::<f64>() / n).sqrt();
        report.notes.push(format!(
            "cross-check: slope from the pose altitude over distance (+-{:.0} s) differs from slope_ref by RMSE {:.3} deg, mean {:+.3} deg",
            super::pose_reference::ALT_WINDOW,
            rmse.to_degrees(),
            bias.to_degrees()
        ));
    }
    report
        .notes
        .push("no drive torque on this CAN: estimate car substitutes it from acc_x".into());
    Ok((log, report))
}

fn read_poses(dir: &Path) -> Result<(Vec<Pose>, usize), PresetError> {
    let t = array(dir, "global_pose/frame_times", 1)?;
    let p = array(dir, "global_pose/frame_positions", 3)?;
    let q = array(dir, "global_pose/frame_orientations", 4)?;
    let v = array(dir, "global_pose/frame_velocities", 3)?;
    if [p.rows, q.rows, v.rows].iter().any(|&n| n != t.rows) {
        return Err(PresetError::Npy {
            file: dir.join("global_pose").display().to_string(),
            reason: npy::NpyError::Rows {
                what: "frame times, positions, orientations, velocities",
                rows: vec![t.rows, p.rows, q.rows, v.rows],
            },
        });
    }
    let mut out: Vec<Pose> = Vec::with_capacity(t.rows);
    let mut dropped = 0;
    for k in 0..t.rows {
        let pose = Pose {
            t: t.data[k],
            ecef: [p.data[3 * k], p.data[3 * k + 1], p.data[3 * k + 2]],
            quat: [
                q.data[4 * k],
                q.data[4 * k + 1],
                q.data[4 * k + 2],
                q.data[4 * k + 3],
            ],
            vel: [v.data[3 * k], v.data[3 * k + 1], v.data[3 * k + 2]],
        };
        let finite = pose
            .ecef
            .iter()
            .chain(&pose.quat)
            .chain(&pose.vel)
            .all(|x| x.is_finite());
        if finite && out.last().is_none_or(|l| pose.t > l.t) {
            out.push(pose);
        } else {
            dropped += 1;
        }
    }
    Ok((out, dropped))
}
