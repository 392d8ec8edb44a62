//! Known motion and a known phone mounting, shared by the preset tests:
//! each writes the same ride in its app's format and checks what the
//! preset recovers against these formulas.

use leanest_core::G;
use leanest_io::preset::Mount;

/// Speed: rest 2 s, +1 m/s^2 to 8 m/s, cruise, -1 m/s^2 to rest at 58 s.
pub fn speed(t: f64) -> (f64, f64) {
    match t {
        t if t < 2.0 => (0.0, 0.0),
        t if t < 10.0 => (t - 2.0, 1.0),
        t if t < 50.0 => (8.0, 0.0),
        t if t < 58.0 => (58.0 - t, -1.0),
        _ => (0.0, 0.0),
    }
}

/// Lean (rad) and lean rate: 0.4 rad sine of 8 s period over 12..44 s.
pub fn lean(t: f64) -> (f64, f64) {
    let w = std::f64::consts::TAU / 8.0;
    if (12.0..44.0).contains(&t) {
        (
            0.4 * (w * (t - 12.0)).sin(),
            0.4 * w * (w * (t - 12.0)).cos(),
        )
    } else {
        (0.0, 0.0)
    }
}

/// Coordinated turn: yaw rate `g tan(roll) / v`, body rates
/// `[roll_rate, yaw_rate sin(roll), yaw_rate cos(roll)]`, specific force
/// `[dv/dt, 0, -g / cos(roll)]` (docs/methods.md section 0, FRD).
pub fn body(t: f64) -> ([f64; 3], [f64; 3], f64) {
    let ((v, dv), (r, dr)) = (speed(t), lean(t));
    let yaw = if v > 0.1 { G * r.tan() / v } else { 0.0 };
    (
        [dr, yaw * r.sin(), yaw * r.cos()],
        [dv, 0.0, -G / r.cos()],
        yaw,
    )
}

/// The true mounting: phone screen up, top towards the rider, turned 12 deg
/// about the vertical and tilted 5 deg about the forward axis.
pub fn true_mount() -> Mount {
    let (a, b) = (12f64.to_radians(), 5f64.to_radians());
    let n = [
        [a.sin(), -a.cos(), 0.0],
        [-a.cos(), -a.sin(), 0.0],
        [0.0, 0.0, -1.0],
    ];
    let tilt = [
        [1.0, 0.0, 0.0],
        [0.0, b.cos(), -b.sin()],
        [0.0, b.sin(), b.cos()],
    ];
    let mut rows = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            rows[i][j] = (0..3).map(|k| tilt[i][k] * n[k][j]).sum();
        }
    }
    Mount { rows }
}

/// `v_phone = R^T v_body`.
pub fn to_phone(m: &Mount, v: [f64; 3]) -> [f64; 3] {
    let r = m.rows;
    [0, 1, 2].map(|j| (0..3).map(|i| r[i][j] * v[i]).sum())
}

/// Integrated yaw (deg, clockwise from north) at `t`, 1 ms Euler steps.
pub fn course_deg(t: f64) -> f64 {
    let n = (t / 1e-3) as usize;
    let psi: f64 = (0..n).map(|k| body(k as f64 * 1e-3).2 * 1e-3).sum();
    (30.0 + psi.to_degrees()).rem_euclid(360.0)
}

pub fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d: f64 = (0..3).map(|i| a[i] * b[i]).sum();
    d.clamp(-1.0, 1.0).acos().to_degrees()
}

/// Largest angle between an estimated and a true body axis, deg.
pub fn mount_error_deg(est: &Mount, truth: &Mount) -> f64 {
    (0..3)
        .map(|i| angle_deg(est.rows[i], truth.rows[i]))
        .fold(0.0, f64::max)
}
