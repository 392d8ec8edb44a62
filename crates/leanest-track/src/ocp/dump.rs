//! The discretised tracking problem as JSON, so a general NLP solver
//! (`tools/ocp_ipopt.py`, CasADi with IPOPT) solves exactly what the
//! Gauss-Newton / Riccati solver solves, and checks its answer.
//!
//! One [`ProblemDump`] is one window's problem ([`super::window`]): on the
//! mesh `s_k = k h`, `k = 0..=N`, with the initial state `x_0` fixed,
//!
//! ```text
//! min  sum_{k<N} stage(x_k, u_k; road_k, v_ref_k, h) + terminal(x_N)
//! s.t. x_{k+1} = RK4(x_k, u_k; road_k, road_{k+1/2}, road_{k+1}, h)
//! ```
//!
//! with the stage and terminal costs of [`super::cost`] (penalties
//! included), the dynamics of [`super::model`] and [`super::integrate`],
//! `v_ref = max(v_gps, 2 min_speed)` ([`ProblemDump::speed_ref`]), the road
//! of node k from `curvature[k]`, `slope[k]` and the middle of an interval
//! the mean of its ends. The model's domain (`v >= min_speed`,
//! `cos alpha > 0.1`, `1 - n k > 0.05`) is no constraint of the Rust
//! solver, only where its trial steps stop; the NLP states it as bounds,
//! which are inactive at a solution.
//!
//! The dump carries the warm start the Rust solver was given (before its
//! feedback rollout and the projection under the no-pedalling cap, which
//! are part of its method) and, when it solved the problem, its solution,
//! cost, iterations and solve time. `estimate gps --dump-problem FILE`
//! writes every window a ride's solve went through ([`capture`]);
//! `bench ocp` writes the problems it compares ([`super::compare`]).

use std::cell::RefCell;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::model::{Control, State, NU, NX};
use super::params::Params;
use super::problem::Track;
use super::solver::{speed_ref, trajectory_cost, warm_start, Stage};
use super::OcpError;

/// Format tag of a dump file.
pub const FORMAT: &str = "leanest-ocp-problem/1";

/// Names of the state components, in order.
pub const STATE_NAMES: [&str; NX] = ["n", "alpha", "v", "phi", "phi_dot", "delta_n", "W_n"];
/// Names of the control components, in order.
pub const CONTROL_NAMES: [&str; NU] = ["u_delta", "u_W"];

/// States on the nodes and controls on the intervals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// `x_k`, `k = 0..=N`.
    pub xs: Vec<[f64; NX]>,
    /// `u_k`, `k = 0..N`.
    pub us: Vec<[f64; NU]>,
}

impl Trajectory {
    /// From the solver's vectors.
    pub fn new(xs: &[State], us: &[Control]) -> Trajectory {
        Trajectory {
            xs: xs.iter().map(|x| (*x).into()).collect(),
            us: us.iter().map(|u| (*u).into()).collect(),
        }
    }

    /// Back to the solver's vectors.
    pub fn vectors(&self) -> (Vec<State>, Vec<Control>) {
        (
            self.xs.iter().map(|x| State::from(*x)).collect(),
            self.us.iter().map(|u| Control::from(*u)).collect(),
        )
    }
}

/// A number that JSON wrote as `null` (serde_json writes NaN so) as NaN.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// How the Rust solver ended on a problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RustSolve {
    /// `converged`, `not converged` (iteration limit) or `diverged: why`.
    pub status: String,
    /// Whether the stopping test passed.
    pub converged: bool,
    /// Gauss-Newton iterations (sweeps), all stages and attempts.
    pub iterations: usize,
    /// Wall time of the solve, s.
    pub solve_s: f64,
    /// The cost J at the solution, as the solver evaluates it
    /// ([`super::solver`]'s trajectory cost); NaN when it diverged.
    #[serde(deserialize_with = "nan_if_null")]
    pub cost: f64,
    /// Predicted decrease of a further full step.
    #[serde(deserialize_with = "nan_if_null")]
    pub predicted_decrease: f64,
    /// Largest |dJ/du_k| / h.
    #[serde(deserialize_with = "nan_if_null")]
    pub kkt_residual: f64,
    /// The solution (absent when it diverged).
    pub solution: Option<Trajectory>,
}

