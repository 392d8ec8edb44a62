//! A third path to a window's minimum: a continuation in the lateral
//! weight, the lower of it and today's two starts kept (issue 17).
//!
//! The no-pedalling cap gives the problem many local minima, and from the
//! steady warm start ([`super::starts`]) the solve stays in the basin of
//! its first rollout. On the simulated criterium that rollout coasts
//! through a chicane past the cap, the speed sags far below the
//! reference, and the solve makes up for it by riding faster before the
//! chicane: J = 43.97 where IPOPT, from the same start, converges at 40.43.
//!
//! The lateral term of the stage cost is `(n / dw_n)^2`. With `dw_n`
//! scaled by `s`, a lateral offset costs `1/s^2` as much, so the rider may
//! widen the line through a chicane, which lowers the balance roll
//! `v^2 k / g` (the path's curvature falls as its radius grows) under the
//! cap at the same speed: the relaxed problem has fewer minima that trade
//! speed for coasting, and its solve reaches one that keeps the speed.
//! Each stage `s = 4, 2`, then the problem itself (`s = 1`), starts from
//! the last stage's answer, a homotopy that follows that low-speed-error
//! minimum as the line is pulled back onto the path. A relaxed stage is
//! solved along one Gauss-Newton path from the last answer (below,
//! "Cost"); the problem itself as a window of the ride is (the two starts
//! of [`super::starts`], so the cap-free copy of the chain's answer is
//! tried too, and the curvature homotopy if both diverge). On session
//! 29's tree, with every stage solved as a window, that was the mechanism
//! on the criterium (stages 27.93, 29.10, then 32.49). On the descent it
//! was not: there the
//! `s = 4` stage ends in a poor minimum (J = 281.7 at its own weights,
//! against 79.3 for today's answer at the unrelaxed ones, after 622
//! iterations), `s = 2` at 90.33, and the last stage's cap-free copy of
//! that answer is what reaches 77.16: a lucky path, not a derived one.
//! Nothing guarantees the followed minimum is the
//! lowest of the final problem (a homotopy path can fold), so the answer
//! of today's two starts is solved too and the lower cost at the requested
//! problem is kept (a converged answer before an unconverged one): when
//! today's solve converged the result is never above it, and it is a
//! stationary point of the same cost, checked by the same stopping test
//! (a lower but unconverged answer loses to a converged one).
//!
//! **Cost** (`ocp::work` counters, `examples/ocp_basin.rs` on the dumps
//! of `bench ocp --only criterium,descent` on the tree of commit 026f59f,
//! after the position fit's speed penalty changed the simulated tracks;
//! machine loaded, wall seconds inflated alike). One Gauss-Newton iteration is
//! one Riccati sweep (70 % of the time) and 3-4 line-search rollouts
//! (30 %); the time follows the iterations (today's criterium 133 it,
//! 143 sweeps, 2.6 s; the chain with both starts per stage 581 it, 613
//! sweeps, 10.0 s; descent 124 it / 8.3 s against 647 it / 26.9 s), and
//! the solves that diverge (5 of 24 on the descent) add only the
//! sweeps' 15 % over the iterations. Solved as a window, each relaxed
//! stage ran 8 Gauss-Newton solves (two starts, each the direct solve
//! and, when it stalls at `direct_iterations`, the three-stage
//! continuation from the guess again). A relaxed stage's answer is only
//! the next stage's guess, so it is solved along one path: the last
//! answer, no cap-free copy, the direct solve up to `max_iterations`
//! (when that stalls unconverged or diverges, the continuation from the
//! guess still runs, and a window's curvature homotopy is unchanged).
//! On that tree this cut the chain's iterations 448 -> 230 (criterium)
//! and 523 -> 292 (descent), and the criterium's chain ends at 39.36
//! against 43.68 with both starts per stage, where today's 43.29 was
//! kept (IPOPT warm there 39.88).
//! On the descent no chain tried ended under today's answer (79.49):
//! 4-2 80.20 / 81.09 (both starts / one path), 4 alone 80.15 / 80.39,
//! 2 alone 80.15 / 80.07, 8-4-2 80.20 / 79.98, speed weight 0.5 79.36,
//! band 6 deg 78.32; so the path that reached 77.16 before is gone.
//! Side by side in one run (`bench ocp --against ipopt --relaxed --only
//! corner,criterium,descent --data NONE --starts warm --max-wall-s 300
//! --repeat 1`, 552 s user CPU, loaded): criterium 39.362 in 363 it
//! against IPOPT warm's converged 39.884, 74x; descent 79.487 (today's)
//! against IPOPT's 77.69 at its 300 s cap (converged without a cap at
//! 77.373 after 215 it, 661 s), 11x; corner 3.911, 11x.
//!
//! Measured before (session 29's tree) on `bench ocp`'s dumps (`examples/ocp_basin.rs` with
//! `OCP_BASIN_RELAXED=1`, machine loaded): criterium 43.97 -> 32.49
//! (IPOPT warm converged at 40.43), descent 79.32 -> 77.16 (IPOPT warm,
//! 900 s, converged at 77.30). Finished with second-order steps to
//! `newton_tolerance` 1e-10 (chain `lat=4;lat=2;lat=1;ntol=1e-10`), the
//! two minima are 32.180895266 and 77.060027791, 20 % and 0.3 % under
//! IPOPT's. On the descent today's answer is higher than IPOPT's by 2.0
//! spread over seven hairpin exits (0.1-0.7 per 100 m; the speed term
//! two thirds of it): ours straightens up sooner out of the 45-51 deg
//! lean (5 against 8 deg 10 m after the apex) on a tighter line and
//! then accelerates 0.05-0.07 m/s slower for 100 m. The price is
//! the relaxed stages' iterations: 99 -> 419 on the criterium, 103 -> 887
//! on the descent (the `s = 4` stage alone takes 622), which would bring
//! the speed ratio against IPOPT from 143x / 161x to about 34x / 18x, under
//! the 50x the issue asks for. So it is not the default; it is
//! [`super::dump::ProblemDump::solve_relaxed`] for `bench ocp` and the
//! diagnostics.

