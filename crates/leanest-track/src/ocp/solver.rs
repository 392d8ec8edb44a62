//! Gauss-Newton multiple shooting with a Riccati step and a backtracking
//! line search on the exact cost (an iterative-LQR form of SQP).
//!
//! 1. **Warm start** from the steady state on the same track: on the path
//!    (`n = alpha = 0`), at the GPS speed, steering `delta = L k`, the
//!    pendulum's equilibrium `phi = v^2 k / g` and the power that holds the
//!    GPS speed's acceleration. Rolled out through the dynamics with the
//!    Riccati feedback of a sweep about that guess, so the first iterate is
//!    dynamically exact and close to it. The guess's first node is the
//!    segment's fixed initial state: the steady turn at its first fix
//!    (`n = alpha = phi_dot = 0`, the pendulum's `phi` on the path's
//!    steer, the power that holds the speed), an equilibrium of the
//!    dynamics. The ride did not start where the segment starts (a
//!    recording that opens at 27 m/s in a 0.66 g corner), and from
//!    upright the model had to countersteer at its steering bound for the
//!    first 20 m to tip the pendulum over. After a stop the balance is
//!    upright (`v^2 k / g` at walking pace is a degree or two).
//! 2. **Iterate**: sweep ([`super::riccati`]), roll out `u + alpha k + K dx`
//!    for `alpha = 1, 1/2, ...` until the cost falls by at least a tenth of
//!    the predicted `-(d1 alpha + d2 alpha^2 / 2)`; if no step is accepted the
//!    Levenberg term mu grows tenfold and the sweep is repeated.
//! 3. **Finish with Newton steps**: once the predicted decrease of a full
//!    Gauss-Newton step falls below `tolerance * max(J, 1)`, the sweep
//!    switches to the exact second-order (DDP) stage Hessians
//!    ([`super::riccati::Hessian::Exact`]). Gauss-Newton converges only
//!    linearly here (it drops the dynamics' curvature), so its predicted
//!    decrease measures the step, not the distance to the optimum: on the
//!    300 m corner it stopped at J = 7.25 where 4.26 is reachable
//!    (`bench ocp`). With the exact Hessians the predicted decrease of the
//!    full step, `-(d1 + d2 / 2) = g^T H^-1 g / 2` summed over the stages
//!    (`g` the gradients `qu`, `H` the `Quu`), is the second-order
//!    estimate of `J - J*`: a test of optimality. Without
//!    `newton_tolerance` (0) the Gauss-Newton test is the stop.
//!    Where the undamped exact sweep finds a stage's `Quu` indefinite,
//!    the reduced Hessian is indefinite and the point no minimum: a step
//!    along that stage's negative curvature (`ocp/saddle.rs`) leads
//!    down from it before the Newton steps go on.
//! 4. **Stop** when the Newton step's predicted decrease falls below
//!    `newton_tolerance * max(J, 1)` with the Hessian positive definite
//!    and (next to) unregularised (`mu <= 1e-7`, a shift that changes the
//!    step by under ~1e-4 of the controls' curvature); otherwise, after
//!    `max_iterations` Gauss-Newton or `newton_iterations` Newton steps,
//!    the solve ends unconverged and [`OcpError::NotConverged`] carries the
//!    last iterate.

use super::cost::{stage, stage_cost_sc, terminal};
use super::integrate::{step_sc, Interval};
use super::model::{
    admissible_cos, drive, drive_inverse, Control, State, ALPHA, DELTA, PHI, POWER, V,
};
use super::params::Params;
use super::problem::Track;
use super::riccati::{sweep, Gain, Hessian};
use super::saddle::negative_curvature_step;
use super::solution::{Convergence, Solution};
use super::{Divergence, OcpError};

/// Reference speed the model can follow: the model divides by v, so GPS
/// speeds below `2 * min_speed` (stops, dropouts) are raised to it.
pub(super) fn speed_ref(track: &Track, k: usize, p: &Params) -> f64 {
    track.speed[k].max(2.0 * p.solver.min_speed)
}

