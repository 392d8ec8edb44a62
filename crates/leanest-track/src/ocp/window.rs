//! The ride solved in overlapping windows, so that the solve time is linear
//! in the ride's length.
//!
//! One Gauss-Newton iteration costs time linear in the ride (one Riccati
//! sweep), but the line-search step `alpha` is shared by every node, so one
//! hard corner shortens the step over the whole ride and the iteration
//! count grows with the length, whether the no-pedalling cap is reached
//! directly or by the continuation. Windows cut that coupling:
//!
//! * Window `i` covers `[s_i, s_{i+1} + D]` with `s_i = i W` (`W =`
//!   [`SolverSettings::window`], `D =` [`SolverSettings::window_overlap`]);
//!   the last window runs to the end of the ride.
//! * Window 1 starts from the warm start's initial state; window `i + 1`
//!   from window `i`'s solution at `s_{i+1}`, fixed. The guess is the
//!   steady-state warm start of the whole ride, over the previous window's
//!   overlap that window's solution.
//! * Each window keeps only `[s_i, s_{i+1})` of its solution; the overlap
//!   `[s_{i+1}, s_{i+1} + D]` is discarded. The stitched trajectory is
//!   dynamically exact: its state at `s_{i+1}` is the kept part's last step.
//! * Each window is solved at the no-pedalling cap directly or, if that
//!   stalls, by the continuation over the cap ([`super::continuation`]),
//!   from the guess and from its cap-free copy, the cheaper kept
//!   (`ocp/starts.rs`); the ride is converged only if every window is.
//!
//! **Why the stitched solution is the whole-ride optimum up to
//! `O(exp(-D / l))`.** About the optimum the Gauss-Newton problem is a
//! time-varying LQ problem, `dx_{k+1} = A_k dx_k + B_k du_k`, whose
//! Riccati recursion `P_k = Q_k + A_k' P_{k+1} A_k - (..)' (R_k + B_k'
//! P_{k+1} B_k)^{-1} (..)` gives the cost-to-go `V_k(dx) = dx' P_k dx / 2 +
//! p_k' dx` and the closed loop `A_k + B_k K_k`. The tracking problem is
//! locally controllable (steering moves the pendulum's roll and the
//! heading, power the speed) and every state is seen by the cost (speed,
//! offset, and through the dynamics roll and heading), so the closed-loop
//! transition `Phi(k, j) = prod_{k <= m < j} (A_m + B_m K_m)` decays,
//! `|Phi(k, j)| <= c rho^{j - k}` with `rho < 1`: per metre
//! `rho^{1/h} = exp(-1 / l)`, `l` the settling length of the closed loop,
//! about `v / omega` (the pendulum's `omega ~ sqrt(g / h_cog) ~ 3 / s`
//! stabilised by steering, the speed's by power) - a few tens of metres.
//! A window replaces the true cost-to-go at its end `e` by the terminal
//! cost; the error `(dP_e, dp_e)` reaches node `k < e` as
//! `Phi(k, e)' dP_e Phi(k, e)` and `Phi(k, e)' dp_e`, so at the kept part's
//! end (`e - k = D / h`) the window's feedforward, hence its optimal
//! state, differs from the whole ride's by `O(exp(-D / l))`. The next window
//! starts from that state; its initial error `e_0` decays forward through
//! the same closed loop, `|dx_k| <= c |e_0| exp(-(s_k - s_{i+1}) / l)`, so
//! the boundary errors do not pile up: at any node the error is at most
//! `c exp(-D / l) / (1 - exp(-W / l))`. With `D = 200 m` against `l` of tens
//! of metres the truncation error is far below the solver's own tolerance,
//! which is what the windowed and whole-ride solutions differ by in
//! practice (tests/ocp_window.rs).

use super::homotopy::curvature_homotopy;
use super::model::{Control, State};
use super::params::{Params, SolverSettings};
use super::problem::Track;
use super::solution::{Convergence, Solution};
use super::solver::{trajectory_cost, warm_start};
use super::starts::solve_starts;
use super::{Divergence, OcpError};

/// One window of a windowed solve.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowStats {
    /// Arc length where the window starts, m.
    pub start: f64,
    /// Arc length up to which its solution is kept, m.
    pub keep_end: f64,
    /// Arc length where the window ends (its terminal cost), m.
    pub end: f64,
    /// How the window's solve ended (iterations of all its stages).
    pub convergence: Convergence,
    /// How many times the window was halved before this solve (0: a
    /// window of the requested length).
    pub retries: usize,
    /// Why no solve reached this window, when it took the steady-state
    /// warm start instead (`None`: the OCP gave it).
    pub fallback: Option<String>,
}