use super::model::{Control, State};
use super::params::Params;
use super::problem::Track;
use super::solver::{trajectory_cost, Stage};
use super::window::solve_one_window;
use super::{Divergence, OcpError};

/// Scales of the lateral weight's scale `dw_n` the continuation passes
/// through before the problem itself (`dw_n` times 1). Tried on the two
/// simulated `bench ocp` dumps only (criterium, descent): on session 29's
/// tree 4 then 2 reached the low minimum on both (on today's, module
/// docs, only the criterium's); 2 alone, 4 alone and either with the stages'
/// tolerance loosened 10-100x did not (80.1-81.9 on the descent).
pub const LATERAL_RELAXATION: [f64; 2] = [4.0, 2.0];

/// The better of two answers at the requested problem: a converged one
/// before an unconverged one, then the lower cost.
fn better(track: &Track, p: &Params, a: Stage, b: Stage) -> Stage {
    let cost = |s: &Stage| trajectory_cost(track, &s.0, &s.1, p);
    let b_better = match (a.2.converged, b.2.converged) {
        (false, true) => true,
        (true, false) => false,
        _ => cost(&b) < cost(&a),
    };
    if b_better {
        b
    } else {
        a
    }
}

/// Solve `track` from `guess` (whose first state is the fixed initial
/// state) as a window of the ride is solved (the two starts of
/// [`super::starts`], then the curvature homotopy if both diverge), and along the lateral-weight
/// continuation [`LATERAL_RELAXATION`] (module docs); the better answer is
/// kept and the iterations of every solve add up. Errs only when today's
/// solve errs and the continuation does too.
pub(super) fn solve_relaxed(
    track: &Track,
    p: &Params,
    guess: (Vec<State>, Vec<Control>),
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Stage, OcpError> {
    let today = solve_one_window(track, p, guess.clone(), progress);
    let mut done = today.as_ref().map_or(0, |s| s.2.iterations);
    let mut g = guess;
    let mut chain: Result<Stage, OcpError> = Err(OcpError::Diverged(Divergence::NoStage));
    for s in LATERAL_RELAXATION
        .iter()
        .copied()
        .chain(std::iter::once(1.0))
    {
        let mut ps = *p;
        ps.weights.lateral *= s;
        if s != 1.0 {
            // A relaxed stage only makes the next stage's guess: one
            // Gauss-Newton path from the last answer, not both starts
            // and the continuation's restart from the guess (module
            // docs, "Cost"). The problem itself gets today's treatment.
            ps.solver.cap_free_start = false;
            ps.solver.direct_iterations = ps.solver.max_iterations;
        }
        let mut prog = |it: usize, j: f64| progress(done + it, j);
        match solve_one_window(track, &ps, g.clone(), &mut prog) {
            Ok((xs, us, conv)) => {
                done += conv.iterations;
                // The stage's answer starts at x0 already; the next
                // stage's projection under its cap keeps it there.
                g = (xs.clone(), us.clone());
                chain = Ok((xs, us, conv));
            }
            Err(e) => {
                chain = Err(e);
                break;
            }
        }
    }
    match (today, chain) {
        (Ok(a), Ok(b)) => {
            let mut best = better(track, p, a, b);
            best.2.iterations = done;
            Ok(best)
        }
        (Ok(mut a), Err(_)) => {
            a.2.iterations = done;
            Ok(a)
        }
        (Err(_), Ok(mut b)) => {
            b.2.iterations = done;
            Ok(b)
        }
        (Err(e), Err(_)) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ocp::compare::corner_300m;
    use crate::ocp::solver::warm_start;

    /// On the 300 m corner the continuation's answer is converged, no
    /// higher than today's two starts, and its iterations include theirs.
    #[test]
    fn the_relaxed_solve_is_never_above_todays() {
        let p = Params::default();
        let t = corner_300m(0.5).expect("track");
        let g = warm_start(&t, &p);
        let cost = |s: &Stage| trajectory_cost(&t, &s.0, &s.1, &p);
        let today = solve_one_window(&t, &p, g.clone(), &mut |_, _| {}).expect("today");
        let relaxed = solve_relaxed(&t, &p, g, &mut |_, _| {}).expect("relaxed");
        assert!(relaxed.2.converged);
        assert!(cost(&relaxed) <= cost(&today));
        assert!(relaxed.2.iterations > today.2.iterations);
    }

    /// `better` ranks a converged answer before an unconverged one
    /// whatever their costs, and between two of the same standing keeps
    /// the lower cost (the order the module docs state).
    #[test]
    fn better_prefers_converged_then_lower_cost() {
        let p = Params::default();
        let t = corner_300m(0.5).expect("track");
        let g = warm_start(&t, &p);
        let cost = |s: &Stage| trajectory_cost(&t, &s.0, &s.1, &p);
        let low = solve_one_window(&t, &p, g, &mut |_, _| {}).expect("solve");
        assert!(low.2.converged);
        // A higher-cost copy: every lateral offset 0.5 m off the
        // solution's (the lateral term grows, nothing else moves).
        let mut high = low.clone();
        for x in &mut high.0 {
            x[crate::ocp::model::N] += 0.5;
        }
        assert!(cost(&high) > cost(&low));
        let flag = |mut s: Stage, c: bool| {
            s.2.converged = c;
            s
        };
        let pick = |a: Stage, b: Stage| cost(&better(&t, &p, a, b));
        // Same standing: the lower cost, either order.
        assert_eq!(pick(low.clone(), high.clone()), cost(&low));
        assert_eq!(pick(high.clone(), low.clone()), cost(&low));
        // Converged before unconverged, even when it costs more.
        let high_ok = flag(high.clone(), true);
        let low_not = flag(low.clone(), false);
        assert_eq!(pick(low_not.clone(), high_ok.clone()), cost(&high));
        assert_eq!(pick(high_ok, low_not), cost(&high));
    }
}
