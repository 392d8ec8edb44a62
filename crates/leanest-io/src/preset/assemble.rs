//! The part every phone preset shares: gyro, accelerometer and GNSS samples
//! (phone axes, one common clock) joined onto the gyro time base, rotated
//! into body FRD through the mounting, and written as a canonical log.

use super::join::{self, Gap};
use super::mount::{self, Mount};
use super::{PresetError, PresetReport, SensorReport};
use crate::log::Log;

/// A sensor stream in phone axes on the common clock.
pub(crate) struct Stream {
    /// Sensor name for the report.
    pub name: &'static str,
    /// Sample times, s (strictly increasing).
    pub t: Vec<f64>,
    /// `[x, y, z]` in phone axes, SI (rad/s, or m/s^2 specific force).
    pub v: Vec<[f64; 3]>,
    /// Samples dropped for a repeated or backwards time.
    pub dropped: usize,
}

/// GNSS fixes on the common clock (NaN: not valid at that fix).
pub(crate) struct Gnss {
    /// Fix times, s (strictly increasing).
    pub t: Vec<f64>,
    /// Latitude, deg.
    pub lat: Vec<f64>,
    /// Longitude, deg.
    pub lon: Vec<f64>,
    /// Altitude, m.
    pub alt: Vec<f64>,
    /// Ground speed, m/s.
    pub speed: Vec<f64>,
    /// Course over ground, deg clockwise from north.
    pub course_deg: Vec<f64>,
    /// Fixes dropped (repeated or backwards time).
    pub dropped: usize,
    /// Values marked invalid by the app (for instance speed -1).
    pub invalid: usize,
}

/// A gap is a step longer than this many median steps of its sensor.
pub(crate) const GAP_FACTOR: f64 = 5.0;

pub(crate) fn sensor_report(name: &str, t: &[f64], dropped: usize, invalid: usize) -> SensorReport {
    let step = join::median_step_or_zero(t);
    SensorReport {
        sensor: name.to_string(),
        samples: t.len(),
        rate_hz: if step > 0.0 { 1.0 / step } else { 0.0 },
        dropped,
        invalid,
    }
}

/// `y(dst)` interpolated from the fixes where `y` is valid (not NaN).
pub(crate) fn valid_interp(t: &[f64], y: &[f64], dst: &[f64], max_gap: f64) -> Vec<f64> {
    let (tt, yy): (Vec<f64>, Vec<f64>) = t
        .iter()
        .zip(y)
        .filter(|(_, v)| v.is_finite())
        .map(|(&a, &b)| (a, b))
        .unzip();
    join::interpolate(&tt, &yy, dst, max_gap)
}

