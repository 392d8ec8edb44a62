//! The plain GPS baseline a user would write instead of this crate: the
//! positions smoothed against time, differentiated twice, and the lean of
//! the balance, `atan(a_lat / g)`.
//!
//! The smoother is the discrete quintic smoothing spline
//! (Whittaker-Henderson of order 3): for each coordinate `y` it minimises
//! `sum (x_i - y_i)^2 + lambda sum (third difference of x)^2`, whose
//! normal matrix `I + lambda D3' D3` is banded (half-bandwidth 3). At a
//! uniform step `dt` its transfer function is
//! `1 / (1 + lambda (2 sin(w dt / 2))^6)`, so the cut-off `f_c` where the
//! amplitude is halved gives `lambda = (2 sin(pi f_c dt))^-6`. The fixes are treated as
//! uniform at their median step (a 20-line script would do the same);
//! velocity and acceleration are central differences on the real times,
//! and `a_lat = (v_n a_e - v_e a_n) / |v|` (positive turning right).

use crate::clothoid::banded::Banded;

/// Smooth `y` (samples at a uniform step) by the order-3 Whittaker
/// smoother with penalty `lambda` (fewer than four samples, or a system
/// that does not factor: returned unsmoothed).
fn whittaker3(y: &[f64], lambda: f64) -> Vec<f64> {
    let n = y.len();
    if n < 4 || lambda <= 0.0 {
        return y.to_vec();
    }
    let mut m = Banded::zeros(n, 3);
    for i in 0..n {
        m.add(i, i, 1.0);
    }
    // Each third difference x_j - 3 x_{j+1} + 3 x_{j+2} - x_{j+3} adds
    // lambda c c' over its four samples.
    let c = [-1.0, 3.0, -3.0, 1.0];
    for j in 0..n - 3 {
        for a in 0..4 {
            for b in 0..=a {
                m.add(j + a, j + b, lambda * c[a] * c[b]);
            }
        }
    }
    m.solve(y).unwrap_or_else(|| y.to_vec())
}

/// The smoothing penalty of cut-off `cutoff_hz` at step `dt` s (module
/// docs).
pub fn lambda_for(cutoff_hz: f64, dt: f64) -> f64 {
    let x = 2.0
        * (std::f64::consts::PI * cutoff_hz * dt)
            .min(std::f64::consts::FRAC_PI_2)
            .sin();
    x.powi(-6)
}

/// Central differences of `y` against `t` (one-sided at the ends).
fn derivative(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let dt = t[b] - t[a];
            if dt > 0.0 {
                (y[b] - y[a]) / dt
            } else {
                0.0
            }
        })
        .collect()
}

/// The baseline's lean at every fix, rad: positions `xy` (`[north, east]`,
/// m) at times `t` smoothed with cut-off `cutoff_hz`, then
/// `atan(a_lat / g)` with `g` = 9.81.
pub fn spline_lean(t: &[f64], xy: &[[f64; 2]], cutoff_hz: f64) -> Vec<f64> {
    let n = t.len().min(xy.len());
    if n < 3 {
        return vec![0.0; n];
    }
    let dt = crate::ocp::segments::median_interval(&t[..n]);
    let lambda = lambda_for(cutoff_hz, dt);
    let north: Vec<f64> = xy[..n].iter().map(|p| p[0]).collect();
    let east: Vec<f64> = xy[..n].iter().map(|p| p[1]).collect();
    let (sn, se) = (whittaker3(&north, lambda), whittaker3(&east, lambda));
    let (vn, ve) = (derivative(&t[..n], &sn), derivative(&t[..n], &se));
    let (an, ae) = (derivative(&t[..n], &vn), derivative(&t[..n], &ve));
    (0..n)
        .map(|i| {
            let v = vn[i].hypot(ve[i]);
            let alat = if v > 0.5 {
                (vn[i] * ae[i] - ve[i] * an[i]) / v
            } else {
                0.0
            };
            (alat / 9.81).atan()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle of radius 50 m at 15 m/s, 10 Hz: the balance is
    /// atan(v^2 / (R g)) = 24.6 deg, to the right when turning clockwise
    /// seen from above (north to east).
    #[test]
    fn a_circle_leans_at_its_balance() {
        let (r, v) = (50.0, 15.0);
        let t: Vec<f64> = (0..600).map(|i| i as f64 * 0.1).collect();
        let xy: Vec<[f64; 2]> = t
            .iter()
            .map(|&ti| {
                let a = v * ti / r;
                [r * a.sin(), r * (1.0 - a.cos())]
            })
            .collect();
        let lean = spline_lean(&t, &xy, 0.5);
        let want = (v * v / (r * 9.81)).atan();
        for &l in &lean[50..550] {
            assert!((l - want).abs() < 2e-3, "{l} vs {want}");
        }
    }

    /// A sine at the cut-off comes out of the smoother at half its
    /// amplitude, one at a tenth of it nearly whole, one at three times
    /// nearly gone (1 / (1 + 3^6) = 0.0014 of it).
    #[test]
    fn the_cutoff_halves_the_amplitude() {
        let (fc, dt) = (0.4, 0.1);
        let lambda = lambda_for(fc, dt);
        let gain = |f: f64| {
            let y: Vec<f64> = (0..4000)
                .map(|i| (2.0 * std::f64::consts::PI * f * i as f64 * dt).sin())
                .collect();
            let x = whittaker3(&y, lambda);
            // Away from the ends, the ratio of the RMS amplitudes.
            let r = |v: &[f64]| (v[1000..3000].iter().map(|a| a * a).sum::<f64>()).sqrt();
            r(&x) / r(&y)
        };
        assert!((gain(fc) - 0.5).abs() < 0.01, "{}", gain(fc));
        assert!(gain(fc / 10.0) > 0.99);
        assert!(gain(3.0 * fc) < 0.01);
    }
}