impl RustSolve {
    /// The outcome of a solve of `track` that took `elapsed`.
    pub(super) fn new(
        track: &Track,
        p: &Params,
        result: &Result<Stage, OcpError>,
        elapsed: Duration,
    ) -> Self {
        let solve_s = elapsed.as_secs_f64();
        match result {
            Ok((xs, us, conv)) => RustSolve {
                status: if conv.converged {
                    "converged".into()
                } else {
                    "not converged".into()
                },
                converged: conv.converged,
                iterations: conv.iterations,
                solve_s,
                cost: trajectory_cost(track, xs, us, p),
                predicted_decrease: conv.predicted_decrease,
                kkt_residual: conv.kkt_residual,
                solution: Some(Trajectory::new(xs, us)),
            },
            Err(e) => RustSolve {
                status: match e {
                    OcpError::Diverged(m) => format!("diverged: {m}"),
                    other => other.to_string(),
                },
                converged: false,
                iterations: 0,
                solve_s,
                cost: f64::NAN,
                predicted_decrease: f64::NAN,
                kkt_residual: f64::NAN,
                solution: None,
            },
        }
    }
}

/// One discretised problem (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProblemDump {
    /// What the problem is (a bench name, or the window's place in the ride).
    pub name: String,
    /// Arc length of node 0 in the ride (or segment) it was cut from, m.
    pub start: f64,
    /// Every model, cost and solver parameter.
    pub params: Params,
    /// Mesh spacing h, m.
    pub mesh: f64,
    /// Path curvature at the nodes, 1/m.
    pub curvature: Vec<f64>,
    /// Road slope at the nodes, rad.
    pub slope: Vec<f64>,
    /// GPS speed at the nodes, m/s.
    pub speed: Vec<f64>,
    /// The speed the cost tracks at the nodes, `max(speed, 2 min_speed)`.
    pub speed_ref: Vec<f64>,
    /// Names of the state components.
    pub state_names: Vec<String>,
    /// Names of the control components.
    pub control_names: Vec<String>,
    /// The fixed initial state.
    pub x0: [f64; NX],
    /// The guess the Rust solver started from.
    pub warm_start: Trajectory,
    /// How the Rust solver ended (absent when it was not run).
    pub rust: Option<RustSolve>,
}

impl ProblemDump {
    /// The problem on `track` from the guess `guess` (whose first state is
    /// the fixed initial state), without a solution.
    pub fn new(
        name: &str,
        start: f64,
        track: &Track,
        p: &Params,
        guess: (&[State], &[Control]),
    ) -> ProblemDump {
        ProblemDump {
            name: name.into(),
            start,
            params: *p,
            mesh: track.mesh,
            curvature: track.curvature.clone(),
            slope: track.slope.clone(),
            speed: track.speed.clone(),
            speed_ref: (0..track.curvature.len())
                .map(|k| speed_ref(track, k, p))
                .collect(),
            state_names: STATE_NAMES.iter().map(|s| s.to_string()).collect(),
            control_names: CONTROL_NAMES.iter().map(|s| s.to_string()).collect(),
            x0: guess.0[0].into(),
            warm_start: Trajectory::new(guess.0, guess.1),
            rust: None,
        }
    }

    /// The whole of `track` as one problem from the solver's steady-state
    /// warm start (what `solve` does with `window = 0`).
    pub fn from_track(name: &str, track: &Track, p: &Params) -> ProblemDump {
        let (xs, us) = warm_start(track, p);
        ProblemDump::new(name, 0.0, track, p, (&xs, &us))
    }

    /// The track of the problem.
    pub fn track(&self) -> Track {
        Track {
            mesh: self.mesh,
            curvature: self.curvature.clone(),
            slope: self.slope.clone(),
            speed: self.speed.clone(),
        }
    }

    /// The cost J of `traj` on this problem, as the Rust solver evaluates it.
    pub fn cost(&self, traj: &Trajectory) -> f64 {
        let (xs, us) = traj.vectors();
        trajectory_cost(&self.track(), &xs, &us, &self.params)
    }

    /// Solve the problem with the Rust solver from its warm start, as a
    /// window is solved (directly or by the continuation over the
    /// no-pedalling cap, else through the curvature homotopy), timing it,
    /// and store the outcome in [`ProblemDump::rust`].
    pub fn solve(&mut self) -> Result<(), OcpError> {
        self.params.validate()?;
        let track = self.track();
        track.validate()?;
        let guess = self.warm_start.vectors();
        let t0 = std::time::Instant::now();
        let result = super::window::solve_one_window(&track, &self.params, guess, &mut |_, _| {});
        let elapsed = t0.elapsed();
        self.rust = Some(RustSolve::new(&track, &self.params, &result, elapsed));
        Ok(())
    }

    /// [`ProblemDump::solve`] with the lateral-weight continuation as a
    /// third path (`ocp/relaxed.rs`): the lower of it and today's answer,
    /// at several times the iterations. Not what the GPS pipeline runs.
    pub fn solve_relaxed(&mut self) -> Result<(), OcpError> {
        self.params.validate()?;
        let track = self.track();
        track.validate()?;
        let guess = self.warm_start.vectors();
        let t0 = std::time::Instant::now();
        let result = super::relaxed::solve_relaxed(&track, &self.params, guess, &mut |_, _| {});
        let elapsed = t0.elapsed();
        self.rust = Some(RustSolve::new(&track, &self.params, &result, elapsed));
        Ok(())
    }
}

