//! Steady-state baseline: the thin-disc balance of a steady turn on the same
//! fitted track, what a user would compute without any dynamics.
//!
//! ```text
//! roll     = atan(v^2 k / g)        (positive leaning right into a right turn)
//! acc_lat  = v^2 k                  (positive right)
//! acc_long = dv/dt = v dv/ds
//! ```
//!
//! ## The pendulum's inertia
//! The balance holds in a steady turn only. A lean cannot follow the
//! path's bends instantly: the bike-rider pendulum of the optimal-control
//! model ([`crate::ocp::model`]), linearised, is
//!
//! ```text
//! Ix phi'' = m h (g phi - ay)   =>   phi - T^2 phi'' = ay / g = phi_bal,   T^2 = Ix / (m g h)
//! ```
//!
//! Given the path, and so `phi_bal(t)`, the one bounded solution (the
//! equation has a growing mode forward and one backward in time) is the
//! balance averaged by the two-sided exponential kernel, the Green's
//! function of `1 - T^2 d^2/dt^2`:
//!
//! ```text
//! phi(t) = integral exp(-|u| / T) / (2 T) phi_bal(t + u) du
//! ```
//!
//! ([`pendulum_lean`]). It leaves a steady turn's balance and a linear ramp
//! unchanged, lowers a lean varying at `w` rad/s by `1 / (1 + T^2 w^2)`, and
//! has no free parameter: `T` is the machine's (0.30 s for the road bike,
//! 0.29 s for the motorcycle). The steady method of the pipeline reports
//! this lean unless the rider's smoothing is given (`--lean-smoothing`,
//! measured against the plain balance, so holding the pendulum's response
//! already); `T = 0` is the paper's balance.

use leanest_core::G;

/// Balance roll of a steady turn, `atan(v^2 k / g)`, rad.
pub fn steady_roll(speed: f64, curvature: f64) -> f64 {
    (speed * speed * curvature / G).atan()
}

/// Nodes of the exponential kernel's rule on each side, at `(k + 1/2) / 4`
/// time constants: out to 12, beyond which `exp(-12)` = 6e-6 of the
/// weight and 0.05 % of the second moment (`e^-x (x^2 + 2x + 2) / 2`)
/// are left.
const PENDULUM_NODES: usize = 48;

/// Time constant `T = sqrt(Ix / (m g h))` of the linearised pendulum of
/// roll inertia `roll_inertia` about the contact line (kg m^2), mass `mass`
/// (kg) with its centre `cog_height` (m) above the ground, s (module docs).
pub fn pendulum_time(roll_inertia: f64, mass: f64, cog_height: f64) -> f64 {
    (roll_inertia / (mass * G * cog_height)).sqrt()
}

/// The lean of the pendulum of time constant `tau` (s) whose balance `d` s
/// from now is `balance(d)`: the bounded solution of
/// `phi - tau^2 phi'' = phi_bal` (module docs), by the midpoint rule on
/// the kernel `exp(-x) / 2`, `x = |u| / tau`, with its weights normalised
/// so a constant balance is returned exactly. `tau <= 0` reads the
/// balance at `d = 0`.
pub fn pendulum_lean(balance: impl Fn(f64) -> f64, tau: f64) -> f64 {
    if tau.is_nan() || tau <= 0.0 {
        return balance(0.0);
    }
    let (mut sum, mut weights) = (0.0, 0.0);
    for k in 0..PENDULUM_NODES {
        let x = 0.25 * (k as f64 + 0.5);
        let w = (-x).exp();
        sum += w * (balance(tau * x) + balance(-tau * x));
        weights += 2.0 * w;
    }
    sum / weights
}

/// The baseline along a track sampled at arc lengths `s` (strictly
/// increasing), with speed and curvature there.
#[derive(Debug, Clone, PartialEq)]
pub struct Steady {
    /// Roll, rad.
    pub roll: Vec<f64>,
    /// Lateral acceleration, m/s^2.
    pub acc_lat: Vec<f64>,
    /// Longitudinal acceleration, m/s^2 (central differences of v^2/2 over s).
    pub acc_long: Vec<f64>,
}

/// Why the baseline could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SteadyError {
    /// The three inputs differ in length.
    #[error("steady baseline: s, speed and curvature differ in length ({0}, {1}, {2})")]
    Length(usize, usize, usize),
    /// Arc length does not increase at this index.
    #[error("steady baseline: arc length does not increase at index {0}")]
    NotIncreasing(usize),
}

