//! What a solve spent its time on: Gauss-Newton solves started and
//! abandoned, Riccati sweeps and line-search rollouts, counted per thread
//! (issue 17's profile of the relaxed search).
//!
//! A solve's reported iterations count only the attempts whose answer is
//! kept (a diverged direct solve, a start that could not be rolled out, a
//! curvature homotopy's failed first tries report none), and one iteration
//! may hold several sweeps (a failed factorisation raises the damping and
//! sweeps again) and up to 14 rollouts (the step halved down to 1e-4).
//! The counters here see all of it, so the time a solve takes can be
//! split into its parts.

use std::cell::Cell;
use std::time::{Duration, Instant};

/// The solver's work over a [`measure`]d call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Work {
    /// Gauss-Newton solves started (`solver::solve_stage` calls).
    pub solves: usize,
    /// Of those, the ones that ended in a divergence (their iterations are
    /// in no reported count).
    pub diverged: usize,
    /// Riccati sweeps, and the nodes they swept.
    pub sweeps: usize,
    /// Nodes swept by all sweeps.
    pub sweep_nodes: usize,
    /// Wall time in the sweeps.
    pub sweep_time: Duration,
    /// Rollouts (line-search trials and first rollouts).
    pub rollouts: usize,
    /// Nodes rolled out, a rejected trial counting the nodes it reached.
    pub rollout_nodes: usize,
    /// Wall time in the rollouts.
    pub rollout_time: Duration,
}

thread_local! {
    static WORK: Cell<Work> = Cell::new(Work::default());
}

/// Add to this thread's counters.
pub(super) fn add(f: impl FnOnce(&mut Work)) {
    WORK.with(|w| {
        let mut v = w.get();
        f(&mut v);
        w.set(v);
    });
}

/// Time `f` and add its duration with `record`.
pub(super) fn timed<R>(f: impl FnOnce() -> R, record: impl FnOnce(&mut Work, Duration)) -> R {
    let t0 = Instant::now();
    let r = f();
    let dt = t0.elapsed();
    add(|w| record(w, dt));
    r
}

/// Run `f` and return the solver work it did on this thread.
pub fn measure<R>(f: impl FnOnce() -> R) -> (R, Work) {
    let before = WORK.with(|w| w.get());
    let r = f();
    let after = WORK.with(|w| w.get());
    let work = Work {
        solves: after.solves - before.solves,
        diverged: after.diverged - before.diverged,
        sweeps: after.sweeps - before.sweeps,
        sweep_nodes: after.sweep_nodes - before.sweep_nodes,
        sweep_time: after.sweep_time - before.sweep_time,
        rollouts: after.rollouts - before.rollouts,
        rollout_nodes: after.rollout_nodes - before.rollout_nodes,
        rollout_time: after.rollout_time - before.rollout_time,
    };
    (r, work)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ocp::compare::corner_300m;
    use crate::ocp::dump::ProblemDump;
    use crate::ocp::Params;

    /// A converged solve of the corner sweeps at least once per reported
    /// iteration over all 600 intervals, and rolls out at least once per
    /// accepted step; nothing outside `measure` is counted.
    #[test]
    fn a_solve_counts_its_sweeps_and_rollouts() {
        let t = corner_300m(0.5).expect("track");
        let mut d = ProblemDump::from_track("corner", &t, &Params::default());
        let ((), w) = measure(|| d.solve().expect("solve"));
        let r = d.rust.expect("solved");
        assert!(r.converged);
        assert!(w.solves >= 1);
        assert!(w.sweeps >= r.iterations, "{w:?} {}", r.iterations);
        assert_eq!(w.sweep_nodes, w.sweeps * t.intervals());
        assert!(w.rollouts >= r.iterations);
        assert!(w.rollout_nodes <= w.rollouts * t.intervals());
        let ((), none) = measure(|| ());
        assert_eq!(none, Work::default());
    }
}
