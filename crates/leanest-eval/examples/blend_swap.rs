//! Which sensor error the blend's remaining error comes from, on tune draws
//! (issue 20): the blend is run on each draw with one input swapped for the
//! simulator's truth at a time, the truth used only as a diagnostic.
//!
//! ```text
//! cargo run --release -p leanest-eval --example blend_swap -- \
//!     [--seeds 20] [--families motorcycle-track,motorcycle-circles] [--grade-time 10] \
//!     [--only 1008,1018]
//! ```
//!
//! Variants, each against `roll_ref` after the opening (RMSE / peak, deg):
//!
//! * `meas`: the ride as logged (what `estimate imu` sees).
//! * `-xshare`: the pitch and yaw gyros (and the 45-degree ones) less the
//!   share `m_c` of the true roll rate they read (the least-squares slope of
//!   `meas_c - ref_c - bias_c` on `gyro_x_ref`, with a constant): the gyros'
//!   cross-axis misalignment towards x, and nothing else, removed.
//! * `yz=ref`: the pitch, yaw and 45-degree gyros the true rate plus their
//!   true bias; `x=ref`: the roll gyro alone so.
//! * `x-share`: the roll gyro less its shares of the true pitch and yaw
//!   rates (a least-squares fit of `meas_x - ref_x - bias_x` on both, with
//!   a constant): its cross-axis misalignment alone removed.
//! * `z-scale`: the yaw gyro less its scale error `s_z wz` alone;
//!   `y-scale+share`: the pitch gyro less `s_y wy + m_yz wz`.
//! * `gyro=ref`: every gyro the true rate plus its true bias (no scale,
//!   misalignment, noise or filter delay).
//! * `acc=ref`: the accelerometers' true specific force.
//! * `speed=ref`: the true speed (no count steps, no tyre radius error).
//! * `all=ref`: the three above together: what is left is the model's
//!   (rider lead, lean gain, braking dive in the speed measurement).
//! * `x-wy`: the roll gyro less its share `m_xy` of the true pitch rate alone.
//! * `d=ref`: the ride as logged, the blend told the gyros' true filter
//!   delay (`gyro_delay`, the Butterworth's `sqrt(2)/(2 pi fc)`): how much
//!   of the error the delay alone makes; `d_ms`: that delay, ms.
//!
//! Only tune seeds are ridden.

use leanest_core::roll::lowpass_delay;
use leanest_eval::evaluate::Metrics;
use leanest_pipeline::imu_pipeline::{EstimatorOptions, Pipeline};
use leanest_sim::population::{family, Split};
use leanest_sim::ride::SimulatedRide;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

const WARMUP_S: f64 = 10.0;

fn run(ride: &SimulatedRide, opts: EstimatorOptions) -> Res<(f64, f64)> {
    let mut p = Pipeline::new(opts, &ride.names, &ride.scenario)?;
    let mut out: Vec<[f64; 12]> = Vec::with_capacity(ride.columns[0].len());
    let mut sink = |r: &[f64; 12]| -> Result<(), leanest_pipeline::imu_pipeline::ImuError> {
        out.push(*r);
        Ok(())
    };
    let mut row = vec![0.0; ride.names.len()];
    for i in 0..ride.columns[0].len() {
        for (c, col) in row.iter_mut().zip(&ride.columns) {
            *c = col[i];
        }
        p.push(row[0], &row, &mut sink)?;
    }
    p.finish(&mut sink)?;
    let t = ride.column("t").ok_or("no t")?;
    let truth = ride.column("roll_ref").ok_or("no roll_ref")?;
    let (mut err, mut tr) = (Vec::new(), Vec::new());
    let mut j = 0;
    for e in &out {
        while j < t.len() && t[j] < e[0] {
            j += 1;
        }
        if j >= t.len() || t[j] != e[0] || e[0] < t[0] + WARMUP_S {
            continue;
        }
        err.push(e[1] - truth[j]);
        tr.push(truth[j]);
    }
    let m = Metrics::from_errors(&err, &tr)?.scaled(180.0 / std::f64::consts::PI);
    Ok((m.rmse, m.peak))
}

fn idx(ride: &SimulatedRide, name: &str) -> Res<usize> {
    Ok(ride
        .names
        .iter()
        .position(|n| n == name)
        .ok_or(format!("no {name}"))?)
}

/// Least-squares slope of `y` on `x` with a constant.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
    }
    sxy / sxx
}