/// A windowed solve: the stitched solution and every window's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowedSolve {
    /// The stitched ride; its `convergence` is converged only if every
    /// window is, counts all windows' iterations, has the stitched cost, the
    /// windows' summed predicted decrease and their largest KKT residual.
    /// Over a fallback window it holds the steady-state warm start.
    pub solution: Solution,
    /// The windows in order along the ride (a window that had to be
    /// halved is listed as the halves that were solved or fell back).
    pub windows: Vec<WindowStats>,
    /// Per mesh node, whether the OCP gave it (`false`: a fallback window's
    /// steady state).
    pub ocp: Vec<bool>,
}

impl WindowedSolve {
    /// The window that needed the most iterations, a non-converged one
    /// first.
    pub fn worst(&self) -> Option<&WindowStats> {
        self.windows
            .iter()
            .max_by_key(|w| (!w.convergence.converged, w.convergence.iterations))
    }

    /// The windows that fell back to the steady state.
    pub fn fallbacks(&self) -> impl Iterator<Item = &WindowStats> {
        self.windows.iter().filter(|w| w.fallback.is_some())
    }

    /// The solution if every window was solved and converged; else
    /// [`OcpError::Diverged`] naming the first fallback window, or
    /// [`OcpError::NotConverged`] with the solution.
    pub fn into_result(self) -> Result<Solution, OcpError> {
        if let Some(w) = self.fallbacks().next() {
            return Err(OcpError::Diverged(Divergence::Window {
                start: w.start,
                end: w.end,
                reason: w.fallback.clone().unwrap_or_default(),
            }));
        }
        if self.solution.convergence.converged {
            Ok(self.solution)
        } else {
            Err(OcpError::NotConverged(Box::new(self.solution)))
        }
    }
}

/// Node ranges `(start, keep_end, end)` of the windows on a ride of `nk`
/// intervals of `mesh` m: window `i` is solved on nodes `start..=end` and
/// keeps `start..keep_end`. The last window keeps through `end = nk`; it is
/// at least two intervals long, so every window is a valid track.
pub fn window_nodes(nk: usize, mesh: f64, s: &SolverSettings) -> Vec<(usize, usize, usize)> {
    let stride = (s.window / mesh).round();
    if !(stride.is_finite() && stride >= 2.0) {
        return vec![(0, nk, nk)];
    }
    // Clamped to the ride: a huge window means "do not split", and the
    // sums below must not overflow.
    let stride = (stride as usize).min(nk.max(1));
    let overlap = ((s.window_overlap / mesh).round().max(0.0) as usize).min(nk);
    let mut out = Vec::new();
    let mut a = 0;
    loop {
        // A window is the last one when what follows its kept part would
        // leave the next window under two intervals past its own overlap.
        if nk - a < stride.saturating_add(overlap).saturating_add(2) {
            out.push((a, nk, nk));
            return out;
        }
        out.push((a, a + stride, a + stride + overlap));
        a += stride;
    }
}

/// Nodes `a..=e` of `track` as a track of their own.
fn sub_track(track: &Track, a: usize, e: usize) -> Track {
    Track {
        mesh: track.mesh,
        curvature: track.curvature[a..=e].to_vec(),
        slope: track.slope[a..=e].to_vec(),
        speed: track.speed[a..=e].to_vec(),
    }
}

/// Shortest window a failed window is halved down to, m: below a few
/// hundred metres the window is not what fails (the pendulum settles in
/// tens of metres), the stretch itself is beyond the model.
pub const MIN_RETRY_WINDOW: f64 = 100.0;

