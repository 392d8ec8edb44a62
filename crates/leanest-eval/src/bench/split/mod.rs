//! `bench imu|gps|car --split tune|test`: every method and baseline on
//! populations of rides ([`leanest_sim::population`]) instead of the fixed
//! scenarios, scored per draw and summarised per family x method by the
//! median, p95 and worst over the draws ([`super::spread`]).
//!
//! Protocol (issue 20, "tune on one half, report the other"):
//!
//! * each family's first `draws` seeds of the chosen half
//!   ([`Split::seeds`]) are drawn and simulated with the draw's own
//!   machine, rider, road and sensors;
//! * every method runs with the command line's defaults, as a user gets
//!   it: nothing the simulator knows about the ride and a user does not
//!   (the rider's lead and smoothing, the gyros' filter delay, the antenna
//!   mount, the GNSS latency, the payload) is passed in. Rows that need
//!   such a per-ride truth (the old `-lead` and `blend-delay` rows) are
//!   left out;
//! * anything fitted for a method (the speed method's warping) is fitted
//!   on a draw of the `tune` half, whichever half is reported;
//! * a ride whose estimate has a non-finite value in the scored part gets
//!   NaN scores, which rank worst in the spread.
//!
//! The three systems are in [`imu`], [`gps`] and [`car`]; this module
//! holds what they share: the options, the per-draw scores, the parallel
//! run over draws and the summary tables.

pub mod car;
pub mod gps;
pub mod imu;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use serde::Serialize;

pub use leanest_sim::population::Split;

use super::spread::Spread;

/// Draws per family when not told (issue 20: at least 20).
pub const DEFAULT_DRAWS: usize = 20;

/// How to run a split bench.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitOptions {
    /// Which half of the seeds.
    pub split: Split,
    /// Draws per family (the half's first seeds).
    pub draws: usize,
    /// Families (empty: the system's default list).
    pub families: Vec<String>,
    /// Worker threads (draws run in parallel).
    pub threads: usize,
}

impl SplitOptions {
    /// `draws` draws of `split`, the default families, two threads.
    pub fn new(split: Split, draws: usize) -> Self {
        SplitOptions {
            split,
            draws,
            families: Vec::new(),
            threads: 2,
        }
    }
}

/// Why a split bench failed.
#[derive(Debug, thiserror::Error)]
pub enum SplitError {
    /// No draws asked for.
    #[error("--draws must be at least 1")]
    NoDraws,
    /// A family name is unknown for this system.
    #[error("no {system} family named '{name}' (known: {known})")]
    UnknownFamily {
        /// `imu`, `gps` or `car`.
        system: &'static str,
        /// The name given.
        name: String,
        /// The valid names, comma separated.
        known: String,
    },
    /// One draw failed.
    #[error("{family} seed {seed}: {reason}")]
    Draw {
        /// Family.
        family: String,
        /// Seed.
        seed: u64,
        /// What failed.
        reason: String,
    },
    /// The warping fit on the tune half failed.
    #[error("warping fit on {family} seed {seed}: {reason}")]
    Warping {
        /// Family.
        family: String,
        /// Seed.
        seed: u64,
        /// What failed.
        reason: String,
    },
}

/// One method's scores on one draw.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DrawScore {
    /// Family (for `gps`, a subset such as `bicycle-descent 1 Hz` is
    /// formed when summarising, not here).
    pub family: String,
    /// Seed.
    pub seed: u64,
    /// What was drawn, one line (machine, sensors, rider).
    pub draw: String,
    /// Method label.
    pub method: String,
    /// Named scores (`roll_rmse_deg`, ...), in the system's metric order.
    pub values: Vec<(String, f64)>,
}

impl DrawScore {
    /// The score named `metric`.
    pub fn get(&self, metric: &str) -> Option<f64> {
        self.values
            .iter()
            .find(|(m, _)| m == metric)
            .map(|(_, v)| *v)
    }
}