/// Least-squares slopes of `y` on `x1` and `x2` with a constant.
fn slope2(x1: &[f64], x2: &[f64], y: &[f64]) -> (f64, f64) {
    let n = x1.len() as f64;
    let m = |v: &[f64]| v.iter().sum::<f64>() / n;
    let (m1, m2, my) = (m(x1), m(x2), m(y));
    let (mut s11, mut s12, mut s22, mut s1y, mut s2y) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..x1.len() {
        let (a, b, c) = (x1[i] - m1, x2[i] - m2, y[i] - my);
        s11 += a * a;
        s12 += a * b;
        s22 += b * b;
        s1y += a * c;
        s2y += b * c;
    }
    let det = s11 * s22 - s12 * s12;
    ((s22 * s1y - s12 * s2y) / det, (s11 * s2y - s12 * s1y) / det)
}

/// The ride with `col` replaced by `f(i)`.
fn with(ride: &SimulatedRide, col: &str, f: impl Fn(usize) -> f64) -> Res<SimulatedRide> {
    let k = idx(ride, col)?;
    let mut r = ride.clone();
    for (i, v) in r.columns[k].iter_mut().enumerate() {
        *v = f(i);
    }
    Ok(r)
}

fn main() -> Res<()> {
    let mut seeds = 20;
    let mut only: Vec<u64> = Vec::new();
    let mut grade_time = EstimatorOptions::default().grade_time;
    let mut fams = vec![
        "motorcycle-track".to_string(),
        "motorcycle-circles".to_string(),
    ];
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        if k == "--help" || k == "-h" {
            println!(
                "blend_swap [--seeds 20] [--families a,b] [--grade-time 10] [--only 1008,1018]"
            );
            return Ok(());
        }
        let v = it.next().ok_or("missing value")?;
        match k.as_str() {
            "--seeds" => seeds = v.parse()?,
            "--grade-time" => grade_time = v.parse()?,
            "--only" => only = v.split(',').map(str::parse).collect::<Result<_, _>>()?,
            "--families" => fams = v.split(',').map(str::to_string).collect(),
            _ => return Err(format!("unknown argument {k}").into()),
        }
    }
    let opts = EstimatorOptions {
        grade_time,
        ..EstimatorOptions::default()
    };
    println!("grade_time {grade_time}; RMSE/peak deg; m_y m_z: pitch and yaw gyros' share of wx; m_xy m_xz: roll gyro's of wy, wz");
    println!("family seed imu m_y m_z m_xy m_xz | meas -xshare yz=ref x=ref x-share z-scale y-scale+share gyro=ref acc=ref speed=ref all=ref x-wy d=ref d_ms");
    let gyros = ["gyro_x", "gyro_y", "gyro_z", "gyro_y45", "gyro_z45"];
    for name in &fams {
        let fam = family(name).ok_or("no family")?;
        for seed in Split::Tune.seeds(seeds) {
            if !only.is_empty() && !only.contains(&seed) {
                continue;
            }
            let draw = fam.draw(seed);
            let ride = draw.simulate(100.0, &mut |_| {})?;
            let wx = ride.columns[idx(&ride, "gyro_x_ref")?].clone();
            // Cross-axis shares of the true roll rate.
            let mut xs = ride.clone();
            let mut shares = [0.0; 5];
            for (c, g) in gyros.iter().enumerate().skip(1) {
                let (Ok(km), Ok(kr), Ok(kb)) = (
                    idx(&ride, g),
                    idx(&ride, &format!("{g}_ref")),
                    idx(&ride, &format!("{g}_bias_ref")),
                ) else {
                    continue;
                };
                let e: Vec<f64> = (0..wx.len())
                    .map(|i| ride.columns[km][i] - ride.columns[kr][i] - ride.columns[kb][i])
                    .collect();
                if e.iter().any(|v| !v.is_finite()) {
                    continue;
                }
                let m = slope(&wx, &e);
                shares[c] = m;
                for (i, v) in xs.columns[km].iter_mut().enumerate() {
                    *v -= m * wx[i];
                }
            }
            let mut gr = ride.clone();
            for g in gyros {
                let (Ok(km), Ok(kr), Ok(kb)) = (
                    idx(&ride, g),
                    idx(&ride, &format!("{g}_ref")),
                    idx(&ride, &format!("{g}_bias_ref")),
                ) else {
                    continue;
                };
                if ride.columns[km].iter().any(|v| !v.is_finite()) {
                    continue;
                }
                for i in 0..wx.len() {
                    gr.columns[km][i] = ride.columns[kr][i] + ride.columns[kb][i];
                }
            }
            // Each gyro group alone at its truth.
            let truth_of = |r: &SimulatedRide, set: &[&str]| -> Res<SimulatedRide> {
                let mut o = r.clone();
                for g in set {
                    let (Ok(km), Ok(kr), Ok(kb)) = (
                        idx(r, g),
                        idx(r, &format!("{g}_ref")),
                        idx(r, &format!("{g}_bias_ref")),
                    ) else {
                        continue;
                    };
                    if r.columns[km].iter().any(|v| !v.is_finite()) {
                        continue;
                    }
                    for i in 0..wx.len() {
                        o.columns[km][i] = r.columns[kr][i] + r.columns[kb][i];
                    }
                }
                Ok(o)
            };
            let yz = truth_of(&ride, &gyros[1..])?;
            let xr = truth_of(&ride, &gyros[..1])?;
            let (kx, ky, kz) = (
                idx(&ride, "gyro_x")?,
                idx(&ride, "gyro_y_ref")?,
                idx(&ride, "gyro_z_ref")?,
            );
            let ex: Vec<f64> = (0..wx.len())
                .map(|i| {
                    ride.columns[kx][i]
                        - wx[i]
                        - ride.columns[idx(&ride, "gyro_x_bias_ref").unwrap()][i]
                })
                .collect();
            let (wy, wz) = (&ride.columns[ky], &ride.columns[kz]);
            let (mxy, mxz) = slope2(wy, wz, &ex);
            let mut xs2 = ride.clone();
            for i in 0..wx.len() {
                xs2.columns[kx][i] -= mxy * wy[i] + mxz * wz[i];
            }
            // The yaw gyro's scale error alone, and the pitch gyro's scale
            // and yaw share, removed (least squares on the true rates).
            let kyr = idx(&ride, "gyro_y")?;
            let kzr = idx(&ride, "gyro_z")?;
            let err_of = |km: usize, g: &str| -> Res<Vec<f64>> {
                let (kr, kb) = (
                    idx(&ride, &format!("{g}_ref"))?,
                    idx(&ride, &format!("{g}_bias_ref"))?,
                );
                Ok((0..wx.len())
                    .map(|i| ride.columns[km][i] - ride.columns[kr][i] - ride.columns[kb][i])
                    .collect())
            };
            let (_, sz) = slope2(wy, wz, &err_of(kzr, "gyro_z")?);
            let (myz, sy) = slope2(wz, wy, &err_of(kyr, "gyro_y")?);
            let mut zsc = ride.clone();
            let mut ysc = ride.clone();
            for i in 0..wx.len() {
                zsc.columns[kzr][i] -= sz * wz[i];
                ysc.columns[kyr][i] -= sy * wy[i] + myz * wz[i];
            }
            let acc = |r: &SimulatedRide| -> Res<SimulatedRide> {
                let mut a = r.clone();
                for c in ["acc_x", "acc_y", "acc_z"] {
                    let kr = idx(r, &format!("{c}_ref"))?;
                    let src = r.columns[kr].clone();
                    a = with(&a, c, |i| src[i])?;
                }
                Ok(a)
            };
            let spd = |r: &SimulatedRide| -> Res<SimulatedRide> {
                let src = r.columns[idx(r, "speed_ref")?].clone();
                with(r, "speed", |i| src[i])
            };
            let variants = [
                ride.clone(),
                xs,
                yz,
                xr,
                xs2,
                zsc,
                ysc,
                gr.clone(),
                acc(&ride)?,
                spd(&ride)?,
                spd(&acc(&gr)?)?,
            ];
            let mut line = format!(
                "{name} {seed} {:<10} {:+.3} {:+.3} {:+.3} {:+.3} s_z {sz:+.3} s_y {sy:+.3} m_yz {myz:+.3} |",
                draw.imu.name(),
                shares[1],
                shares[2],
                mxy,
                mxz
            );
            for v in &variants {
                let (r, p) = run(v, opts)?;
                line += &format!(" {r:.2}/{p:.1}");
            }
            // The roll gyro's share of the pitch rate alone removed.
            let mut xwy = ride.clone();
            for (v, w) in xwy.columns[kx].iter_mut().zip(wy) {
                *v -= mxy * w;
            }
            let (r, p) = run(&xwy, opts)?;
            line += &format!(" {r:.2}/{p:.1}");
            let d = lowpass_delay(draw.config.sensors.gyro.bandwidth, 2);
            let (r, p) = run(
                &ride,
                EstimatorOptions {
                    gyro_delay: d,
                    ..opts
                },
            )?;
            line += &format!(" {r:.2}/{p:.1} {:.1}", d * 1e3);
            println!("{line}");
        }
    }
    Ok(())
}