/// The steady baseline on `(s, speed, curvature)`.
pub fn steady(s: &[f64], speed: &[f64], curvature: &[f64]) -> Result<Steady, SteadyError> {
    let n = s.len();
    if speed.len() != n || curvature.len() != n {
        return Err(SteadyError::Length(n, speed.len(), curvature.len()));
    }
    if let Some(i) =
        (1..n).find(|&i| s[i].partial_cmp(&s[i - 1]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(SteadyError::NotIncreasing(i));
    }
    let roll = speed
        .iter()
        .zip(curvature)
        .map(|(&v, &k)| steady_roll(v, k))
        .collect();
    let acc_lat = speed
        .iter()
        .zip(curvature)
        .map(|(&v, &k)| v * v * k)
        .collect();
    // d(v^2/2)/ds = v dv/ds = dv/dt.
    let acc_long = (0..n)
        .map(|i| {
            if n < 2 {
                return 0.0;
            }
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            0.5 * (speed[b] * speed[b] - speed[a] * speed[a]) / (s[b] - s[a])
        })
        .collect();
    Ok(Steady {
        roll,
        acc_lat,
        acc_long,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balance_of_a_right_turn() {
        // v^2 k = g gives 45 degrees, leaning right.
        let v = 10.0;
        let k = G / (v * v);
        assert!((steady_roll(v, k) - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        assert!((steady_roll(v, -k) + std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    }

    /// A balance quadratic in time, `c0 + c2 d^2`, is met by the pendulum
    /// at `phi = c0 + 2 c2 T^2` (then `phi'' = 2 c2` and
    /// `phi - T^2 phi'' = c0 + c2 d^2`); a sinusoid of `w` rad/s is lowered
    /// by `1 / (1 + T^2 w^2)`. The tolerances are the midpoint rule's on
    /// the kernel's moments (`h^2 / 24` = 0.3 % relative, `h` = 1/4).
    #[test]
    fn pendulum_lean_solves_the_linear_pendulum() {
        let tau = 0.3;
        let (c0, c2) = (0.2, 0.5);
        let phi = pendulum_lean(|d| c0 + c2 * d * d, tau);
        let exact = c0 + 2.0 * c2 * tau * tau;
        assert!(
            (phi - exact).abs() < 5e-3 * 2.0 * c2 * tau * tau,
            "{phi} vs {exact}"
        );
        for w in [1.0, 3.0, 8.0] {
            let phi = pendulum_lean(|d: f64| (w * d).cos(), tau);
            let exact = 1.0 / (1.0 + tau * tau * w * w);
            assert!((phi - exact).abs() < 5e-3, "w {w}: {phi} vs {exact}");
        }
        // A steady turn and a ramp are unchanged; no inertia reads now.
        assert!((pendulum_lean(|_| 0.4, tau) - 0.4).abs() < 1e-15);
        assert!((pendulum_lean(|d| 0.1 + 0.7 * d, tau) - 0.1).abs() < 1e-12);
        assert_eq!(pendulum_lean(|d| d + 1.0, 0.0), 1.0);
    }

    /// The motorcycle preset's pendulum (130 kg m^2, 270 kg, 0.6 m):
    /// `sqrt(130 / (270 * 9.80665 * 0.6))` = 0.2861 s; a point mass
    /// (`Ix = m h^2`) gives `sqrt(h / g)`.
    #[test]
    fn pendulum_time_of_the_motorcycle() {
        let tau = pendulum_time(130.0, 270.0, 0.6);
        assert!((tau - 0.2861).abs() < 1e-4, "{tau}");
        let point = pendulum_time(270.0 * 0.36, 270.0, 0.6);
        assert!((point - (0.6 / G).sqrt()).abs() < 1e-12, "{point}");
    }

    #[test]
    fn constant_acceleration_is_recovered() {
        // v^2 = v0^2 + 2 a s exactly, so the central difference of v^2/2 is exact.
        let a = 0.7;
        let s: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let v: Vec<f64> = s.iter().map(|s| (25.0 + 2.0 * a * s).sqrt()).collect();
        let st = steady(&s, &v, &vec![0.0; 50]).unwrap();
        assert!(st.acc_long.iter().all(|x| (x - a).abs() < 1e-12));
        assert!(steady(&s, &v, &[0.0]).is_err());
    }
}
