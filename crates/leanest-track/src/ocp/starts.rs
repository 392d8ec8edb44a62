//! Two structured starts per window, the cheaper answer kept.
//!
//! The no-pedalling cap `W_n <= cap(phi)` gives the problem several local
//! minima at a corner whose balance `v^2 k / g` lies near the cap's band
//! (`no_pedal_roll - no_pedal_width .. no_pedal_roll`): the rider may lean
//! past the band and coast, or stay under it and pedal, and along an arc
//! ridden at the band the roll may cross it many times. Which minimum a
//! Gauss-Newton path reaches depends on its start:
//!
//! * **Steady start** (the warm start as given): the roll at the balance.
//!   Where the balance is past the band, projecting the power under the
//!   cap ([`super::continuation`]) sets `W_n = 0` along the arc, so the
//!   start coasts through it, and the solve stays near a coasting
//!   minimum. On the 300 m corner (balance 15.0 deg, band 12-15 deg) it
//!   ends at J = 6.858 where IPOPT from its cold start ends at 4.258
//!   (`bench ocp`): the roll hops past 15 deg and back several times
//!   along the arc, each hop a coasting spell the speed term pays for.
//! * **Cap-free start**: the same guess with its roll held at the band's
//!   lower edge, `|phi| <= no_pedal_roll - no_pedal_width`, where the cap
//!   is 1 and the guess keeps the power that holds the reference speed.
//!   Its feedback rollout then leans to the balance only where the path
//!   needs it, and the solve starts from a pedalling rider. On the corner
//!   it ends at J = 4.2522, under IPOPT's 4.2576, in 34 iterations.
//!
//! Neither start's minimum is the lower everywhere (the simulated
//! criterium and descent end lower from the steady start), so both are
//! solved and the lower cost at the requested problem is kept, a
//! converged answer before an unconverged one. Both answers are stationary
//! points of the same cost, so this is a choice between local minima, not
//! a change of the problem. The second solve is skipped when the guess
//! never leans past the band's lower edge (it would be the same start),
//! and when [`SolverSettings::cap_free_start`] is off.
//!
//! [`SolverSettings::cap_free_start`]: super::params::SolverSettings::cap_free_start

use super::continuation::solve_stages;
use super::model::{Control, State, PHI};
use super::params::Params;
use super::problem::Track;
use super::solver::{trajectory_cost, Stage};
use super::OcpError;

/// `guess` with its roll (after the fixed initial state) held inside the
/// band where the cap is 1; `None` when no node leans past it.
pub(super) fn cap_free(
    guess: &(Vec<State>, Vec<Control>),
    p: &Params,
) -> Option<(Vec<State>, Vec<Control>)> {
    let lim = p.no_pedal_roll - p.no_pedal_width;
    let mut g = guess.clone();
    let mut changed = false;
    for x in g.0.iter_mut().skip(1) {
        if x[PHI].abs() > lim {
            x[PHI] = x[PHI].clamp(-lim, lim);
            changed = true;
        }
    }
    changed.then_some(g)
}

/// Solve `track` from `guess` and from its [`cap_free`] copy (module
/// docs), keeping the better answer; the iterations of both add up
/// (a second solve that errs does not report its own, so they are left
/// out). Errs only when both solves err (with the steady start's error).
pub(super) fn solve_starts(
    track: &Track,
    p: &Params,
    guess: (Vec<State>, Vec<Control>),
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Stage, OcpError> {
    let second = if p.solver.cap_free_start {
        cap_free(&guess, p)
    } else {
        None
    };
    let first = solve_stages(track, p, guess, progress);
    let Some(second) = second else {
        return first;
    };
    let done = first.as_ref().map_or(0, |s| s.2.iterations);
    let mut prog = |it: usize, j: f64| progress(done + it, j);
    let other = solve_stages(track, p, second, &mut prog);
    let cost = |s: &Stage| trajectory_cost(track, &s.0, &s.1, p);
    match (first, other) {
        (Ok(a), Ok(b)) => {
            let total = a.2.iterations + b.2.iterations;
            let b_better = match (a.2.converged, b.2.converged) {
                (false, true) => true,
                (true, false) => false,
                _ => cost(&b) < cost(&a),
            };
            let mut best = if b_better { b } else { a };
            best.2.iterations = total;
            Ok(best)
        }
        (Ok(mut a), Err(_)) => {
            a.2.iterations = done;
            Ok(a)
        }
        (Err(_), Ok(b)) => Ok(b),
        (Err(e), Err(_)) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ocp::compare::corner_300m;
    use crate::ocp::solver::warm_start;

    /// The cap-free copy holds every roll at the band's lower edge and
    /// changes nothing else; a guess that never leans past it has none.
    #[test]
    fn the_cap_free_start_only_clips_the_roll() {
        let p = Params::default();
        let t = corner_300m(0.5).expect("track");
        let g = warm_start(&t, &p);
        let c = cap_free(&g, &p).expect("the corner leans past 12 deg");
        let lim = p.no_pedal_roll - p.no_pedal_width;
        for (a, b) in g.0.iter().zip(&c.0) {
            assert!(b[PHI].abs() <= lim + 1e-15);
            for i in (0..a.len()).filter(|&i| i != PHI) {
                assert_eq!(a[i], b[i]);
            }
        }
        assert_eq!(g.1, c.1);
        let straight = Track::sample(100.0, 0.5, |_| (0.0, 0.0, 10.0)).expect("track");
        assert!(cap_free(&warm_start(&straight, &p), &p).is_none());
    }

    /// On the 300 m corner the kept answer is the cap-free start's lower
    /// minimum, and no higher than either start alone.
    #[test]
    fn the_lower_of_the_two_minima_is_kept() {
        let p = Params::default();
        let t = corner_300m(0.5).expect("track");
        let g = warm_start(&t, &p);
        let cost = |s: &Stage| trajectory_cost(&t, &s.0, &s.1, &p);
        let steady = solve_stages(&t, &p, g.clone(), &mut |_, _| {}).expect("steady");
        let free = solve_stages(&t, &p, cap_free(&g, &p).expect("clip"), &mut |_, _| {})
            .expect("cap-free");
        let both = solve_starts(&t, &p, g, &mut |_, _| {}).expect("both");
        assert!(both.2.converged);
        assert_eq!(cost(&both), cost(&steady).min(cost(&free)));
        assert_eq!(both.2.iterations, steady.2.iterations + free.2.iterations);
        // The two are different minima (6.86 and 4.25 when this was
        // written), not one minimum at two tolerances (1e-3 of J).
        assert!(
            cost(&free) < 0.9 * cost(&steady),
            "{} {}",
            cost(&free),
            cost(&steady)
        );
    }
}
