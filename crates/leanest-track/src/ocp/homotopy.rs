//! A window the direct and continued solves cannot start: reached through
//! a homotopy in its curvature.

use super::continuation::solve_stages;
use super::model::{Control, State};
use super::params::Params;
use super::problem::Track;
use super::solver::warm_start;
use super::{Divergence, OcpError};

/// Curvature scales of [`curvature_homotopy`]; the last is the track itself.
const CURVATURE_HOMOTOPY: [f64; 4] = [0.25, 0.5, 0.75, 1.0];

/// Solve `track` from the initial state `x0` through a homotopy in its
/// curvature: the steady warm start of the track with its curvature scaled
/// by [`CURVATURE_HOMOTOPY`]'s first factor, then each solution as the
/// guess for the next factor, ending on the track itself (so the result
/// solves the actual problem; only its starting point differs). The
/// iterations of every stage are counted (each stage may use the full
/// iteration budget, so a window solved this way can take up to four
/// times `max_iterations`; the failed attempts before it are not counted).
pub(super) fn curvature_homotopy(
    track: &Track,
    p: &Params,
    x0: State,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<super::solver::Stage, OcpError> {
    let mut guess: Option<(Vec<State>, Vec<Control>)> = None;
    let mut done = 0;
    let mut last = None;
    for c in CURVATURE_HOMOTOPY {
        let scaled = Track {
            curvature: track.curvature.iter().map(|k| k * c).collect(),
            ..track.clone()
        };
        let g = guess.take().unwrap_or_else(|| {
            let (mut gx, gu) = warm_start(&scaled, p);
            gx[0] = x0;
            (gx, gu)
        });
        let mut prog = |it: usize, j: f64| progress(done + it, j);
        let (xs, us, mut conv) = solve_stages(&scaled, p, g, &mut prog)?;
        done += conv.iterations;
        conv.iterations = done;
        guess = Some((xs, us));
        last = Some(conv);
    }
    match (guess, last) {
        (Some((xs, us)), Some(conv)) => Ok((xs, us, conv)),
        _ => Err(OcpError::Diverged(Divergence::NoHomotopyStage)),
    }
}
