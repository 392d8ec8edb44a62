//! Gain sweep of the two sliding-mode methods: accuracy against chattering,
//! compared at EQUAL accuracy (issue 5's "the super-twisting observer
//! chattering less than the first-order one at equal accuracy").
//!
//! Both methods take their gains from one physical bound (the road's slope
//! rate `|sigma'|`, [`Tuning::slope_rate`]); the sweep runs each over a range
//! of bounds and, per bound, scores the mean slope RMSE and the mean total
//! variation per second (TV/s, [`super::car::chattering`]) over every car
//! scenario and seed. The bank differentiators' bounds
//! ([`Tuning::roll_accel`], [`Tuning::roll_jerk`]) are scaled by the same
//! factor `bound / slope_rate_default`, so the bank columns sweep too.
//!
//! A bound buys accuracy with chattering only up to a point: too small, the
//! estimate lags (large RMSE, small TV); too large, it follows the noise
//! (RMSE grows again, TV keeps growing). The useful settings are the
//! Pareto front `F = {(r, v)}` of (RMSE, TV) points no other point beats in
//! both. Sorted by RMSE, the front's TV is strictly decreasing; between two
//! front points `(r_i, v_i)`, `(r_j, v_j)` with `r_i <= r <= r_j` the TV at
//! accuracy `r` is read piecewise linearly,
//!
//! ```text
//! v(r) = v_i + (v_j - v_i) (r - r_i) / (r_j - r_i)
//! ```
//!
//! and the two methods are compared by `v_st(r) / v_smo(r)` at several
//! accuracies `r` in the RMSE range both fronts cover.

use super::car::{chattering, estimate, CarBenchError, SCORE_FROM};
use crate::evaluate::Metrics;
use leanest_core::observer::{CarMethod, Tuning};
use leanest_sim::car::{self, CAR_SCENARIOS};
use serde::Serialize;

/// Default slope-rate bounds swept, rad/s.
pub const DEFAULT_BOUNDS: [f64; 8] = [0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.10, 0.12];
/// The methods swept: the first-order observer (the reference the others
/// are compared with), the super-twisting, Levant's second-order one.
pub const SWEPT: [CarMethod; 3] = [CarMethod::Smo, CarMethod::SuperTwisting, CarMethod::Levant];
/// Accuracy levels at which the fronts are compared.
pub const LEVELS: usize = 5;

/// `tuning` with slope-rate bound `bound` (rad/s) and the other bounds
/// (slope acceleration, roll) scaled by `bound / tuning.slope_rate`.
pub fn scaled(tuning: Tuning, bound: f64) -> Tuning {
    let f = if tuning.slope_rate > 0.0 {
        bound / tuning.slope_rate
    } else {
        1.0
    };
    Tuning {
        slope_rate: bound,
        slope_accel: tuning.slope_accel * f,
        roll_accel: tuning.roll_accel * f,
        roll_jerk: tuning.roll_jerk * f,
        ..tuning
    }
}

/// Accuracy and chattering of one method at one bound on one ride.
#[derive(Debug, Clone, Serialize)]
pub struct SweepRun {
    /// Scenario.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// Method name.
    pub method: String,
    /// Slope-rate bound, rad/s.
    pub bound: f64,
    /// Slope RMSE, deg.
    pub slope_rmse: f64,
    /// Slope TV per second, deg/s.
    pub slope_tv: f64,
    /// Bank RMSE, deg.
    pub bank_rmse: f64,
    /// Bank TV per second, deg/s.
    pub bank_tv: f64,
}

/// The means of [`SweepRun`]s over scenarios and seeds, per method and bound.
#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    /// Method name.
    pub method: String,
    /// Slope-rate bound, rad/s.
    pub bound: f64,
    /// Mean slope RMSE, deg.
    pub slope_rmse: f64,
    /// Mean slope TV per second, deg/s.
    pub slope_tv: f64,
    /// Mean bank RMSE, deg.
    pub bank_rmse: f64,
    /// Mean bank TV per second, deg/s.
    pub bank_tv: f64,
    /// Rides averaged.
    pub rides: usize,
}

/// Two methods' TV at one accuracy, read off their fronts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// The method compared with the first-order SMO.
    pub method: String,
    /// Accuracy (RMSE), deg.
    pub rmse: f64,
    /// First-order SMO's TV at that RMSE, deg/s.
    pub tv_smo: f64,
    /// The method's TV at that RMSE, deg/s.
    pub tv: f64,
    /// `tv / tv_smo` (< 1: the method chatters less).
    pub ratio: f64,
}