/// Solve `track` window by window (module docs). `progress(iteration,
/// cost)` is called after every accepted step with the iterations counted
/// over all windows so far and the current window's cost.
///
/// Errors only when the input is unusable. A window stopped by the
/// iteration limit is recorded and the next one starts from its iterate. A
/// window that diverges every way (carried guess, plain steady guess,
/// curvature homotopy) is retried as two windows of half the length, down
/// to [`MIN_RETRY_WINDOW`]; one that still diverges takes the steady-state
/// warm start over its kept part, flagged in [`WindowStats::fallback`] and
/// [`WindowedSolve::ocp`], and the next window starts from the steady state
/// at its end. So the whole ride always has a trajectory, and one hard
/// stretch costs only itself.
pub fn solve_windowed(
    track: &Track,
    p: &Params,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<WindowedSolve, OcpError> {
    solve_windowed_reporting(track, p, progress, &mut |_| {})
}

/// [`solve_windowed`], also calling `reached(s)` with the arc length up to
/// which the ride is solved (or has fallen back) after every window, for a
/// progress bar that follows the distance.
pub fn solve_windowed_reporting(
    track: &Track,
    p: &Params,
    progress: &mut dyn FnMut(usize, f64),
    reached: &mut dyn FnMut(f64),
) -> Result<WindowedSolve, OcpError> {
    p.validate()?;
    track.validate()?;
    // The warm start on the whole ride: its reachable speed looks ahead to
    // the braking for the next corner, which a window's end would cut off.
    let (guess_x, guess_u) = warm_start(track, p);
    let mut done = 0;
    let span = solve_span(
        track,
        p,
        &p.solver,
        (&guess_x, &guess_u),
        guess_x[0],
        (0.0, 0),
        &mut done,
        progress,
        reached,
    );
    let Span {
        xs,
        us,
        windows,
        ocp,
    } = span;
    // The fallback windows have no solve to report (NaN): they are counted
    // in `windows`, and `converged` is false with them.
    let solved = || windows.iter().filter(|w| w.fallback.is_none());
    let convergence = Convergence {
        converged: windows.iter().all(|w| w.convergence.converged),
        iterations: done,
        cost: trajectory_cost(track, &xs, &us, p),
        predicted_decrease: solved().map(|w| w.convergence.predicted_decrease).sum(),
        kkt_residual: solved()
            .map(|w| w.convergence.kkt_residual)
            .fold(0.0, f64::max),
    };
    let solution = Solution::from_trajectory(track, &xs, &us, p, convergence);
    Ok(WindowedSolve {
        solution,
        windows,
        ocp,
    })
}

/// A stretch solved window by window: states on all its nodes, controls on
/// its intervals, its windows and which nodes the OCP gave.
struct Span {
    xs: Vec<State>,
    us: Vec<Control>,
    windows: Vec<WindowStats>,
    ocp: Vec<bool>,
}

/// One window's solve from the carried guess, else the plain steady guess,
/// else through the curvature homotopy.
///
/// With a [`super::dump::capture`] on, the window's problem (from arc
/// length `at`), the guess it started from and its outcome are recorded.
fn solve_window(
    sub: &Track,
    p: &Params,
    plain: (Vec<State>, Vec<Control>),
    carry: &(Vec<State>, Vec<Control>),
    at: f64,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<super::solver::Stage, OcpError> {
    let (mut gx, mut gu) = plain.clone();
    // Over the previous window's overlap its solution is a better guess
    // than the steady state (it already rides the corner there; on 10
    // km 415 iterations against 516).
    let n = carry.0.len().min(gx.len());
    gx[..n].copy_from_slice(&carry.0[..n]);
    let n = carry.1.len().min(gu.len());
    gu[..n].copy_from_slice(&carry.1[..n]);
    let t0 = std::time::Instant::now();
    let guess = super::dump::capturing().then(|| (gx.clone(), gu.clone()));
    let steady = plain.0.clone();
    let solved = solve_guess(sub, p, (gx, gu), n > 0, plain, progress)
        .and_then(|s| super::balance::check_balance(s, &steady));
    if let Some((gx, gu)) = guess {
        super::dump::record(at, sub, p, (&gx, &gu), &solved, t0.elapsed());
    }
    solved
}

/// One window's problem on `track` solved from `guess` (whose first state
/// is the fixed initial state) as [`solve_windowed`] solves a window: for
/// `bench ocp`, which times it against a general NLP solver.
pub(super) fn solve_one_window(
    track: &Track,
    p: &Params,
    guess: (Vec<State>, Vec<Control>),
    progress: &mut dyn FnMut(usize, f64),
) -> Result<super::solver::Stage, OcpError> {
    let plain = guess.clone();
    solve_guess(track, p, guess, false, plain, progress)
}

/// [`solve_window`]'s solve from the guess `(gx, gu)`, which is `plain`
/// with a carried part when `carried`.
fn solve_guess(
    sub: &Track,
    p: &Params,
    (gx, gu): (Vec<State>, Vec<Control>),
    carried: bool,
    plain: (Vec<State>, Vec<Control>),
    progress: &mut dyn FnMut(usize, f64),
) -> Result<super::solver::Stage, OcpError> {
    let x0 = plain.0[0];
    // The carried guess jumps to the steady state where the overlap
    // ends; if its rollout fails, the plain steady state is retried.
    let solved = match solve_starts(sub, p, (gx, gu), progress) {
        Err(OcpError::Diverged(_)) if carried => solve_starts(sub, p, plain, progress),
        other => other,
    };
    // Both guesses diverged (typically their rollout: a hairpin the
    // steady state enters too abruptly for the feedback to hold the
    // pendulum): approach the window's curvature from a gentler copy.
    match solved {
        Err(OcpError::Diverged(_)) => curvature_homotopy(sub, p, x0, progress),
        other => other,
    }
}

/// Solve `track` (whose node 0 is at arc length `origin.0` of the ride, for
/// the reports, after `origin.1` halvings of the requested window) from
/// the initial state
/// `x0` in windows of `settings`, over the guess `guess` (the ride's warm
/// start on these nodes), halving a window that diverges and falling back
/// to the guess where even the shortest diverges ([`solve_windowed`]).
#[allow(clippy::too_many_arguments)]
fn solve_span(
    track: &Track,
    p: &Params,
    settings: &SolverSettings,
    guess: (&[State], &[Control]),
    x0: State,
    origin: (f64, usize),
    done: &mut usize,
    progress: &mut dyn FnMut(usize, f64),
    reached: &mut dyn FnMut(f64),
) -> Span {
    let nk = track.intervals();
    let (guess_x, guess_u) = guess;
    let mut out = Span {
        xs: Vec::with_capacity(nk + 1),
        us: Vec::with_capacity(nk),
        windows: Vec::new(),
        ocp: Vec::with_capacity(nk + 1),
    };
    let mut x0 = x0;
    let mut carry: (Vec<State>, Vec<Control>) = (Vec::new(), Vec::new());
    for (a, b, e) in window_nodes(nk, track.mesh, settings) {
        let sub = sub_track(track, a, e);
        let mut gx = guess_x[a..=e].to_vec();
        let gu = guess_u[a..e].to_vec();
        gx[0] = x0;
        let base = *done;
        let mut prog = |it: usize, j: f64| progress(base + it, j);
        let at = |k: usize| origin.0 + track.s(k);
        let solved = solve_window(&sub, p, (gx.clone(), gu.clone()), &carry, at(a), &mut prog);
        let keep = b - a;
        let (wx, wu, fell_back) = match solved {
            Ok((wx, wu, conv)) => {
                *done += conv.iterations;
                out.windows.push(WindowStats {
                    start: at(a),
                    keep_end: at(b),
                    end: at(e),
                    convergence: conv,
                    retries: origin.1,
                    fallback: None,
                });
                out.ocp.extend(std::iter::repeat_n(true, keep));
                (wx, wu, false)
            }
            Err(err) => {
                let len = track.s(e - a);
                let whole = if settings.window > 0.0 {
                    settings.window.min(len)
                } else {
                    len
                };
                let half = whole / 2.0;
                if half >= MIN_RETRY_WINDOW && e - a >= 4 {
                    // Halve: the half windows solve this window's nodes
                    // from the same start and guess; its tail past the
                    // kept part is the next window's carried guess, as a
                    // solved window's is.
                    let finer = SolverSettings {
                        window: half,
                        // The overlap shrinks too: a window and its overlap
                        // as long as the stretch would be one window again.
                        window_overlap: settings.window_overlap.min(half / 2.0),
                        ..*settings
                    };
                    let inner = solve_span(
                        &sub,
                        p,
                        &finer,
                        (&gx, &gu),
                        x0,
                        (at(a), origin.1 + 1),
                        done,
                        progress,
                        reached,
                    );
                    out.windows
                        .extend(inner.windows.into_iter().filter(|w| w.start < at(b)));
                    out.ocp.extend_from_slice(&inner.ocp[..keep]);
                    (inner.xs, inner.us, false)
                } else {
                    let reason = match err {
                        OcpError::Diverged(m) => m.to_string(),
                        other => other.to_string(),
                    };
                    out.windows.push(WindowStats {
                        start: at(a),
                        keep_end: at(b),
                        end: at(e),
                        convergence: Convergence {
                            converged: false,
                            iterations: 0,
                            cost: f64::NAN,
                            predicted_decrease: f64::NAN,
                            kkt_residual: f64::NAN,
                        },
                        retries: origin.1,
                        fallback: Some(reason),
                    });
                    out.ocp.extend(std::iter::repeat_n(false, keep));
                    // The next window starts from the steady state where
                    // this one's kept part ends: the stitched trajectory
                    // jumps there, which is why the stretch is flagged.
                    (guess_x[a..=e].to_vec(), guess_u[a..e].to_vec(), true)
                }
            }
        };
        reached(at(b));
        out.xs.extend_from_slice(&wx[..keep]);
        out.us.extend_from_slice(&wu[..keep]);
        if b == nk {
            out.xs.push(wx[keep]);
            out.ocp.push(out.ocp.last().copied().unwrap_or(false));
        } else {
            x0 = wx[keep];
            carry = if fell_back {
                (Vec::new(), Vec::new())
            } else {
                (wx[keep..].to_vec(), wu[keep..].to_vec())
            };
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ocp::continuation::solve_stages;

    fn settings(window: f64, window_overlap: f64) -> SolverSettings {
        SolverSettings {
            window,
            window_overlap,
            ..SolverSettings::default()
        }
    }

    #[test]
    fn windows_tile_the_ride() {
        // 10 km at 0.5 m, 1 km kept, 200 m overlap.
        let w = window_nodes(20_000, 0.5, &settings(1000.0, 200.0));
        assert_eq!(w.len(), 10);
        assert_eq!(w[0], (0, 2000, 2400));
        assert_eq!(w[9], (18_000, 20_000, 20_000));
        for pair in w.windows(2) {
            assert_eq!(pair[0].1, pair[1].0);
        }
        // The last window is never shorter than two intervals.
        for nk in 2..50 {
            let w = window_nodes(nk, 1.0, &settings(5.0, 3.0));
            let last = w[w.len() - 1];
            assert!(last.2 - last.0 >= 2 && last.1 == nk, "{nk}: {w:?}");
        }
    }

    #[test]
    fn zero_window_is_the_whole_ride() {
        assert_eq!(
            window_nodes(1000, 0.5, &settings(0.0, 200.0)),
            vec![(0, 1000, 1000)]
        );
    }

    #[test]
    fn huge_window_is_the_whole_ride() {
        assert_eq!(
            window_nodes(1000, 0.5, &settings(1e30, 1e30)),
            vec![(0, 1000, 1000)]
        );
    }

    /// A stretch shorter than one window (a 255 m segment between two
    /// stops, as on the shared ELEMNT ride) with an impossible 10 m in it
    /// is halved, its overlap with it, so only the half holding the
    /// impossible part falls back: halving the window but not the overlap
    /// left one window as long as the stretch, and all of it fell back.
    #[test]
    fn a_short_stretch_is_halved_with_its_overlap() {
        let track = Track::sample(255.0, 0.5, |s| {
            if (200.0..210.0).contains(&s) {
                (0.9, 0.0, 20.0)
            } else {
                (0.0, 0.0, 8.0)
            }
        })
        .expect("track");
        let w = solve_windowed(&track, &Params::default(), &mut |_, _| {}).expect("solve");
        let falls: Vec<_> = w.fallbacks().collect();
        assert!(!falls.is_empty(), "{:?}", w.windows);
        assert!(falls.iter().all(|f| f.start >= 100.0), "{falls:?}");
        // The half before the impossible part is the OCP's.
        for (k, &ok) in w.ocp.iter().enumerate() {
            if track.s(k) < 127.0 {
                assert!(ok, "node {k} at {} m", track.s(k));
            }
        }
    }

    /// A switchback entered without a transition (radius 3.3 m at 5 m/s,
    /// 0.76 g, the curvature stepping from 0 to 0.3 1/m for 10 m): the
    /// steady warm start asks for the full lean at once and its feedback
    /// rollout loses the pendulum, so the direct solve diverges; the
    /// homotopy in curvature reaches the same problem's solution.
    #[test]
    fn an_abrupt_switchback_is_reached_through_the_homotopy() {
        let (k, v) = (0.3, 5.0);
        let track = Track::sample(200.0, 0.5, |s| {
            let kk = if (60.0..70.0).contains(&s) { k } else { 0.0 };
            (kk, 0.0, v)
        })
        .expect("track");
        let p = Params::default();
        let direct = solve_stages(&track, &p, warm_start(&track, &p), &mut |_, _| {});
        assert!(matches!(direct, Err(OcpError::Diverged(_))), "{direct:?}");
        let x0 = warm_start(&track, &p).0[0];
        let (xs, _, conv) = curvature_homotopy(&track, &p, x0, &mut |_, _| {}).expect("homotopy");
        assert!(conv.converged, "{conv:?}");
        // The windowed solve falls back to it by itself.
        let w = solve_windowed(&track, &p, &mut |_, _| {}).expect("windowed");
        assert!(w.windows.iter().all(|s| s.convergence.converged));
        // It rides the switchback: the 10 m arc lasts 2 s, six of the
        // pendulum's 1/omega = 0.3 s, so its lean settles on the balance
        // v^2 k / g of the linear model (10 % for the corner it may cut).
        let lean = xs
            .iter()
            .map(|x| x[crate::ocp::model::PHI])
            .fold(0.0, f64::max);
        let balance = v * v * k / p.gravity;
        assert!(
            (lean - balance).abs() < 0.1 * balance,
            "peak lean {lean} vs {balance}"
        );
    }
}