/// The GPS speed cut to what the model can ride: `|W_n| <= 1` limits the
/// braking force to `-D(-1) / v` ([`drive`]) and the drive to `power_max / v`,
/// so a backward pass caps the speed where the rider could not brake in
/// time (`v_k^2 <= v_{k+1}^2 + 2 h a_brake`) and a forward pass where it
/// could not accelerate. With the paper's 1200 W at 13 m/s the rider brakes
/// at most ~1.1 m/s^2 on the level (0.4 m/s^2 at -7 %), far below a real
/// rider's 3-4 m/s^2 before a hairpin: the raw GPS speed is no guess the
/// dynamics can follow. The last node's speed is no target either (the cost
/// has no stage there): a segment of the shared ELEMNT ride ends with its
/// reference dropping from 3.5 m/s to the 1 m/s floor in the last 0.5 m, a
/// guess braking there could not be rolled out, and the window could not be
/// solved at all (IPOPT solved it in 11 iterations; `bench ocp`).
fn reachable_speed(track: &Track, p: &Params) -> Vec<f64> {
    let nk = track.intervals();
    let h = track.mesh;
    let m = p.mass;
    let resist = |k: usize, v: f64| {
        let b = track.slope[k];
        m * p.gravity * (p.rolling_resistance * b.cos() + b.sin()) + p.drag * v * v
    };
    let vmin = 2.0 * p.solver.min_speed;
    let mut v: Vec<f64> = (0..=nk).map(|k| speed_ref(track, k, p)).collect();
    // The cost tracks the speed at the stages k < N only: the last node's
    // reference (at a segment's end often the stop it ends at) is no target,
    // and a guess braking to it in one interval cannot be rolled out.
    if nk > 0 {
        v[nk] = v[nk - 1];
    }
    for k in (0..nk).rev() {
        let vn = v[k + 1];
        let dec = (-drive(-1.0, p).0 / vn + resist(k + 1, vn)) / m;
        let cap = (vn * vn + 2.0 * h * dec).max(vmin * vmin).sqrt();
        v[k] = v[k].min(cap);
    }
    for k in 0..nk {
        let vk = v[k];
        let acc = (p.power_max / vk - resist(k, vk)) / m;
        let cap = (vk * vk + 2.0 * h * acc).max(vmin * vmin).sqrt();
        v[k + 1] = v[k + 1].min(cap);
    }
    v
}

/// The steady-state guess (module docs, step 1) on the reachable speed.
pub(super) fn warm_start(track: &Track, p: &Params) -> (Vec<State>, Vec<Control>) {
    let nk = track.intervals();
    let h = track.mesh;
    let vr = reachable_speed(track, p);
    let mut xs = Vec::with_capacity(nk + 1);
    for k in 0..=nk {
        let v = vr[k];
        let kappa = track.curvature[k];
        let v_next = vr[(k + 1).min(nk)];
        let v_prev = vr[k.saturating_sub(1)];
        let span = h * ((k + 1).min(nk) - k.saturating_sub(1)) as f64;
        // v dv/ds is the acceleration of the reference speed.
        let acc = v * (v_next - v_prev) / span;
        let road = track.road(k);
        let resist =
            p.mass * p.gravity * (p.rolling_resistance * road.slope.cos() + road.slope.sin())
                + p.drag * v * v;
        let force = p.mass * acc + resist;
        let mut x = State::zeros();
        x[V] = v;
        x[DELTA] = (kappa * p.wheelbase / p.steer_max).clamp(-1.0, 1.0);
        // The pendulum's equilibrium on the (possibly clamped) steer:
        // `g phi = v^2 delta_n delta_max / L`, which is `v^2 k / g` unclamped.
        x[PHI] = v * v * x[DELTA] * p.steer_max / (p.wheelbase * p.gravity);
        x[POWER] = drive_inverse(force * v, p).clamp(-1.0, 1.0);
        xs.push(x);
    }
    let us = (0..nk)
        .map(|k| {
            let dt = h / xs[k][V];
            Control::new(
                (xs[k + 1][DELTA] - xs[k][DELTA]) / dt,
                (xs[k + 1][POWER] - xs[k][POWER]) / dt,
            )
        })
        .collect();
    (xs, us)
}

/// Roll out `u_k + alpha ff_k + K_k (x_new - x_k)` from `xs[0]`; `None` when
/// the trial leaves the model's domain or its cost exceeds `bound`.
///
/// Every stage cost and the terminal cost is a sum of squares, so the
/// cost summed over the first nodes is a lower bound of the whole: once it
/// passes `bound` (the line search's acceptance level) the trial is
/// rejected without rolling out the rest, with the same outcome as the
/// full rollout.
#[allow(clippy::too_many_arguments)]
pub(super) fn rollout(
    track: &Track,
    ivs: &[Interval],
    xs: &[State],
    us: &[Control],
    gains: &[Gain],
    alpha: f64,
    bound: f64,
    p: &Params,
) -> Option<(Vec<State>, Vec<Control>, f64)> {
    let mut nx = Vec::with_capacity(xs.len());
    let mut nu = Vec::with_capacity(us.len());
    let j = rollout_into(track, ivs, xs, us, gains, alpha, bound, p, &mut nx, &mut nu)?;
    Some((nx, nu, j))
}

