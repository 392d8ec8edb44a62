//! What the GPS-only diagnostics (`gps_decompose`, `gps_population`)
//! share: a draw ridden as `bench gps --split` rides it, the truth read at
//! the estimate's stamps, the RMSE in degrees, the best shift of a reading,
//! a two-thread map over the draws, the groups a draw counts in and the
//! median / p95 of a column. (`gps_floor`'s truth floors, `floor.rs`
//! here, are declared from `gps_floor` alone.)
//!
//! The truth is read here only to score; nothing of it reaches an estimate.

use leanest_core::series::interp_clamped;
use leanest_eval::bench::split::gps::{fixes_of, vehicle_preset, RATE_HZ};
use leanest_pipeline::gps::GpsOptions;
use leanest_sim::population::{Draw, FAMILIES};
use leanest_sim::ride::SimulatedRide;
use leanest_track::ocp::segments::MESH_REFERENCE_SPEED;
use leanest_track::ocp::Params;
use leanest_track::ride::Ride;
use leanest_track::vehicle::preset;

/// The examples' result.
pub type Res<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// A draw ridden as the split bench rides it: the simulated log, its fixes
/// as the CSV reader takes them, and the draw's vehicle preset.
pub struct Ridden {
    /// The simulated log at [`RATE_HZ`], truth columns included.
    pub ride: SimulatedRide,
    /// Its fixes ([`fixes_of`]).
    pub fixes: Ride,
    /// The preset the bench gives the draw's machine class.
    pub params: Params,
}

impl Ridden {
    /// Ride `d`.
    pub fn of(d: &Draw) -> Res<Ridden> {
        let params = preset(vehicle_preset(d.machine.class)).ok_or("no preset")?;
        let ride = d.simulate(RATE_HZ, &mut |_| ())?;
        let fixes = fixes_of(&ride, d.family)?;
        Ok(Ridden {
            ride,
            fixes,
            params,
        })
    }

    /// The simulated log's column `n`.
    pub fn col(&self, n: &str) -> Res<&[f64]> {
        Ok(self
            .ride
            .column(n)
            .ok_or_else(|| format!("no column {n}"))?)
    }

    /// The log times of an estimate's rows (its `t` counts from the fixes'
    /// time origin).
    pub fn stamps(&self, est_t: &[f64]) -> Vec<f64> {
        est_t.iter().map(|x| x + self.fixes.time_origin).collect()
    }
}

/// Column `c` of a log with times `t`, at each stamp of `ts` plus `dt`.
pub fn at(t: &[f64], c: &[f64], ts: &[f64], dt: f64) -> Vec<f64> {
    ts.iter().map(|&x| interp_clamped(t, c, x + dt)).collect()
}

/// RMSE of `e` against `r` (radians) over the shorter of the two, deg.
pub fn rmse_deg(e: &[f64], r: &[f64]) -> f64 {
    let n = e.len().min(r.len()).max(1);
    (e.iter().zip(r).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / n as f64)
        .sqrt()
        .to_degrees()
}

/// The shift `d` in -0.5..=1.5 s (steps of 0.05 s) with the smallest
/// `rmse(d)`: `(that RMSE, d)`, the first on a tie.
pub fn best_shift(rmse: impl Fn(f64) -> f64) -> (f64, f64) {
    let mut best = (f64::INFINITY, 0.0);
    for j in -10..=30 {
        let d = 0.05 * f64::from(j);
        let r = rmse(d);
        if r < best.0 {
            best = (r, d);
        }
    }
    best
}

/// The bicycle families, the examples' default.
pub fn bicycle_families() -> Vec<String> {
    FAMILIES
        .iter()
        .filter(|f| f.name.starts_with("bicycle-"))
        .map(|f| f.name.to_string())
        .collect()
}

/// `f` over `jobs` on two threads (the machine has two cores), taking
/// every other job so that both get each family; results in job order.
pub fn par_map<T: Sync, R: Send>(jobs: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let f = &f;
    let mut all: Vec<(usize, R)> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..2)
            .map(|w| {
                sc.spawn(move || {
                    (w..jobs.len())
                        .step_by(2)
                        .map(|i| (i, f(&jobs[i])))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        hs.into_iter()
            .flat_map(|h| h.join().expect("worker thread"))
            .collect()
    });
    all.sort_by_key(|x| x.0);
    all.into_iter().map(|x| x.1).collect()
}

/// The receiver class of a draw: its grade's name and `dop` (Doppler
/// course and speed logged) or `pos` (positions only).
pub fn class(d: &Draw) -> String {
    let dop = if d.config.sensors.gnss.doppler {
        "dop"
    } else {
        "pos"
    };
    format!("{} {dop}", d.gnss.name())
}

/// The groups a draw counts in: its family, its family and class, and
/// `all` of its class.
pub fn groups(d: &Draw) -> [String; 3] {
    let c = class(d);
    [
        d.family.to_string(),
        format!("{} {c}", d.family),
        format!("all {c}"),
    ]
}

/// Every group of `draws`, each once, sorted.
pub fn group_names<'a>(draws: impl IntoIterator<Item = &'a Draw>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for d in draws {
        for g in groups(d) {
            if !out.contains(&g) {
                out.push(g);
            }
        }
    }
    out.sort();
    out
}

/// The median (`q` = 0.5; the mean of the middle two for an even count)
/// or the nearest-rank `q` quantile of the finite values of `x`; NaN for
/// none.
pub fn stat(mut x: Vec<f64>, q: f64) -> f64 {
    x.retain(|v| v.is_finite());
    if x.is_empty() {
        return f64::NAN;
    }
    x.sort_by(f64::total_cmp);
    if q == 0.5 {
        let n = x.len();
        return if n % 2 == 1 {
            x[n / 2]
        } else {
            0.5 * (x[n / 2 - 1] + x[n / 2])
        };
    }
    x[((q * x.len() as f64).ceil() as usize).clamp(1, x.len()) - 1]
}

/// The pipeline's mesh for a segment at these speeds: a copy of
/// `ocp::segments::segment_mesh` (crate-private) with the pipeline's
/// default mesh, kept in step through [`MESH_REFERENCE_SPEED`].
#[allow(dead_code)] // not used by gps_population
pub fn mesh_for(speeds: &[f64]) -> f64 {
    let mut v: Vec<f64> = speeds.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let med = v.get(v.len() / 2).copied().unwrap_or(0.0);
    GpsOptions::default().mesh * (med / MESH_REFERENCE_SPEED).max(1.0)
}

/// `s` made non-decreasing and strictly increasing by a hair, for
/// interpolation.
#[allow(dead_code)] // not used by gps_population
pub fn monotone(s: &[f64]) -> Vec<f64> {
    let mut out = s.to_vec();
    for i in 1..out.len() {
        out[i] = out[i].max(out[i - 1] + 1e-6);
    }
    out
}