/// A whole sweep.
#[derive(Debug, Clone, Serialize)]
pub struct Sweep {
    /// Seeds per scenario.
    pub seeds: u64,
    /// Every ride's scores.
    pub runs: Vec<SweepRun>,
    /// Means per method and bound, in method then bound order.
    pub points: Vec<SweepPoint>,
    /// Slope fronts of every other method compared with the SMO's at equal
    /// RMSE (none for a method whose front does not overlap).
    pub slope: Vec<Comparison>,
    /// Bank fronts likewise.
    pub bank: Vec<Comparison>,
}

/// Score `method` at `bound` on one ride: (slope RMSE, slope TV, bank RMSE,
/// bank TV), degrees and degrees per second, after [`SCORE_FROM`].
fn score_ride(
    ride: &leanest_sim::ride::SimulatedRide,
    model: leanest_core::observer::CarModel,
    method: CarMethod,
    tuning: Tuning,
) -> Result<[f64; 4], CarBenchError> {
    let get = |n: &str| ride.column(n);
    let tr = estimate(&get, model, method, tuning, false)?;
    let need = |n: &'static str| ride.column(n).ok_or(CarBenchError::Missing(n));
    let (slope_ref, bank_ref) = (need("slope_ref")?, need("bank_ref")?);
    let from = tr.t.partition_point(|&t| t < SCORE_FROM);
    let empty = || CarBenchError::Empty {
        scenario: ride.scenario.clone(),
    };
    let rmse = |est: &[f64], r: &[f64]| -> Result<f64, CarBenchError> {
        let (est, r) = (
            est.get(from..).ok_or_else(empty)?,
            r.get(from..).ok_or_else(empty)?,
        );
        let e: Vec<f64> = est.iter().zip(r).map(|(e, r)| e - r).collect();
        Ok(Metrics::from_errors(&e, &r[..e.len()])
            .map_err(|_| empty())?
            .rmse)
    };
    let deg = 180.0 / std::f64::consts::PI;
    let ts = &tr.t[from..];
    Ok([
        rmse(&tr.slope, slope_ref)? * deg,
        chattering(ts, &tr.slope[from..]) * deg,
        rmse(&tr.bank, bank_ref)? * deg,
        chattering(ts, &tr.bank[from..]) * deg,
    ])
}

/// Sweep [`SWEPT`] over `bounds` (rad/s) on every car scenario, seeds
/// `1..=seeds`, at log rate `rate` Hz, around `tuning`. `progress` gets a
/// label and the fraction done.
pub fn run(
    bounds: &[f64],
    seeds: u64,
    rate: f64,
    tuning: Tuning,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<Sweep, CarBenchError> {
    let total = (CAR_SCENARIOS.len() * seeds as usize * bounds.len() * SWEPT.len()).max(1) as f64;
    let mut done = 0.0;
    let mut runs = Vec::new();
    for sc in CAR_SCENARIOS {
        let cfg = car::config_for(sc, None)?;
        let model = cfg.vehicle.model();
        for seed in 1..=seeds {
            progress(sc.name, done / total);
            let ride = car::simulate(sc, &cfg, seed, rate, &mut |_| {})?;
            for &m in &SWEPT {
                for &b in bounds {
                    let [sr, st, br, bt] = score_ride(&ride, model, m, scaled(tuning, b))?;
                    runs.push(SweepRun {
                        scenario: sc.name.to_string(),
                        seed,
                        method: m.name().to_string(),
                        bound: b,
                        slope_rmse: sr,
                        slope_tv: st,
                        bank_rmse: br,
                        bank_tv: bt,
                    });
                    done += 1.0;
                    progress(sc.name, done / total);
                }
            }
        }
    }
    progress("done", 1.0);
    let points = mean_points(&runs, bounds);
    let pick = |m: CarMethod, f: &dyn Fn(&SweepPoint) -> (f64, f64)| -> Vec<(f64, f64)> {
        points
            .iter()
            .filter(|p| p.method == m.name())
            .map(f)
            .collect()
    };
    let fronts = |f: &dyn Fn(&SweepPoint) -> (f64, f64)| -> Vec<Comparison> {
        let smo = pareto_front(&pick(CarMethod::Smo, f));
        SWEPT[1..]
            .iter()
            .flat_map(|&m| compare(m.name(), &smo, &pareto_front(&pick(m, f)), LEVELS))
            .collect()
    };
    let slope = fronts(&|p| (p.slope_rmse, p.slope_tv));
    let bank = fronts(&|p| (p.bank_rmse, p.bank_tv));
    Ok(Sweep {
        seeds,
        runs,
        points,
        slope,
        bank,
    })
}

/// Means of `runs` per method (in [`SWEPT`] order) and bound.
pub fn mean_points(runs: &[SweepRun], bounds: &[f64]) -> Vec<SweepPoint> {
    let mut out = Vec::new();
    for m in SWEPT {
        for &b in bounds {
            let g: Vec<&SweepRun> = runs
                .iter()
                .filter(|r| r.method == m.name() && r.bound == b)
                .collect();
            let n = g.len().max(1) as f64;
            let mean = |f: &dyn Fn(&SweepRun) -> f64| g.iter().map(|r| f(r)).sum::<f64>() / n;
            out.push(SweepPoint {
                method: m.name().to_string(),
                bound: b,
                slope_rmse: mean(&|r| r.slope_rmse),
                slope_tv: mean(&|r| r.slope_tv),
                bank_rmse: mean(&|r| r.bank_rmse),
                bank_tv: mean(&|r| r.bank_tv),
                rides: g.len(),
            });
        }
    }
    out
}

/// The Pareto front of (RMSE, TV) points: the finite points no other point
/// beats in both (lower or equal RMSE AND lower TV), sorted by RMSE
/// ascending, hence TV strictly descending.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(r, v)| r.is_finite() && v.is_finite())
        .collect();
    // Ties in RMSE: the lower TV first, so the other is dropped below.
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for q in p {
        if front.last().is_none_or(|l| q.1 < l.1) {
            front.push(q);
        }
    }
    front
}

