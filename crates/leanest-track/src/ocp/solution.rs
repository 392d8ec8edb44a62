//! The solved ride on the mesh, and how the solver got there.

use super::model::{
    acc_lat, acc_long, s_dot, Control, State, ALPHA, DELTA, N, PHI, PHI_DOT, POWER, V,
};
use super::params::Params;
use super::problem::Track;

/// How the solver ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convergence {
    /// Whether the stopping test passed.
    pub converged: bool,
    /// Gauss-Newton iterations (sweeps) done.
    pub iterations: usize,
    /// Final cost J (dimensionless).
    pub cost: f64,
    /// Decrease a further full Gauss-Newton step predicts.
    pub predicted_decrease: f64,
    /// Largest |dJ/du_k| / h over the ride (stationarity residual per metre).
    pub kkt_residual: f64,
}

/// States and derived signals at every mesh node (vectors N + 1 long; the
/// controls hold over the interval that starts at the node, the last one
/// repeats).
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Arc length s, m.
    pub s: Vec<f64>,
    /// Time from the start, s: `t' = (1 - n k) / (v cos(alpha))` integrated
    /// by the trapezoidal rule.
    pub t: Vec<f64>,
    /// Lateral offset n from the path, m (positive right).
    pub n: Vec<f64>,
    /// Heading relative to the path tangent alpha, rad.
    pub alpha: Vec<f64>,
    /// Speed v, m/s.
    pub speed: Vec<f64>,
    /// Roll phi, rad (positive leaning right).
    pub roll: Vec<f64>,
    /// Roll rate phi_dot, rad/s.
    pub roll_rate: Vec<f64>,
    /// Normalised steering delta_n.
    pub steer: Vec<f64>,
    /// Normalised power W_n.
    pub power: Vec<f64>,
    /// Steering-rate control u_delta, 1/s.
    pub steer_rate: Vec<f64>,
    /// Power-rate control u_W, 1/s.
    pub power_rate: Vec<f64>,
    /// Longitudinal acceleration v_dot, m/s^2.
    pub acc_long: Vec<f64>,
    /// Lateral acceleration `v^2 delta / L`, m/s^2 (positive right).
    pub acc_lat: Vec<f64>,
    /// How the solver ended.
    pub convergence: Convergence,
}

impl Solution {
    /// The segments' solutions one after the other (their `s` already the
    /// ride's), with one convergence report: converged if every one is, the
    /// iterations, costs and predicted decreases summed, the largest KKT
    /// residual.
    pub(crate) fn concat(parts: Vec<Solution>) -> Option<Solution> {
        let mut it = parts.into_iter();
        let mut all = it.next()?;
        for p in it {
            let t0 = all.t.last().copied().unwrap_or(0.0);
            all.t.extend(p.t.iter().map(|t| t + t0));
            for (dst, src) in [
                (&mut all.s, &p.s),
                (&mut all.n, &p.n),
                (&mut all.alpha, &p.alpha),
                (&mut all.speed, &p.speed),
                (&mut all.roll, &p.roll),
                (&mut all.roll_rate, &p.roll_rate),
                (&mut all.steer, &p.steer),
                (&mut all.power, &p.power),
                (&mut all.steer_rate, &p.steer_rate),
                (&mut all.power_rate, &p.power_rate),
                (&mut all.acc_long, &p.acc_long),
                (&mut all.acc_lat, &p.acc_lat),
            ] {
                dst.extend_from_slice(src);
            }
            let (a, b) = (&mut all.convergence, p.convergence);
            a.converged &= b.converged;
            a.iterations += b.iterations;
            a.cost += b.cost;
            a.predicted_decrease += b.predicted_decrease;
            a.kkt_residual = a.kkt_residual.max(b.kkt_residual);
        }
        Some(all)
    }

    /// Tabulate the trajectory `(xs, us)` on `track`.
    pub fn from_trajectory(
        track: &Track,
        xs: &[State],
        us: &[Control],
        p: &Params,
        convergence: Convergence,
    ) -> Solution {
        let nodes = xs.len();
        let col = |i: usize| xs.iter().map(|x| x[i]).collect::<Vec<f64>>();
        let ctl = |i: usize| {
            (0..nodes)
                .map(|k| us.get(k).or(us.last()).map_or(0.0, |u| u[i]))
                .collect::<Vec<f64>>()
        };
        let mut t = Vec::with_capacity(nodes);
        let mut acc = 0.0;
        let mut prev = 1.0 / s_dot(&xs[0], track.curvature[0]).0;
        t.push(0.0);
        for (x, &k) in xs.iter().zip(&track.curvature).skip(1) {
            let cur = 1.0 / s_dot(x, k).0;
            acc += 0.5 * track.mesh * (prev + cur);
            prev = cur;
            t.push(acc);
        }
        Solution {
            s: (0..nodes).map(|k| track.s(k)).collect(),
            t,
            n: col(N),
            alpha: col(ALPHA),
            speed: col(V),
            roll: col(PHI),
            roll_rate: col(PHI_DOT),
            steer: col(DELTA),
            power: col(POWER),
            steer_rate: ctl(0),
            power_rate: ctl(1),
            acc_long: (0..nodes)
                .map(|k| acc_long(&xs[k], &track.road(k), p))
                .collect(),
            acc_lat: xs.iter().map(|x| acc_lat(x, p)).collect(),
            convergence,
        }
    }
}
