//! One track (or window) solved from a guess at the no-pedalling cap:
//! directly, or by a continuation over the cap.
//!
//! The no-pedalling cap `W_n <= cap(phi)` makes the problem nonconvex (the
//! power bound depends on the roll), so the solve is tried in two ways:
//!
//! 1. **Direct**: Gauss-Newton at the requested cap from the guess with
//!    its power projected under the cap, for at most
//!    [`SolverSettings::direct_iterations`]. Most windows converge so.
//! 2. **Continuation**, if the direct solve stalls (iteration limit) or
//!    cannot roll its start out: first without the cap, then with the
//!    cap's smooth step at twice its width, then at the requested width,
//!    each stage warm-started from the last with its power projected under
//!    the stage's cap. It is the slower, surer path (40-80 iterations a
//!    window) and always starts again from the guess.
//!
//! Both end with the same stopping test at the requested cap
//! ([`super::solver`]): a converged answer is a stationary point of the
//! same cost either way. With the cap the problem has several local minima
//! at some corners (leaning past 15 degrees and coasting, or staying under
//! the cap's step and pedalling), and which one a path ends in is a matter
//! of the path: the continuation's own answer can move between them when
//! the window overlap changes by a few metres. Neither path's minima are
//! the lower throughout, in cost or in roll error (tests/ocp.rs compares
//! them), and the direct solve takes fewer iterations, so it goes first.
//!
//! Only the last stage's stopping test decides `converged`; the iterations
//! of every attempt and stage add up.
//!
//! [`SolverSettings::direct_iterations`]: super::params::SolverSettings::direct_iterations

use super::model::{power_cap, Control, State, PHI, POWER};
use super::params::Params;
use super::problem::Track;
use super::solver::{solve_stage, Stage};
use super::{Divergence, OcpError, TrackError};

/// `guess` with its power projected under the cap of `p`, `W_n <= cap(phi)`,
/// and its first state set to `x0`.
///
/// A stage that starts where its cap is violated (the last stage's rider
/// pedalled while leaning where this cap forbids it) first pays that
/// violation's penalty in tens of short Gauss-Newton steps, more than a
/// whole solve from a start under the cap takes. The initial state
/// is data, not a guess: a window starts where the previous one's solution
/// is.
fn under_cap(
    mut guess: (Vec<State>, Vec<Control>),
    x0: State,
    p: &Params,
) -> (Vec<State>, Vec<Control>) {
    for x in guess.0.iter_mut() {
        x[POWER] = x[POWER].min(power_cap(x[PHI], p).0);
    }
    if let Some(first) = guess.0.first_mut() {
        *first = x0;
    }
    guess
}

/// Solve `track` from `guess` (module docs), whose first state
/// `guess.0[0]` is the fixed initial state. `progress(iteration, cost)` is
/// called after every accepted step, counting all attempts' iterations.
pub(super) fn solve_stages(
    track: &Track,
    p: &Params,
    guess: (Vec<State>, Vec<Control>),
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Stage, OcpError> {
    let x0 = *guess
        .0
        .first()
        .ok_or_else(|| OcpError::from(TrackError::EmptyGuess))?;
    let mut done = 0;
    if p.solver.direct_iterations > 0 {
        let mut direct = *p;
        direct.solver.max_iterations = p.solver.direct_iterations.min(p.solver.max_iterations);
        match solve_stage(track, &direct, under_cap(guess.clone(), x0, p), progress) {
            Ok(r) if r.2.converged => return Ok(r),
            // Stalled: its iterations were spent, the continuation follows.
            Ok(r) => done = r.2.iterations,
            Err(OcpError::Diverged(_)) => {}
            Err(e) => return Err(e),
        }
    }
    let mut guess = guess;
    let mut stages = Vec::new();
    let mut free = *p;
    // A cap above any reachable lean (the model's lean is bounded by the
    // lateral-acceleration bound, atan(ay_max / g) < 45 degrees).
    free.no_pedal_roll = std::f64::consts::FRAC_PI_2;
    free.no_pedal_width = p.no_pedal_width.min(0.5);
    stages.push(free);
    if 2.0 * p.no_pedal_width < p.no_pedal_roll {
        let mut wide = *p;
        wide.no_pedal_width = 2.0 * p.no_pedal_width;
        stages.push(wide);
    }
    stages.push(*p);
    let mut last = None;
    let n_stages = stages.len();
    for (i, sp) in stages.iter_mut().enumerate() {
        // Intermediate stages only make a guess: a looser stop saves
        // iterations that the next stage would undo anyway.
        if i + 1 < n_stages {
            sp.solver.tolerance *= 100.0;
            sp.solver.newton_tolerance = 0.0;
        }
        guess = under_cap(guess, x0, sp);
        let mut prog = |it: usize, j: f64| progress(done + it, j);
        let (xs, us, mut conv) = solve_stage(track, sp, guess, &mut prog)?;
        done += conv.iterations;
        conv.iterations = done;
        guess = (xs, us);
        last = Some(conv);
    }
    let last = last.ok_or_else(|| OcpError::from(Divergence::NoStage))?;
    Ok((guess.0, guess.1, last))
}