/// TV at accuracy `rmse` on a front from [`pareto_front`], piecewise linear
/// between its points (module docs); `None` outside the front's RMSE range.
pub fn tv_at(front: &[(f64, f64)], rmse: f64) -> Option<f64> {
    let (first, last) = (front.first()?, front.last()?);
    if !(rmse >= first.0 && rmse <= last.0) {
        return None;
    }
    if front.len() == 1 {
        return Some(first.1);
    }
    let j = front
        .partition_point(|p| p.0 < rmse)
        .clamp(1, front.len() - 1);
    let (a, b) = (front[j - 1], front[j]);
    if b.0 <= a.0 {
        return Some(a.1.min(b.1));
    }
    Some(a.1 + (b.1 - a.1) * (rmse - a.0) / (b.0 - a.0))
}

/// The SMO's front `smo` and `method`'s front `other`: their TV at `levels`
/// RMSEs evenly spread over the range both cover, ends included (one level
/// if that range is a single point, none if the fronts do not overlap).
pub fn compare(
    method: &str,
    smo: &[(f64, f64)],
    other: &[(f64, f64)],
    levels: usize,
) -> Vec<Comparison> {
    let range = |f: &[(f64, f64)]| Some((f.first()?.0, f.last()?.0));
    let (Some((a0, a1)), Some((b0, b1))) = (range(smo), range(other)) else {
        return Vec::new();
    };
    let (lo, hi) = (a0.max(b0), a1.min(b1));
    // Fronts from `pareto_front` are finite; on any other, `tv_at` rejects
    // the levels it cannot read.
    if lo > hi || levels == 0 {
        return Vec::new();
    }
    let n = if hi > lo { levels } else { 1 };
    (0..n)
        .filter_map(|i| {
            let r = if n == 1 {
                lo
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            };
            let (v_smo, v) = (tv_at(smo, r)?, tv_at(other, r)?);
            Some(Comparison {
                method: method.to_string(),
                rmse: r,
                tv_smo: v_smo,
                tv: v,
                ratio: v / v_smo,
            })
        })
        .collect()
}

