//! The rider's lean against the model's: a lead and a smoothing.
//!
//! Both GPS methods give a lean as a function of arc length,
//! `phi_model(x)`: the balance `atan(v(x)^2 k(x) / g)` of the steady
//! method, or the optimal control's roll. A rider does not follow it
//! exactly. Countersteering tips the machine before the path bends (a lead
//! `tau`), and a body does not snap from one lean to the next (a smoothing
//! over `sigma` s). With both, the lean at a fix at station `s` and speed
//! `v` is
//!
//! ```text
//! phi(t) = integral N(z) phi_model(s + v (tau + sigma z)) dz,   N = exp(-z^2/2) / sqrt(2 pi)
//! ```
//!
//! a Gaussian average of the model's lean around the led station, the
//! model read at its own speed there. It is computed by a rule on
//! `z = -3, -2.5, .., 3` with weights `N(z)` normalised to sum to one: its
//! nodes sit `v sigma / 2` apart, under a metre for `sigma` up to
//! 0.15 s at 12 m/s, closer than the 4 m between the curvature's knots,
//! and the tails beyond 3 sigma hold 0.3 % of the weight. The pipeline
//! smooths the steady balance so; the optimal control's roll it only
//! leads, since its pendulum already responds smoothly
//! ([`super::Params::lean_smoothing`]). Both `tau` and
//! `sigma` are measured for a rider from a ride with an IMU
//! (`leanest::gps_reference::estimate_lean_lead`); GPS alone observes
//! neither.

/// Nodes of the smoothing rule, in standard deviations.
const NODES: [f64; 13] = [
    -3.0, -2.5, -2.0, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0,
];

/// The rider's lean at a fix at station `s` with speed `v`, from the
/// model's lean `model(x)` at stations `x`, for a lean leading by `lead` s
/// and smoothed over `smoothing` s (module docs; `smoothing = 0` reads the
/// model once, at `s + v lead`).
pub fn rider_lean(model: impl Fn(f64) -> f64, s: f64, v: f64, lead: f64, smoothing: f64) -> f64 {
    let x = s + v * lead;
    if smoothing <= 0.0 {
        return model(x);
    }
    let (mut sum, mut weights) = (0.0, 0.0);
    for z in NODES {
        let w = (-0.5 * z * z).exp();
        sum += w * model(x + v * smoothing * z);
        weights += w;
    }
    sum / weights
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lean linear in arc length is unchanged by a symmetric smoothing,
    /// and read at the led station.
    #[test]
    fn a_ramp_is_only_shifted() {
        let model = |x: f64| 0.01 * x - 0.3;
        for sigma in [0.0, 0.05, 0.3] {
            let phi = rider_lean(model, 40.0, 12.0, 0.15, sigma);
            assert!((phi - model(40.0 + 1.8)).abs() < 1e-12, "{sigma}: {phi}");
        }
    }

    /// A step in the lean becomes the normal cumulative: three quarters of
    /// a standard deviation past it, `Phi(0.75)` = 0.7734 (the rule, whose
    /// nodes past the step are those from -0.5 up, gives 0.7761).
    #[test]
    fn a_step_becomes_the_gaussian_cumulative() {
        let step = |x: f64| if x >= 100.0 { 1.0 } else { 0.0 };
        let (v, sigma) = (10.0, 0.2);
        let phi = rider_lean(step, 100.0 + v * sigma * 0.75, v, 0.0, sigma);
        assert!((phi - 0.7734).abs() < 0.005, "{phi}");
        // Far from the step the smoothing changes nothing.
        assert_eq!(rider_lean(step, 200.0, v, 0.0, sigma), 1.0);
        assert_eq!(rider_lean(step, 0.0, v, 0.0, sigma), 0.0);
    }
}
