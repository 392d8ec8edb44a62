//! Longitudinal tyre force from slip (magic formula) and its slope.
//!
//! Slip ratio `k = (omega Re - v) / max(v, V_SLIP)`: positive driving,
//! `-1` for a locked wheel. The floor `V_SLIP` keeps the slip finite near
//! standstill (where the force then acts like a stiff viscous contact).

use super::params::TyreParams;

/// Speed below which the slip denominator is held, m/s.
pub const V_SLIP: f64 = 1.0;

/// Slip ratio of a wheel turning at `omega` (rad/s) with radius `re` at
/// ground speed `v`.
pub fn slip(omega: f64, re: f64, v: f64) -> f64 {
    (omega * re - v) / v.max(V_SLIP)
}

/// Force per unit load `Fx/Fz` at slip `k`, and its derivative `d(Fx/Fz)/dk`.
pub fn force_ratio(t: &TyreParams, k: f64) -> (f64, f64) {
    let (c, d, e) = (t.shape, t.peak * t.mu_scale, t.curvature);
    let b = t.slip_stiffness / (c * d);
    let bk = b * k;
    let inner = bk - e * (bk - bk.atan());
    let f = d * (c * inner.atan()).sin();
    // d inner/dk = b (1 - e + e / (1 + bk^2)).
    let dinner = b * (1.0 - e + e / (1.0 + bk * bk));
    let df = d * (c * inner.atan()).cos() * c / (1.0 + inner * inner) * dinner;
    (f, df)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_at_zero_is_the_slip_stiffness_and_peak_is_d() {
        let t = TyreParams::default();
        let (f0, df0) = force_ratio(&t, 0.0);
        assert_eq!(f0, 0.0);
        // B C D = Kx by construction.
        assert!((df0 - t.slip_stiffness).abs() < 1e-9);
        let peak = (0..2000)
            .map(|i| force_ratio(&t, i as f64 * 0.0005).0)
            .fold(0.0, f64::max);
        // sin reaches 1 inside [0, 1]: the peak is D to grid resolution.
        assert!((peak - t.peak).abs() < 1e-4, "{peak}");
        // Odd.
        assert!((force_ratio(&t, -0.05).0 + force_ratio(&t, 0.05).0).abs() < 1e-12);
        let h = 1e-6;
        let num = (force_ratio(&t, 0.03 + h).0 - force_ratio(&t, 0.03 - h).0) / (2.0 * h);
        assert!((num - force_ratio(&t, 0.03).1).abs() < 1e-5);
    }
}