/// [`rollout`] into the caller's `nx`, `nu` (cleared first; the line
/// search keeps one pair for its trials, so no trial allocates), returning
/// the cost; on `None` their contents are a partial trial.
#[allow(clippy::too_many_arguments)]
fn rollout_into(
    track: &Track,
    ivs: &[Interval],
    xs: &[State],
    us: &[Control],
    gains: &[Gain],
    alpha: f64,
    bound: f64,
    p: &Params,
    nx: &mut Vec<State>,
    nu: &mut Vec<Control>,
) -> Option<f64> {
    // Timed and counted as one rollout (`ocp::work`), the nodes it reached
    // counted inside.
    super::work::timed(
        || {
            let nk = us.len();
            nx.clear();
            nu.clear();
            let mut x = xs[0];
            let mut sc = x[ALPHA].sin_cos();
            let mut j = 0.0;
            nx.push(x);
            for k in 0..nk {
                let g = &gains[k];
                let u = us[k] + g.ff * alpha + g.fb * (x - xs[k]);
                let iv = &ivs[k];
                j += stage_cost_sc(&x, &u, &iv.start, speed_ref(track, k, p), iv.h, p, sc);
                x = step_sc(&x, &u, iv, p, sc);
                sc = x[ALPHA].sin_cos();
                if !admissible_cos(&x, sc.1, iv.end.curvature, p) || j > bound {
                    super::work::add(|w| w.rollout_nodes += k + 1);
                    return None;
                }
                nx.push(x);
                nu.push(u);
            }
            super::work::add(|w| w.rollout_nodes += nk);
            j += terminal(&x, p).0;
            j.is_finite().then_some(j)
        },
        |w, dt| {
            w.rollouts += 1;
            w.rollout_time += dt;
        },
    )
}

/// A trajectory and how its solve ended.
pub(super) type Stage = (Vec<State>, Vec<Control>, Convergence);

