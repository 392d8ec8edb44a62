//! Diagnostic of the blend's elevation filter (`leanest_core::roll::grade`)
//! over tune draws of the motorcycle families (issue 20): how far its
//! `sin(gamma)` is from the truth `cos(phi) sin(theta)`, and how much of
//! that is the accelerometer's x offset seen on the opening straight.
//!
//! ```text
//! cargo run --release -p leanest-eval --example grade_population -- \
//!     [--seeds 10] [--time 10] [--families motorcycle-circles,...]
//! ```
//!
//! Per draw: the mean and RMS of the error `s - sin(gamma)` after the
//! opening, the offset `(mean acc_x - dv/dt)/g` over the opening straight
//! (which is level in every family), and the error's RMS weighted by the
//! yaw rate (`|e wz|`, the roll-rate error the pitch term would add), before
//! and after subtracting that offset. Gyro zeros are the opening straight's
//! means and the roll is the truth's: the filter alone is scored.

use leanest_core::kinematics::Body;
use leanest_core::roll::grade::GradeFilter;
use leanest_core::roll::ImuSample;
use leanest_sim::population::{family, Split, FAMILIES};

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// The opening straight's calibration window, s (the families' 12 s level
/// opening, less a margin).
const OPEN: (f64, f64) = (0.5, 10.0);

fn main() -> Res<()> {
    let mut seeds = 10;
    let mut time = 10.0;
    let mut fams: Vec<String> = FAMILIES
        .iter()
        .filter(|f| f.name.starts_with("motorcycle-"))
        .map(|f| f.name.to_string())
        .collect();
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let v = it.next().ok_or("missing value")?;
        match k.as_str() {
            "--seeds" => seeds = v.parse()?,
            "--time" => time = v.parse()?,
            "--families" => fams = v.split(',').map(str::to_string).collect(),
            _ => return Err(format!("unknown argument {k}").into()),
        }
    }
    println!("T = {time} s; per draw: imu, mean / rms err, offset, rms |e wz| raw -> offset removed (all x100, i.e. %)");
    for name in &fams {
        let fam = family(name).ok_or("no family")?;
        let (mut sum_raw, mut sum_cal, mut n) = (0.0, 0.0, 0);
        for seed in Split::Tune.seeds(seeds) {
            let draw = fam.draw(seed);
            let ride = draw.simulate(100.0, &mut |_| {})?;
            let col = |c: &str| ride.column(c).ok_or(format!("no {c}"));
            let (t, gx, gy, gz) = (col("t")?, col("gyro_x")?, col("gyro_y")?, col("gyro_z")?);
            let (ax, ay, az, v) = (col("acc_x")?, col("acc_y")?, col("acc_z")?, col("speed")?);
            let (roll, pitch) = (col("roll_ref")?, col("pitch_ref")?);
            let inw = |i: usize| t[i] - t[0] >= OPEN.0 && t[i] - t[0] <= OPEN.1;
            let idx: Vec<usize> = (0..t.len()).filter(|&i| inw(i)).collect();
            let mean = |c: &[f64]| idx.iter().map(|&i| c[i]).sum::<f64>() / idx.len() as f64;
            let (zy, zz) = (mean(gy), mean(gz));
            let (i0, i1) = (idx[0], idx[idx.len() - 1]);
            let dvdt = (v[i1] - v[i0]) / (t[i1] - t[i0]);
            let off = (mean(ax) - dvdt) / leanest_core::G;
            let mut f = GradeFilter::new(time, true);
            let (mut se, mut se2, mut sw_raw, mut sw_cal, mut m) = (0.0, 0.0, 0.0, 0.0, 0);
            for i in 0..t.len() {
                let dt = if i == 0 { 0.0 } else { t[i] - t[i - 1] };
                let s = ImuSample {
                    dt,
                    gyro_x: gx[i],
                    gyro_y: Some(gy[i]),
                    gyro_z: Some(gz[i]),
                    acc: Some(Body {
                        x: ax[i],
                        y: ay[i],
                        z: az[i],
                    }),
                    speed: v[i].is_finite().then_some(v[i]),
                    ..Default::default()
                };
                let c = s.clean();
                let sg = f.update(&c, Some(gy[i] - zy), Some(gz[i] - zz), roll[i]);
                if t[i] - t[0] > 12.0 {
                    let e = sg - roll[i].cos() * pitch[i].sin();
                    let w = gz[i] - zz;
                    se += e;
                    se2 += e * e;
                    sw_raw += (e * w).powi(2);
                    sw_cal += ((e - off) * w).powi(2);
                    m += 1;
                }
            }
            let mf = m as f64;
            let (raw, cal) = ((sw_raw / mf).sqrt(), (sw_cal / mf).sqrt());
            sum_raw += raw;
            sum_cal += cal;
            n += 1;
            println!(
                "  {name} {seed} {:<10} err {:>6.2} / {:>5.2}  offset {:>6.2}  |e wz| {:.3} -> {:.3} deg/s",
                draw.imu.name(),
                100.0 * se / mf,
                100.0 * (se2 / mf).sqrt(),
                100.0 * off,
                raw.to_degrees(),
                cal.to_degrees()
            );
        }
        println!(
            "{name}: mean rms |e wz| {:.3} -> {:.3} deg/s",
            (sum_raw / n as f64).to_degrees(),
            (sum_cal / n as f64).to_degrees()
        );
    }
    Ok(())
}
