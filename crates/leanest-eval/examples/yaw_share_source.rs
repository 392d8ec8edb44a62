//! Where the gyro-ratio roll's yaw share comes from in the simulator
//! (issue 20): for each tune draw, the least-squares `(wy, wz)` the blend
//! forms from the four pitch/yaw gyros, written as `M (wx, wy, wz)` with the
//! drawn channels' actual axes and gains (the sensor model, not a fit), and
//! the bias that puts on the ratio roll in a steady turn,
//!
//! ```text
//! atan((M_yx wx + M_yy wy + M_yz wz)/(M_zx wx + M_zy wy + M_zz wz)) - phi
//!   ~ cos^2(phi) M_yz + sin(phi) cos(phi) (M_yy - M_zz) - sin^2(phi) M_zy
//! ```
//!
//! (steady turn: `wx = 0`, `wy = sin(phi) r`, `wz = cos(phi) r`; first
//! order in `M - I`). Only tune seeds are drawn.
//!
//! ```text
//! cargo run --release -p leanest-eval --example yaw_share_source -- [--seeds 20]
//! ```

use leanest_sim::population::{family, Split};
use leanest_sim::sensors::gyro::GyroSet;

const H: f64 = std::f64::consts::FRAC_1_SQRT_2;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut seeds = 20;
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let v = it.next().ok_or("missing value")?;
        match k.as_str() {
            "--seeds" => seeds = v.parse()?,
            _ => return Err(format!("unknown argument {k}").into()),
        }
    }
    println!("family seed imu M_yz M_yy-M_zz M_zy M_yx M_zx | ratio bias at 0/20/40 deg, deg");
    for name in [
        "motorcycle-track",
        "motorcycle-circles",
        "motorcycle-slalom",
        "motorcycle-country",
    ] {
        let fam = family(name).ok_or("no family")?;
        for seed in Split::Tune.seeds(seeds) {
            let d = fam.draw(seed);
            let s = &d.config.sensors;
            let set = GyroSet::new(&s.gyro, s.errors, seed, 1e-3);
            let ch = set.channels();
            // Rows: each channel's gain times its actual axis; u its
            // nominal direction in the (y, z) plane.
            let dirs = [(1, 1.0, 0.0), (2, 0.0, 1.0), (3, H, H), (4, -H, H)];
            let mut m = [[0.0; 3]; 2];
            for (i, uy, uz) in dirs {
                let a = ch[i].axis();
                let g = ch[i].gain();
                for k in 0..3 {
                    // A = 2 I with all four: (wy, wz) = (sum u_i g_i a_i . w)/2.
                    m[0][k] += 0.5 * uy * g * a[k];
                    m[1][k] += 0.5 * uz * g * a[k];
                }
            }
            let bias = |phi: f64| {
                let (wy, wz) = (phi.sin(), phi.cos());
                let y = m[0][1] * wy + m[0][2] * wz;
                let z = m[1][1] * wy + m[1][2] * wz;
                ((y / z).atan() - phi).to_degrees()
            };
            println!(
                "{name} {seed} {:<10} {:+.4} {:+.4} {:+.4} {:+.4} {:+.4} | {:+.2} {:+.2} {:+.2}",
                d.imu.name(),
                m[0][2],
                m[0][1] - m[1][2],
                m[1][1],
                m[0][0],
                m[1][0],
                bias(0.0),
                bias(20f64.to_radians()),
                bias(40f64.to_radians()),
            );
        }
    }
    Ok(())
}