/// Solve the tracking problem on `track` (in windows, [`super::window`]).
/// `progress(iteration, cost)` is called after every accepted step.
///
/// Returns the stitched solution if every window converged, otherwise
/// [`OcpError::NotConverged`] carrying it.
pub fn solve(
    track: &Track,
    p: &Params,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Solution, OcpError> {
    super::window::solve_windowed(track, p, progress)?.into_result()
}

/// The exact cost J of the trajectory `(xs, us)` on `track` (stages and
/// terminal, [`super::cost`]).
pub(super) fn trajectory_cost(track: &Track, xs: &[State], us: &[Control], p: &Params) -> f64 {
    let stages: f64 = us
        .iter()
        .enumerate()
        .map(|(k, u)| {
            let iv = track.interval(k);
            stage(&xs[k], u, &iv.start, speed_ref(track, k, p), iv.h, p, false).cost
        })
        .sum();
    stages + xs.last().map_or(0.0, |x| terminal(x, p).0)
}

/// One Gauss-Newton solve from `guess` (module docs, steps 2-3).
pub(super) fn solve_stage(
    track: &Track,
    p: &Params,
    guess: (Vec<State>, Vec<Control>),
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Stage, OcpError> {
    let r = solve_stage_counted(track, p, guess, progress);
    super::work::add(|w| {
        w.solves += 1;
        w.diverged += usize::from(matches!(r, Err(OcpError::Diverged(_))));
    });
    r
}

/// [`sweep`], counted and timed ([`super::work`]).
#[allow(clippy::too_many_arguments)]
fn counted_sweep(
    track: &Track,
    ivs: &[Interval],
    xs: &[State],
    us: &[Control],
    p: &Params,
    mu: f64,
    hessian: Hessian,
    gains: &mut [Gain],
) -> Result<super::riccati::Sweep, super::riccati::Indefinite> {
    super::work::timed(
        || sweep(track, ivs, xs, us, p, mu, hessian, gains),
        |w, dt| {
            w.sweeps += 1;
            w.sweep_nodes += ivs.len();
            w.sweep_time += dt;
        },
    )
}

/// [`solve_stage`]'s work.
fn solve_stage_counted(
    track: &Track,
    p: &Params,
    guess: (Vec<State>, Vec<Control>),
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Stage, OcpError> {
    let nk = track.intervals();
    // The intervals' roads once (their slopes' sines and cosines), not in
    // every rollout and sweep.
    let ivs: Vec<Interval> = (0..nk).map(|k| track.interval(k)).collect();
    let (guess_x, guess_u) = guess;
    let mut gains = vec![
        Gain {
            ff: Default::default(),
            fb: Default::default(),
        };
        nk
    ];
    let mut mu = 1e-9;
    // Feedback-only rollout about the (dynamically inexact) guess.
    let (mut xs, mut us, mut j) = loop {
        if counted_sweep(
            track,
            &ivs,
            &guess_x,
            &guess_u,
            p,
            mu,
            Hessian::GaussNewton,
            &mut gains,
        )
        .is_ok()
        {
            if let Some(r) = rollout(
                track,
                &ivs,
                &guess_x,
                &guess_u,
                &gains,
                0.0,
                f64::INFINITY,
                p,
            ) {
                break r;
            }
        }
        mu *= 100.0;
        if mu > 1e6 {
            return Err(OcpError::Diverged(Divergence::WarmStart));
        }
    };
    mu = 1e-9;
    let mut last = Convergence {
        converged: false,
        iterations: 0,
        cost: j,
        predicted_decrease: f64::INFINITY,
        kkt_residual: f64::INFINITY,
    };
    let mut hessian = Hessian::GaussNewton;
    let (mut gn_steps, mut newton_steps) = (0, 0);
    // The line search's trial trajectory, allocated once per solve.
    let mut trial = (Vec::with_capacity(nk + 1), Vec::with_capacity(nk));
    for it in 1.. {
        let sw = match counted_sweep(track, &ivs, &xs, &us, p, mu, hessian, &mut gains) {
            Ok(s) => s,
            // Indefinite without (next to) any damping: no minimum here,
            // and a direction of negative curvature leads down from it.
            Err(e) if hessian == Hessian::Exact && mu <= 1e-7 => {
                newton_steps += 1;
                if newton_steps > p.solver.newton_iterations {
                    break;
                }
                match negative_curvature_step(track, &ivs, &xs, &us, &mut gains, &e, j, p) {
                    Some((nx, nu, nj)) => {
                        (xs, us, j) = (nx, nu, nj);
                        last.cost = j;
                        last.iterations = it;
                        // The last sweep's optimality measures belong to
                        // the point before the step: none is known here.
                        last.predicted_decrease = f64::INFINITY;
                        last.kkt_residual = f64::INFINITY;
                        progress(it, j);
                    }
                    None => mu = 1e-6,
                }
                continue;
            }
            Err(_) => {
                mu = (mu * 10.0).max(1e-6);
                if mu > 1e8 {
                    // The Newton steps only finish a Gauss-Newton solve:
                    // its iterate stands, unconverged.
                    if hessian == Hessian::Exact {
                        break;
                    }
                    return Err(OcpError::Diverged(Divergence::Indefinite));
                }
                continue;
            }
        };
        let predicted = -(sw.d1 + 0.5 * sw.d2);
        last = Convergence {
            converged: false,
            iterations: it,
            cost: j,
            predicted_decrease: predicted,
            kkt_residual: sw.gradient / track.mesh,
        };
        let level = j.max(1.0);
        match hessian {
            Hessian::GaussNewton if predicted <= p.solver.tolerance * level => {
                if p.solver.newton_tolerance <= 0.0 {
                    last.converged = true;
                    break;
                }
                hessian = Hessian::Exact;
                mu = 1e-9;
                continue;
            }
            Hessian::Exact => {
                if predicted <= p.solver.newton_tolerance * level && mu <= 1e-7 {
                    last.converged = true;
                    break;
                }
                newton_steps += 1;
                if newton_steps > p.solver.newton_iterations {
                    // This sweep only found the budget spent.
                    last.iterations -= 1;
                    break;
                }
            }
            Hessian::GaussNewton => {
                gn_steps += 1;
                if gn_steps > p.solver.max_iterations {
                    last.iterations -= 1;
                    break;
                }
            }
        }
        let mut alpha = 1.0;
        let mut accepted = false;
        while alpha > 1e-4 {
            let expect = -(sw.d1 * alpha + 0.5 * sw.d2 * alpha * alpha);
            let bound = j - 0.1 * expect;
            let (tx, tu) = &mut trial;
            if let Some(nj) = rollout_into(track, &ivs, &xs, &us, &gains, alpha, bound, p, tx, tu) {
                if j - nj >= 0.1 * expect {
                    // The trial becomes the iterate; the old iterate's
                    // storage holds the next trials.
                    std::mem::swap(&mut xs, tx);
                    std::mem::swap(&mut us, tu);
                    j = nj;
                    accepted = true;
                    break;
                }
            }
            alpha *= 0.5;
        }
        if accepted {
            mu = (mu * 0.1).max(1e-9);
            progress(it, j);
        } else {
            mu = (mu * 10.0).max(1e-6);
            if mu > 1e8 {
                if hessian == Hessian::Exact {
                    break;
                }
                return Err(OcpError::Diverged(Divergence::LineSearch {
                    iteration: it,
                    cost: j,
                }));
            }
        }
    }
    Ok((xs, us, last))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ocp::model::{ALPHA, N};

    /// A segment ending at a stop: the reference drops from 5 m/s to the
    /// floor at the last node only, which no stage cost sees. The guess
    /// used to brake there within 0.5 m and its rollout left the model's
    /// domain ("the warm start could not be rolled out").
    #[test]
    fn a_stop_at_the_last_node_is_no_target() {
        let p = Params::default();
        let t =
            Track::sample(100.0, 0.5, |s| (0.0, 0.0, if s > 99.9 { 0.0 } else { 5.0 })).unwrap();
        let (xs, _) = warm_start(&t, &p);
        assert_eq!(xs[t.intervals()][V], xs[t.intervals() - 1][V]);
        let sol = solve(&t, &p, &mut |_, _| {}).expect("solved");
        assert!(sol.convergence.converged);
    }

    #[test]
    fn warm_start_sits_on_the_path() {
        let p = Params::default();
        let t = Track::sample(100.0, 0.5, |_| (0.02, 0.0, 10.0)).unwrap();
        let (xs, us) = warm_start(&t, &p);
        assert_eq!(xs.len(), us.len() + 1);
        assert!(xs.iter().all(|x| x[N] == 0.0 && x[ALPHA] == 0.0));
        // delta = L k / delta_max on a circle.
        assert!((xs[10][DELTA] - 0.02 * 1.4 / 0.52).abs() < 1e-12);
    }

    /// The 300 m corner finished with Newton steps: the no-pedalling cap
    /// is active along the arc (the rider holds `W_n` on `cap(phi)` in
    /// the cap's band), and the Newton finish of the direct solve reaches
    /// a point where the exact sweep without damping is positive definite
    /// at every stage, i.e. the reduced Hessian is (`super::saddle`): a
    /// certified strict minimum, no higher than the Gauss-Newton stop on
    /// the same path (Newton steps only lower J). When the penalties'
    /// Hessians were differenced across their kinks, a spurious negative
    /// pivot at a cap-riding stage left that finish uncertified, and the
    /// kept certified answer (3.927) was above the Gauss-Newton one (3.911).
    #[test]
    fn the_corner_minimum_on_the_cap_is_certified() {
        use crate::ocp::compare::corner_300m;
        use crate::ocp::cost::stage_sc;
        use crate::ocp::dump::ProblemDump;
        let t = corner_300m(0.5).expect("track");
        let mut d = ProblemDump::from_track("corner", &t, &Params::default());
        d.params.solver.max_iterations = 1000;
        d.solve().expect("solve");
        let shipped = d.rust.clone().expect("solved");
        d.params.solver.newton_tolerance = 1e-10;
        d.params.solver.newton_iterations = 1000;
        d.solve().expect("solve");
        let tight = d.rust.clone().expect("solved");
        assert!(
            shipped.converged && tight.converged,
            "{} {}",
            shipped.status,
            tight.status
        );
        assert!(
            tight.cost <= shipped.cost,
            "{} > {}",
            tight.cost,
            shipped.cost
        );
        let (xs, us) = tight.solution.expect("solution").vectors();
        let p = d.params;
        let ivs: Vec<Interval> = (0..t.intervals()).map(|k| t.interval(k)).collect();
        let on_cap = (0..t.intervals())
            .filter(|&k| {
                let q = stage_sc(
                    &xs[k],
                    &us[k],
                    &ivs[k].start,
                    speed_ref(&t, k, &p),
                    0.5,
                    &p,
                    false,
                    xs[k][ALPHA].sin_cos(),
                );
                q.active & 4 != 0
            })
            .count();
        assert!(on_cap > 10, "{on_cap} stages on the cap");
        let mut gains = vec![
            Gain {
                ff: Default::default(),
                fb: Default::default(),
            };
            t.intervals()
        ];
        let sw = sweep(&t, &ivs, &xs, &us, &p, 0.0, Hessian::Exact, &mut gains)
            .expect("positive definite");
        assert!(-(sw.d1 + 0.5 * sw.d2) <= 1e-10 * tight.cost.max(1.0));
    }
}