/// One family x method x metric, over the draws.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Family (or family subset).
    pub family: String,
    /// Method label.
    pub method: String,
    /// Metric name.
    pub metric: String,
    /// Median, p95, worst over the draws.
    pub spread: Spread,
}

/// A split bench's whole output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SplitReport {
    /// `imu`, `gps` or `car`.
    pub system: String,
    /// `tune` or `test`.
    pub split: String,
    /// Seeds used per family.
    pub seeds: Vec<u64>,
    /// Lines on how it was run (warping fit, scoring), for the tables' head.
    pub notes: Vec<String>,
    /// Every metric, in table order.
    pub metrics: Vec<Metric>,
    /// Per family x method x metric.
    pub summary: Vec<Summary>,
    /// Every draw x method.
    pub draws: Vec<DrawScore>,
}

/// A metric as tabled.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metric {
    /// Key in [`DrawScore::values`].
    pub key: String,
    /// Title of its table.
    pub title: String,
    /// Decimals printed.
    pub digits: usize,
}

impl Metric {
    fn new(key: &str, title: &str, digits: usize) -> Self {
        Metric {
            key: key.into(),
            title: title.into(),
            digits,
        }
    }
}

/// Check `opts.families` against `known` (all of them when empty).
fn families(
    system: &'static str,
    opts: &SplitOptions,
    known: &[&'static str],
    default: &[&'static str],
) -> Result<Vec<&'static str>, SplitError> {
    if opts.draws == 0 {
        return Err(SplitError::NoDraws);
    }
    if opts.families.is_empty() {
        return Ok(default.to_vec());
    }
    opts.families
        .iter()
        .map(|f| {
            known
                .iter()
                .find(|k| **k == f.as_str())
                .copied()
                .ok_or_else(|| SplitError::UnknownFamily {
                    system,
                    name: f.clone(),
                    known: known.join(", "),
                })
        })
        .collect()
}

/// Run `job(family, seed)` for every family x seed on `threads` threads;
/// `progress(done, total, what)` after each. Results in job order; the
/// first error (in job order) wins.
fn run_draws(
    families: &[&'static str],
    seeds: &[u64],
    threads: usize,
    job: &(dyn Fn(&'static str, u64) -> Result<Vec<DrawScore>, SplitError> + Sync),
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<Vec<DrawScore>, SplitError> {
    let jobs: Vec<(&'static str, u64)> = families
        .iter()
        .flat_map(|f| seeds.iter().map(move |&s| (*f, s)))
        .collect();
    type Slot = Option<Result<Vec<DrawScore>, SplitError>>;
    let results: Mutex<Vec<Slot>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    let (next, done) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let work = || loop {
        let k = next.fetch_add(1, Ordering::SeqCst);
        let Some(&(family, seed)) = jobs.get(k) else {
            break;
        };
        let r = job(family, seed);
        let d = done.fetch_add(1, Ordering::SeqCst) + 1;
        progress(d, jobs.len(), &format!("{family} seed {seed}"));
        if let Ok(mut g) = results.lock() {
            g[k] = Some(r);
        }
    };
    std::thread::scope(|s| {
        for _ in 1..threads.max(1) {
            s.spawn(work);
        }
        work();
    });
    let mut out = Vec::new();
    for r in results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .flatten()
    {
        out.extend(r?);
    }
    Ok(out)
}

/// Summarise `draws` per group x method x metric, groups and methods in
/// order of first appearance. `group(score)` names the groups a draw
/// counts in (its family, and for `gps` also its family's 1 Hz subset).
fn summarise(
    draws: &[DrawScore],
    metrics: &[Metric],
    group: &dyn Fn(&DrawScore) -> Vec<String>,
) -> Vec<Summary> {
    let mut groups: Vec<String> = Vec::new();
    let mut methods: Vec<String> = Vec::new();
    for d in draws {
        for g in group(d) {
            if !groups.contains(&g) {
                groups.push(g);
            }
        }
        if !methods.contains(&d.method) {
            methods.push(d.method.clone());
        }
    }
    let mut out = Vec::new();
    for g in &groups {
        for m in &methods {
            let of: Vec<&DrawScore> = draws
                .iter()
                .filter(|d| &d.method == m && group(d).contains(g))
                .collect();
            for metric in metrics {
                let v: Vec<f64> = of
                    .iter()
                    .map(|d| d.get(&metric.key).unwrap_or(f64::NAN))
                    .collect();
                if let Some(spread) = Spread::of(&v) {
                    out.push(Summary {
                        family: g.clone(),
                        method: m.clone(),
                        metric: metric.key.clone(),
                        spread,
                    });
                }
            }
        }
    }
    out
}

impl SplitReport {
    /// The markdown tables: one per metric, a row per method, a column per
    /// family, each cell `median / p95 / worst` over the draws.
    pub fn to_markdown(&self) -> String {
        let mut groups: Vec<&str> = Vec::new();
        let mut methods: Vec<&str> = Vec::new();
        for s in &self.summary {
            if !groups.contains(&s.family.as_str()) {
                groups.push(&s.family);
            }
            if !methods.contains(&s.method.as_str()) {
                methods.push(&s.method);
            }
        }
        let first = self.seeds.first().copied().unwrap_or(0);
        let last = self.seeds.last().copied().unwrap_or(0);
        let mut s = format!(
            "`bench {} --split {} --draws {}`: seeds {first}-{last} of the {} half for every family. \
             Each cell is median / p95 / worst over the draws; p95 is the nearest-rank 95th percentile \
             (the ceil(0.95 n)-th smallest value: the second worst of 20).\n\n",
            self.system,
            self.split,
            self.seeds.len(),
            self.split
        );
        for n in &self.notes {
            s += &format!("- {n}\n");
        }
        // The draws in each group (the same for every method and metric).
        let count = |g: &str| {
            self.summary
                .iter()
                .find(|x| x.family == g)
                .map_or(0, |x| x.spread.n)
        };
        let cell = |g: &str, m: &str, metric: &Metric| match self
            .summary
            .iter()
            .find(|x| x.family == g && x.method == m && x.metric == metric.key)
        {
            Some(x) => {
                let nan = if x.spread.non_finite > 0 {
                    format!(" ({} NaN)", x.spread.non_finite)
                } else {
                    String::new()
                };
                format!(" {}{nan} |", x.spread.cell(metric.digits))
            }
            None => " - |".to_string(),
        };
        // A row per method and a column per family, or the other way
        // round when there are more groups than methods (`gps`).
        let by_group = groups.len() > methods.len();
        for metric in &self.metrics {
            s += &format!("\n{}:\n\n", metric.title);
            if by_group {
                s += "| family | n |";
                for m in &methods {
                    s += &format!(" {m} |");
                }
                s += "\n|---|---:|";
                s += &"---|".repeat(methods.len());
                s += "\n";
                for g in &groups {
                    s += &format!("| {g} | {} |", count(g));
                    for m in &methods {
                        s += &cell(g, m, metric);
                    }
                    s += "\n";
                }
            } else {
                s += "| method |";
                for g in &groups {
                    s += &format!(" {g} (n = {}) |", count(g));
                }
                s += "\n|---|";
                s += &"---|".repeat(groups.len());
                s += "\n";
                for m in &methods {
                    s += &format!("| {m} |");
                    for g in &groups {
                        s += &cell(g, m, metric);
                    }
                    s += "\n";
                }
            }
        }
        s
    }
}

/// RMSE and peak |error| of `est - truth` over the pairs where the truth is
/// finite; NaN for both when any such estimate is not finite (a blown-up
/// estimator must rank worst, not have its NaN samples left out), `None`
/// when no pair is left.
fn rmse_peak(est: &[f64], truth: &[f64]) -> Option<(f64, f64)> {
    let (mut n, mut s2, mut peak) = (0usize, 0.0, 0.0_f64);
    for (&e, &r) in est.iter().zip(truth) {
        if !r.is_finite() {
            continue;
        }
        if !e.is_finite() {
            return Some((f64::NAN, f64::NAN));
        }
        n += 1;
        s2 += (e - r) * (e - r);
        peak = peak.max((e - r).abs());
    }
    (n > 0).then(|| ((s2 / n as f64).sqrt(), peak))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(family: &str, seed: u64, method: &str, v: f64) -> DrawScore {
        DrawScore {
            family: family.into(),
            seed,
            draw: String::new(),
            method: method.into(),
            values: vec![("x".into(), v)],
        }
    }

    #[test]
    fn summary_groups_by_family_and_method() {
        let mut d = Vec::new();
        for k in 0..4 {
            d.push(score("a", k, "m1", k as f64));
            d.push(score("a", k, "m2", 10.0 * k as f64));
            d.push(score("b", k, "m1", 100.0 + k as f64));
        }
        let metrics = [Metric::new("x", "X", 1)];
        let s = summarise(&d, &metrics, &|d| vec![d.family.clone()]);
        // a x {m1, m2}, b x m1 (b has no m2 draws: no row).
        assert_eq!(s.len(), 3);
        let find = |f: &str, m: &str| s.iter().find(|x| x.family == f && x.method == m).unwrap();
        assert_eq!(find("a", "m1").spread.median, 1.5);
        assert_eq!(find("a", "m2").spread.worst, 30.0);
        assert_eq!(find("b", "m1").spread.p95, 103.0);
        let r = SplitReport {
            system: "imu".into(),
            split: "test".into(),
            seeds: vec![2000, 2001, 2002, 2003],
            notes: vec![],
            metrics: metrics.to_vec(),
            summary: s,
            draws: d,
        };
        let md = r.to_markdown();
        assert!(md.contains("| method | a (n = 4) | b (n = 4) |"), "{md}");
        assert!(
            md.contains("| m1 | 1.5 / 3.0 / 3.0 | 101.5 / 103.0 / 103.0 |"),
            "{md}"
        );
        assert!(md.contains("| m2 | 15.0 / 30.0 / 30.0 | - |"), "{md}");
        // More groups than methods: a row per group.
        let one: Vec<Summary> = r
            .summary
            .iter()
            .filter(|x| x.method == "m1")
            .cloned()
            .collect();
        let t = SplitReport {
            summary: one,
            ..r.clone()
        }
        .to_markdown();
        assert!(t.contains("| family | n | m1 |"), "{t}");
        assert!(t.contains("| b | 4 | 101.5 / 103.0 / 103.0 |"), "{t}");
    }

    #[test]
    fn rmse_peak_of_known_errors() {
        let (r, p) = rmse_peak(&[1.0, 2.0, 5.0], &[1.0, 0.0, 1.0]).unwrap();
        // errors 0, 2, 4: RMSE sqrt(20/3), peak 4.
        assert!((r - (20.0_f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(p, 4.0);
        // A NaN truth is skipped, a NaN estimate poisons.
        assert_eq!(rmse_peak(&[1.0, 9.0], &[0.0, f64::NAN]), Some((1.0, 1.0)));
        assert!(rmse_peak(&[f64::NAN, 1.0], &[0.0, 0.0]).unwrap().0.is_nan());
        assert!(rmse_peak(&[1.0], &[f64::NAN]).is_none());
    }

    #[test]
    fn unknown_family_and_no_draws_are_errors() {
        let mut o = SplitOptions::new(Split::Test, 0);
        assert!(matches!(
            families("imu", &o, &["a"], &["a"]),
            Err(SplitError::NoDraws)
        ));
        o.draws = 2;
        o.families = vec!["b".into()];
        let e = families("imu", &o, &["a"], &["a"]).unwrap_err().to_string();
        assert!(e.contains("'b'") && e.contains("known: a"), "{e}");
    }
}
