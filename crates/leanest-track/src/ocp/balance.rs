//! The plausibility check on a solved window: its roll stays within reach
//! of the balance, else the solve found the problem's mirrored minimum.

use super::model::{State, PHI};
use super::{Divergence, OcpError};

/// Largest departure of a window's solved roll from its steady warm start
/// (the balance on the fitted path) that is still a solution, rad (45 deg).
///
/// The machine's lean follows the balance through its roll pendulum,
/// `phi - T^2 phi'' = phi_bal` (docs/methods.md section 2.7): at the
/// fastest flick a rider makes, the balance swinging 100 deg in 1 s, a
/// lag of `T` = 0.3 s leaves the lean some 30 deg behind. A solved roll
/// 45 deg or more away from the balance is the problem's mirrored
/// minimum, the machine leaning out of the turn, which a speed glitch in
/// the input can tip the solver into (Grattan's `.sa` at 385 s: the
/// logged speed falls from 18 to 7.7 m/s and back in a second, 2.5 g,
/// and the window's roll swung from -55 to +55 deg against a -50 deg
/// balance). On the shared real rides the largest departure of an
/// accepted window is 28 deg. Not tuned: the bound follows from the
/// pendulum, and the window it rejects is halved, then falls back to the
/// steady estimate with this as the reason.
pub const MAX_BALANCE_DEPARTURE: f64 = 45.0 * core::f64::consts::PI / 180.0;

/// `Err` when `solved` leaves the steady guess `steady` by more than
/// [`MAX_BALANCE_DEPARTURE`] in roll at any node.
pub(super) fn check_balance(
    solved: super::solver::Stage,
    steady: &[State],
) -> Result<super::solver::Stage, OcpError> {
    let departure = solved
        .0
        .iter()
        .zip(steady)
        .map(|(x, g)| (x[PHI] - g[PHI]).abs())
        .fold(0.0, |m: f64, d| {
            if m.is_nan() || d.is_nan() {
                f64::NAN
            } else {
                m.max(d)
            }
        });
    // A NaN roll is no solution either.
    if departure.is_nan() || departure > MAX_BALANCE_DEPARTURE {
        return Err(OcpError::Diverged(Divergence::OffBalance {
            departure_deg: departure.to_degrees(),
        }));
    }
    Ok(solved)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ocp::solution::Convergence;

    fn stage(rolls: &[f64]) -> super::super::solver::Stage {
        let xs = rolls
            .iter()
            .map(|&r| {
                let mut x = State::zeros();
                x[PHI] = r.to_radians();
                x
            })
            .collect();
        let conv = Convergence {
            converged: true,
            iterations: 1,
            cost: 0.0,
            predicted_decrease: 0.0,
            kkt_residual: 0.0,
        };
        (xs, Vec::new(), conv)
    }

    #[test]
    fn a_lean_lagging_the_balance_is_kept() {
        // 30 deg behind a flick: the pendulum's lag, a solution.
        let steady = stage(&[0.0, -50.0, 50.0]).0;
        assert!(check_balance(stage(&[0.0, -20.0, 20.0]), &steady).is_ok());
    }

    #[test]
    fn the_mirrored_lean_is_rejected_with_its_departure() {
        let steady = stage(&[-50.0, -50.0]).0;
        match check_balance(stage(&[-50.0, 54.6]), &steady) {
            Err(OcpError::Diverged(Divergence::OffBalance { departure_deg })) => {
                assert!((departure_deg - 104.6).abs() < 1e-9, "{departure_deg}")
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_nan_roll_is_rejected() {
        let steady = stage(&[0.0, 0.0, 0.0]).0;
        assert!(check_balance(stage(&[0.0, f64::NAN, 1.0]), &steady).is_err());
    }
}