/// Join and rotate; `report` arrives with the preset's own fields filled in.
pub(crate) fn assemble(
    file: &str,
    gyro: Stream,
    acc: Stream,
    gnss: Option<Gnss>,
    given: Option<Mount>,
    mut report: PresetReport,
) -> Result<(Log, PresetReport), PresetError> {
    if gyro.t.len() < 2 {
        return Err(PresetError::NoSamples {
            file: file.to_string(),
            sensor: "gyroscope",
            hint: "record with the gyroscope on; every roll estimator needs it".into(),
        });
    }
    if acc.t.len() < 2 {
        return Err(PresetError::NoSamples {
            file: file.to_string(),
            sensor: "accelerometer",
            hint: "record with the accelerometer on (it finds the mounting)".into(),
        });
    }
    let base = &gyro.t;
    let t0 = base[0];
    let rel = |x: f64| x - t0;
    report.t0 = t0;
    let mut gaps: Vec<Gap> = Vec::new();
    report
        .sensors
        .push(sensor_report(gyro.name, &gyro.t, gyro.dropped, 0));
    report
        .sensors
        .push(sensor_report(acc.name, &acc.t, acc.dropped, 0));
    for s in [&gyro, &acc] {
        let max = GAP_FACTOR * join::median_step_or_zero(&s.t);
        let rt: Vec<f64> = s.t.iter().map(|&x| rel(x)).collect();
        gaps.extend(join::gaps(s.name, &rt, max));
    }
    let acc_gap = GAP_FACTOR * join::median_step_or_zero(&acc.t);
    let f: Vec<[f64; 3]> = {
        let cols: Vec<Vec<f64>> = (0..3)
            .map(|k| {
                let y: Vec<f64> = acc.v.iter().map(|v| v[k]).collect();
                join::interpolate(&acc.t, &y, base, acc_gap)
            })
            .collect();
        (0..base.len())
            .map(|i| [cols[0][i], cols[1][i], cols[2][i]])
            .collect()
    };
    let n = base.len();
    let nan = vec![f64::NAN; n];
    let (mut lat, mut lon, mut alt, mut speed, mut course) =
        (nan.clone(), nan.clone(), nan.clone(), nan.clone(), nan);
    if let Some(g) = &gnss {
        report
            .sensors
            .push(sensor_report("gnss", &g.t, g.dropped, g.invalid));
        let max = GAP_FACTOR * join::median_step_or_zero(&g.t);
        let rt: Vec<f64> = g.t.iter().map(|&x| rel(x)).collect();
        gaps.extend(join::gaps("gnss", &rt, max));
        lat = valid_interp(&g.t, &g.lat, base, max);
        lon = valid_interp(&g.t, &g.lon, base, max);
        alt = valid_interp(&g.t, &g.alt, base, max);
        speed = valid_interp(&g.t, &g.speed, base, max);
        let (ct, cd): (Vec<f64>, Vec<f64>) =
            g.t.iter()
                .zip(&g.course_deg)
                .filter(|(_, v)| v.is_finite())
                .map(|(&a, &b)| (a, b))
                .unzip();
        course = join::interpolate(&ct, &join::unwrap_deg(&cd), base, max)
            .into_iter()
            .map(f64::to_radians)
            .collect();
    } else {
        report
            .notes
            .push("no GNSS fixes: no speed, so only the gyro-only methods can run".into());
    }
    // The estimate needs rows where gyro and accelerometer both exist.
    let ok: Vec<usize> = (0..n).filter(|&i| f[i][0].is_finite()).collect();
    let (mount, est) = match given {
        Some(m) => (m, m.given()),
        None => {
            let pick = |x: &[f64]| ok.iter().map(|&i| x[i]).collect::<Vec<f64>>();
            let ft: Vec<[f64; 3]> = ok.iter().map(|&i| f[i]).collect();
            let wt: Vec<[f64; 3]> = ok.iter().map(|&i| gyro.v[i]).collect();
            mount::estimate(file, &pick(base), &ft, &wt, &pick(&speed), &pick(&course))?
        }
    };
    report.mount = mount;
    report.mount_estimate = est;
    let t: Vec<f64> = base.iter().map(|&x| rel(x)).collect();
    let mut cols: Vec<Vec<f64>> = (0..6).map(|_| Vec::with_capacity(n)).collect();
    for (&wi, &fi) in gyro.v.iter().zip(&f).take(n) {
        let w = mount.to_body(wi);
        let a = mount.to_body(fi);
        for k in 0..3 {
            cols[k].push(w[k]);
            cols[3 + k].push(a[k]);
        }
    }
    let mut log = Log::new(file, t)?;
    let names = ["gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z"];
    for (name, col) in names.into_iter().zip(cols) {
        log.push_column(name, col)?;
    }
    if gnss.is_some() {
        let course: Vec<f64> = course
            .into_iter()
            .map(|a| {
                if a.is_finite() {
                    a.rem_euclid(std::f64::consts::TAU)
                } else {
                    a
                }
            })
            .collect();
        for (name, col) in [
            ("lat", lat),
            ("lon", lon),
            ("alt", alt),
            ("gnss_speed", speed),
            ("course", course),
        ] {
            if col.iter().any(|v| v.is_finite()) {
                log.push_column(name, col)?;
            }
        }
    }
    report.gaps = gaps;
    Ok((log, report))
}