/// A dump file: the problems in the order they were solved.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProblemSet {
    /// [`FORMAT`].
    pub format: String,
    /// The problems.
    pub problems: Vec<ProblemDump>,
}

impl ProblemSet {
    /// A set of `problems`.
    pub fn new(problems: Vec<ProblemDump>) -> ProblemSet {
        ProblemSet {
            format: FORMAT.into(),
            problems,
        }
    }
}

thread_local! {
    static CAPTURED: RefCell<Option<Vec<ProblemDump>>> = const { RefCell::new(None) };
}

/// Run `f`, recording every window problem the solver solves on this
/// thread meanwhile (with its outcome and time), and return them with
/// `f`'s result.
pub fn capture<R>(f: impl FnOnce() -> R) -> (R, Vec<ProblemDump>) {
    let outer = CAPTURED.with(|c| c.replace(Some(Vec::new())));
    let r = f();
    let got = CAPTURED.with(|c| c.replace(outer)).unwrap_or_default();
    // A capture inside another: the outer one sees these problems too.
    CAPTURED.with(|c| {
        if let Some(v) = c.borrow_mut().as_mut() {
            v.extend(got.iter().cloned());
        }
    });
    (r, got)
}

/// Whether a [`capture`] is recording on this thread.
pub(super) fn capturing() -> bool {
    CAPTURED.with(|c| c.borrow().is_some())
}

/// Record one window's problem and outcome, if a [`capture`] is on.
pub(super) fn record(
    start: f64,
    track: &Track,
    p: &Params,
    guess: (&[State], &[Control]),
    result: &Result<Stage, OcpError>,
    elapsed: Duration,
) {
    if !capturing() {
        return;
    }
    let n = CAPTURED.with(|c| c.borrow().as_ref().map_or(0, |v| v.len()));
    let end = start + track.s(track.intervals());
    let mut d = ProblemDump::new(
        &format!("window {n}: {start:.1}-{end:.1} m"),
        start,
        track,
        p,
        guess,
    );
    d.rust = Some(RustSolve::new(track, p, result, elapsed));
    CAPTURED.with(|c| {
        if let Some(v) = c.borrow_mut().as_mut() {
            v.push(d);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dump_round_trips_and_keeps_the_cost() {
        let p = Params::default();
        let t = Track::sample(120.0, 0.5, |s| {
            (if s > 40.0 { 0.02 } else { 0.0 }, 0.01, 9.0)
        })
        .expect("track");
        let mut d = ProblemDump::from_track("t", &t, &p);
        d.solve().expect("solve");
        let rust = d.rust.clone().expect("solved");
        assert!(rust.converged, "{}", rust.status);
        let text = serde_json::to_string(&ProblemSet::new(vec![d.clone()])).expect("json");
        let back: ProblemSet = serde_json::from_str(&text).expect("parse");
        let b = &back.problems[0];
        assert_eq!(back.format, FORMAT);
        assert_eq!((b.name.as_str(), b.params), (d.name.as_str(), d.params));
        assert_eq!(b.curvature.len(), d.curvature.len());
        assert_eq!(d.cost(rust.solution.as_ref().expect("solution")), rust.cost);
        // The cost survives the decimal round trip (to its last digits).
        let sol = b
            .rust
            .as_ref()
            .and_then(|r| r.solution.as_ref())
            .expect("parsed");
        assert!((b.cost(sol) - rust.cost).abs() <= 1e-12 * rust.cost);
    }

    #[test]
    fn capture_records_each_window() {
        let p = Params {
            solver: super::super::params::SolverSettings {
                window: 100.0,
                window_overlap: 20.0,
                ..Default::default()
            },
            ..Params::default()
        };
        let t = Track::sample(250.0, 0.5, |s| {
            (if s > 100.0 { 0.02 } else { 0.0 }, 0.0, 9.0)
        })
        .expect("track");
        let (r, got) = capture(|| super::super::solve(&t, &p, &mut |_, _| {}));
        r.expect("solve");
        // 0-120, 100-220 and the last, 200-250 m.
        let names: Vec<_> = got.iter().map(|g| &g.name).collect();
        assert_eq!(got.len(), 3, "{names:?}");
        assert_eq!((got[1].start, got[2].start), (100.0, 200.0));
        assert!(got
            .iter()
            .all(|g| g.rust.as_ref().is_some_and(|r| r.converged)));
        assert!(!capturing());
    }
}
