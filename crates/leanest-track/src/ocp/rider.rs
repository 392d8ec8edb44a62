//! The rider's lean against the model's: a lead and a smoothing.
//!
//! Both GPS methods give a lean along the ride, `phi_model`: the balance
//! `atan(v^2 k / g)` of the steady method, or the optimal control's roll.
//! A rider does not follow it exactly. Countersteering tips the machine
//! before the path bends (a lead `tau`), and a body does not snap from one
//! lean to the next (a smoothing over `sigma` s). With both, the lean at a
//! fix is
//!
//! ```text
//! phi = integral N(z) phi_model(tau + sigma z) dz,   N = exp(-z^2/2) / sqrt(2 pi)
//! ```
//!
//! with `phi_model(d)` the model's lean `d` s after the fix: at the
//! station `s + v d` the fix's speed `v` carries it to, and for the steady
//! balance at the speed logged then, `v(t + d)` (the speed where the rider
//! leans, not the fix's own: riders brake into corners). It is computed by
//! a rule on `z = -3, -2.75, .., 3` with weights `N(z)` normalised to sum
//! to one: its nodes sit `v sigma / 4` apart, 3 m for the largest
//! smoothing accepted ([`super::MAX_LEAN_SMOOTHING`], 1 s) at 12 m/s and
//! under half a metre for a rider's 0.12 s, against the 4 m between the
//! curvature's knots; the tails beyond 3 sigma hold 0.3 % of the weight.
//! The pipeline smooths the steady balance so; the optimal control's roll
//! it only leads, since its pendulum already responds smoothly
//! ([`super::Params::lean_smoothing`]). Both `tau` and `sigma` are
//! measured for a rider from a ride with an IMU
//! (`leanest_eval::gps_reference::estimate_lean_lead`); GPS alone observes
//! neither.

/// Nodes of the smoothing rule, in standard deviations: -3 to 3 in
/// quarters.
const NODES: usize = 25;

/// The rider's lean at a fix from the model's lean `model(d)` `d` s after
/// it, for a lean leading by `lead` s and smoothed over `smoothing` s
/// (module docs; `smoothing = 0` reads the model once, at `lead`).
pub fn rider_lean(model: impl Fn(f64) -> f64, lead: f64, smoothing: f64) -> f64 {
    if smoothing <= 0.0 {
        return model(lead);
    }
    let (mut sum, mut weights) = (0.0, 0.0);
    for k in 0..NODES {
        let z = -3.0 + 0.25 * k as f64;
        let w = (-0.5 * z * z).exp();
        sum += w * model(lead + smoothing * z);
        weights += w;
    }
    sum / weights
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lean linear in time is unchanged by a symmetric smoothing, and
    /// read at the lead.
    #[test]
    fn a_ramp_is_only_shifted() {
        let model = |d: f64| 0.1 * d - 0.3;
        for sigma in [0.0, 0.05, 0.3] {
            let phi = rider_lean(model, 0.15, sigma);
            assert!((phi - model(0.15)).abs() < 1e-12, "{sigma}: {phi}");
        }
    }

    /// A step in the lean becomes the normal cumulative: 0.625 standard
    /// deviations past it, `Phi(0.625)` = 0.7340 (the rule, whose nodes
    /// past the step are those from -0.5 up, gives 0.7350).
    #[test]
    fn a_step_becomes_the_gaussian_cumulative() {
        let step = |d: f64| if d >= 0.0 { 1.0 } else { 0.0 };
        let sigma = 0.2;
        let phi = rider_lean(step, 0.625 * sigma, sigma);
        assert!((phi - 0.7340).abs() < 0.002, "{phi}");
        // Far from the step the smoothing changes nothing.
        assert_eq!(rider_lean(step, 1.0, sigma), 1.0);
        assert_eq!(rider_lean(step, -1.0, sigma), 0.0);
    }
}