/// Markdown: the per-bound table, then the two comparisons at equal RMSE.
pub fn markdown(s: &Sweep) -> String {
    let mut out = format!(
        "Means over {} scenarios x {} seeds.\n\n| method | slope-rate bound rad/s | slope RMSE deg | slope TV deg/s | bank RMSE deg | bank TV deg/s |\n|---|---|---|---|---|---|\n",
        CAR_SCENARIOS.len(),
        s.seeds
    );
    for p in &s.points {
        out.push_str(&format!(
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |\n",
            p.method, p.bound, p.slope_rmse, p.slope_tv, p.bank_rmse, p.bank_tv
        ));
    }
    for (what, c) in [("slope", &s.slope), ("bank", &s.bank)] {
        out.push_str(&format!(
            "\n{what} TV at equal RMSE (piecewise linear on each method's Pareto front):\n\n"
        ));
        out.push_str(
            "| method | RMSE deg | smo TV deg/s | method TV deg/s | method/SMO |\n|---|---|---|---|---|\n",
        );
        for m in &SWEPT[1..] {
            if !c.iter().any(|r| r.method == m.name()) {
                let span = |m: CarMethod| {
                    let f = s
                        .points
                        .iter()
                        .filter(|p| p.method == m.name())
                        .map(|p| {
                            if what == "slope" {
                                (p.slope_rmse, p.slope_tv)
                            } else {
                                (p.bank_rmse, p.bank_tv)
                            }
                        })
                        .collect::<Vec<_>>();
                    let f = pareto_front(&f);
                    match (f.first(), f.last()) {
                        (Some(a), Some(b)) => {
                            format!("RMSE {:.3}..{:.3} at TV {:.3}..{:.3}", a.0, b.0, a.1, b.1)
                        }
                        _ => "empty".to_string(),
                    }
                };
                out.push_str(&format!(
                    "| {} | no overlap: front {} vs smo {} | | | |\n",
                    m.name(),
                    span(*m),
                    span(CarMethod::Smo)
                ));
            }
        }
        for r in c.iter() {
            out.push_str(&format!(
                "| {} | {:.3} | {:.3} | {:.3} | {:.3} |\n",
                r.method, r.rmse, r.tv_smo, r.tv, r.ratio
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    // Two synthetic fronts with known answers: TV linear in RMSE on each
    // segment, the super-twisting one exactly half the first-order one, so
    // the interpolated ratio is 0.5 at every level, not just at the nodes.
    const SMO: [(f64, f64); 3] = [(0.1, 4.0), (0.2, 2.0), (0.4, 1.0)];
    const ST: [(f64, f64); 3] = [(0.1, 2.0), (0.2, 1.0), (0.4, 0.5)];

    #[test]
    fn front_drops_dominated_and_non_finite_points() {
        // (0.3, 2.5) is beaten by (0.2, 2.0); (0.5, 1.2) by (0.4, 1.0); the
        // tie at RMSE 0.1 keeps the lower TV.
        let pts = [
            (0.4, 1.0),
            (0.3, 2.5),
            (0.1, 4.5),
            (0.1, 4.0),
            (f64::NAN, 0.1),
            (0.2, 2.0),
            (0.5, 1.2),
            (0.05, f64::INFINITY),
        ];
        assert_eq!(pareto_front(&pts), SMO.to_vec());
    }

    #[test]
    fn tv_is_piecewise_linear_on_the_front() {
        let f = SMO.to_vec();
        assert_eq!(tv_at(&f, 0.1), Some(4.0));
        assert!((tv_at(&f, 0.15).unwrap_or(f64::NAN) - 3.0).abs() < 1e-12);
        assert!((tv_at(&f, 0.3).unwrap_or(f64::NAN) - 1.5).abs() < 1e-12);
        assert_eq!(tv_at(&f, 0.4), Some(1.0));
        assert_eq!(tv_at(&f, 0.09), None);
        assert_eq!(tv_at(&f, 0.41), None);
        assert_eq!(tv_at(&f, f64::NAN), None);
        assert_eq!(tv_at(&[], 0.2), None);
    }

    #[test]
    fn compare_reads_both_fronts_over_their_common_range() {
        let c = compare("st", &SMO, &ST, 5);
        assert_eq!(c.len(), 5);
        for (i, r) in c.iter().enumerate() {
            let want = 0.1 + 0.3 * i as f64 / 4.0;
            assert!((r.rmse - want).abs() < 1e-12, "{r:?}");
            assert!((r.ratio - 0.5).abs() < 1e-12, "{r:?}");
        }
        // Shift ST's front to RMSE 0.3..0.6: the common range is 0.3..0.4,
        // where SMO reads 1.5..1.0 and ST runs (0.3, 2.0) to (0.4, 1.0).
        let st: Vec<(f64, f64)> = ST.iter().map(|(r, v)| (r + 0.2, *v)).collect();
        let c = compare("st", &SMO, &st, 3);
        let want = [(0.3, 1.5, 2.0), (0.35, 1.25, 1.5), (0.4, 1.0, 1.0)];
        assert_eq!(c.len(), 3);
        for (r, (x, a, b)) in c.iter().zip(want) {
            assert!((r.rmse - x).abs() < 1e-12, "{r:?}");
            assert!((r.tv_smo - a).abs() < 1e-12, "{r:?}");
            assert!((r.tv - b).abs() < 1e-12, "{r:?}");
            assert!((r.ratio - b / a).abs() < 1e-12, "{r:?}");
        }
        // No overlap, or an empty front: nothing to compare.
        let far: Vec<(f64, f64)> = ST.iter().map(|(r, v)| (r + 1.0, *v)).collect();
        assert!(compare("st", &SMO, &far, 5).is_empty());
        assert!(compare("st", &SMO, &[], 5).is_empty());
    }

    #[test]
    fn scaling_moves_every_bound_by_the_same_factor() {
        let t = Tuning::default();
        let s = scaled(t, 2.0 * t.slope_rate);
        assert_eq!(s.slope_rate, 2.0 * t.slope_rate);
        assert!((s.roll_accel - 2.0 * t.roll_accel).abs() < 1e-15);
        assert!((s.roll_jerk - 2.0 * t.roll_jerk).abs() < 1e-15);
        assert!((s.slope_accel - 2.0 * t.slope_accel).abs() < 1e-15);
        assert_eq!(s.smo_tau, t.smo_tau);
    }
}
