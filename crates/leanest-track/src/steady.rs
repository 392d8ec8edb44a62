//! Steady-state baseline: the thin-disc balance of a steady turn on the same
//! fitted track, what a user would compute without any dynamics.
//!
//! ```text
//! roll     = atan(v^2 k / g)        (positive leaning right into a right turn)
//! acc_lat  = v^2 k                  (positive right)
//! acc_long = dv/dt = v dv/ds
//! ```

use leanest_core::G;

/// Balance roll of a steady turn, `atan(v^2 k / g)`, rad.
pub fn steady_roll(speed: f64, curvature: f64) -> f64 {
    (speed * speed * curvature / G).atan()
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
