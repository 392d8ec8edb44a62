//! Alignment by position: another ride on the same road (another rider,
//! another session, another clock) read at the places input 1 was.
//!
//! **Distance coordinate.** Input 1's fixes, on a local plane (east,
//! north: lat/lon on the tangent plane at its first fix, else
//! `pos_e_ref`/`pos_n_ref`), make a polyline `P_0 .. P_{M-1}` with the
//! cumulative chord length `S_j`; a row of input 1 between fixes takes `s`
//! linearly in time between them.
//!
//! **Projection.** Each fix `q` of input k goes to the nearest point of a
//! segment `P_j P_{j+1}`: `u = clamp((q - P_j)·(P_{j+1} - P_j) / |P_{j+1} -
//! P_j|², 0, 1)`, `s = S_j + u |P_{j+1} - P_j|`, residual `|q - P_j - u
//! (P_{j+1} - P_j)|`. The first fix is placed on the *earliest* pass of
//! input 1 within [`GATE_M`]; after that only segments from the previous
//! match forward to `s_prev + W` are searched, `W = WINDOW_M + 2 |q -
//! q_prev|` (twice the straight line since the last match bounds the road
//! travelled on any but a hairpin-dense road), and `s` never decreases. So a
//! figure-eight's crossing, whose other branch is a half loop away, is
//! never within reach, and a circuit's lap n of input k meets lap n of
//! input 1. Past input 1's end on a closed track (end within [`GATE_M`] of
//! start) the search wraps to the start: input k's later passes are
//! matched (for the residual) but not drawn: only its first pass over input
//! 1's track is compared.
//!
//! **Values.** Input k's channels are interpolated linearly in `s` onto
//! input 1's rows, only between two consecutive rows of input k both on the
//! first pass and less than `MAX_GAP_S` (5 s) apart: elsewhere NaN, a gap.

use super::segment_grid::SegmentGrid;
use leanest_core::geodesy::{Geodetic, LocalNed};
use leanest_io::log::Log;

/// Largest distance of a fix from input 1's track to match it, and the
/// largest median residual of a ride on the same road, m: a road's width
/// plus the GPS error of both rides. Chosen, not tuned.
pub const GATE_M: f64 = 30.0;

/// Forward reach of the search beyond what the rider could travel, m.
/// Chosen: above GPS scatter along the road, far below a lap or loop.
const WINDOW_M: f64 = 50.0;

/// Longest time between two rows of input k to interpolate across, s
/// (above the 1 s of the sparsest GNSS we read).
const MAX_GAP_S: f64 = 5.0;

/// Input k on input 1's rows, by distance.
#[derive(Debug, Clone)]
pub struct DistanceMap {
    /// For each row of input 1: the row `j` of input k and the fraction
    /// `f` towards row `j + 1` at the same distance, or `None` (a gap).
    pub at: Vec<Option<(usize, f64)>>,
    /// Median distance of input k's fixes from input 1's track, m.
    pub median_residual: f64,
    /// Which positions were used ("lat/lon" or "pos_e_ref/pos_n_ref").
    pub positions: &'static str,
    /// Whether input 1's track is closed (a circuit).
    pub closed: bool,
    /// Passes of input k over input 1's track seen (1 without wrapping).
    pub passes: usize,
}

/// Each row of `a` and `b` on one plane, NaN without a fix; and the
/// columns used.
fn planes(a: &Log, b: &Log) -> Option<(Plane, Plane, &'static str)> {
    let cols = |l: &Log, x: &str, y: &str| Some((l.column(x)?.to_vec(), l.column(y)?.to_vec()));
    if let (Some((la, oa)), Some((lb, ob))) = (cols(a, "lat", "lon"), cols(b, "lat", "lon")) {
        let i = (0..la.len()).find(|&i| la[i].is_finite() && oa[i].is_finite());
        if let Some(i) = i {
            let ned = LocalNed::new(Geodetic {
                lat_deg: la[i],
                lon_deg: oa[i],
                alt: 0.0,
            });
            let on = |lat: &[f64], lon: &[f64]| -> Plane {
                lat.iter()
                    .zip(lon)
                    .map(|(&la, &lo)| {
                        if la.is_finite() && lo.is_finite() {
                            let p = ned.to_ned(Geodetic {
                                lat_deg: la,
                                lon_deg: lo,
                                alt: 0.0,
                            });
                            [p.e, p.n]
                        } else {
                            [f64::NAN; 2]
                        }
                    })
                    .collect()
            };
            return Some((on(&la, &oa), on(&lb, &ob), "lat/lon"));
        }
    }
    let (ea, na) = cols(a, "pos_e_ref", "pos_n_ref")?;
    let (eb, nb) = cols(b, "pos_e_ref", "pos_n_ref")?;
    let zip = |e: Vec<f64>, n: Vec<f64>| e.into_iter().zip(n).map(|(e, n)| [e, n]).collect();
    Some((zip(ea, na), zip(eb, nb), "pos_e_ref/pos_n_ref"))
}

/// Cell of the grid that finds the segments within [`GATE_M`] of a fix:
/// about the search radius, so that a query reads at most 3 x 3 cells.
const ACQUIRE_CELL_M: f64 = WINDOW_M;

/// Positions on a local plane, m (east, north).
type Plane = Vec<[f64; 2]>;

fn finite(p: &[f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// Nearest point of segment `a b` to `q`: (residual, distance from `a`,
/// the unclamped `u`).
fn project(q: [f64; 2], a: [f64; 2], b: [f64; 2]) -> (f64, f64, f64) {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let raw = if l2 > 0.0 {
        ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / l2
    } else {
        0.0
    };
    let u = raw.clamp(0.0, 1.0);
    let (px, py) = (a[0] + u * dx, a[1] + u * dy);
    ((q[0] - px).hypot(q[1] - py), u * l2.sqrt(), raw)
}

/// Along-track overshoot beyond which a fix is before input 1's start or
/// past its end (its foot is the end point, not on the track), m.
const END_SLACK_M: f64 = 0.01;

/// Input 1's polyline: its fix vertices and cumulative lengths.
struct Track {
    p: Vec<[f64; 2]>,
    s: Vec<f64>,
}

impl Track {
    fn new(plane: &Plane) -> Track {
        let p: Vec<[f64; 2]> = plane.iter().copied().filter(finite).collect();
        let mut s = Vec::with_capacity(p.len());
        let mut acc = 0.0;
        for (i, q) in p.iter().enumerate() {
            if i > 0 {
                acc += (q[0] - p[i - 1][0]).hypot(q[1] - p[i - 1][1]);
            }
            s.push(acc);
        }
        Track { p, s }
    }
    fn segments(&self) -> usize {
        self.p.len().saturating_sub(1)
    }
    /// Residual and `s` of `q` on segment `j`.
    fn on(&self, q: [f64; 2], j: usize) -> (f64, f64) {
        #[cfg(test)]
        EVALUATIONS.with(|c| c.set(c.get() + 1));
        let (d, along, _) = project(q, self.p[j], self.p[j + 1]);
        (d, self.s[j] + along)
    }
    /// Whether `q`'s nearest point on segment `j` is an end of the track
    /// that `q` lies before or beyond.
    fn outside(&self, q: [f64; 2], j: usize) -> bool {
        let (_, _, raw) = project(q, self.p[j], self.p[j + 1]);
        let l = self.s[j + 1] - self.s[j];
        (j == 0 && raw * l < -END_SLACK_M)
            || (j + 1 == self.segments() && (raw - 1.0) * l > END_SLACK_M)
    }
    fn length(&self) -> f64 {
        self.s.last().copied().unwrap_or(0.0)
    }
}

#[cfg(test)]
thread_local! {
    /// Distances of a fix to a segment measured on this thread (tests).
    static EVALUATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Where a fix matched: segment, `s`, residual.
#[derive(Clone, Copy)]
struct Hit {
    seg: usize,
    s: f64,
    d: f64,
}

/// The earliest pass of `track` within [`GATE_M`] of `q` (the best
/// segment of the first run of consecutive segments within it), or `None`.
///
/// Only the segments `grid` lists near `q` are measured: every segment
/// within [`GATE_M`] is among them, and the others are farther, so the
/// run and its best segment are those of a scan of all segments in order.
/// A fix on another road thus costs a few cells, not the whole track: the
/// refusal of a ride on another road is `O(N + M)`, not `O(N M)`.
fn acquire(track: &Track, grid: &SegmentGrid, q: [f64; 2]) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    let mut prev_j = None;
    for j in grid.near(q, GATE_M) {
        let (d, s) = track.on(q, j);
        if d > GATE_M {
            if best.is_some() {
                break;
            }
            continue;
        }
        // A segment left out of the list between two is beyond the gate.
        if best.is_some() && prev_j.is_some_and(|p: usize| p + 1 != j) {
            break;
        }
        if best.is_none_or(|b| d < b.d) {
            best = Some(Hit { seg: j, s, d });
        }
        prev_j = Some(j);
    }
    best
}

/// Map input `b`'s rows onto input `a`'s by distance along `a`'s track.
/// Errors say why (no positions, not the same road), naming both logs.
pub fn distance_map(a: &Log, b: &Log) -> Result<DistanceMap, String> {
    let names = format!("{} and {}", a.source(), b.source());
    let (pa, pb, positions) = planes(a, b).ok_or_else(|| {
        format!("{names}: aligning by distance needs positions in both (lat/lon, or pos_e_ref/pos_n_ref)")
    })?;
    let track = Track::new(&pa);
    if track.segments() == 0 || track.length() <= 0.0 {
        return Err(format!(
            "{}: fewer than two distinct fixes, no track to align on",
            a.source()
        ));
    }
    let closed = {
        let (f, l) = (track.p[0], track.p[track.p.len() - 1]);
        (f[0] - l[0]).hypot(f[1] - l[1]) <= GATE_M && track.length() > 4.0 * GATE_M
    };
    let grid = SegmentGrid::new(&track.p, ACQUIRE_CELL_M);
    // s of each row of b on its first pass (NaN elsewhere), and residuals.
    let mut sb = vec![f64::NAN; pb.len()];
    let mut residuals = Vec::new();
    let mut last: Option<(Hit, [f64; 2])> = None;
    let mut pass = 0usize;
    for (r, q) in pb.iter().enumerate().filter(|(_, q)| finite(q)) {
        let q = *q;
        let Some((prev, q_prev)) = last else {
            match acquire(&track, &grid, q) {
                Some(h) => {
                    residuals.push(h.d);
                    if !track.outside(q, h.seg) {
                        sb[r] = h.s;
                    }
                    last = Some((h, q));
                }
                // Over the gate: counted as such (its exact distance only
                // changes a median that is over the gate anyway).
                None => residuals.push(f64::INFINITY),
            }
            continue;
        };
        let reach = prev.s + WINDOW_M + 2.0 * (q[0] - q_prev[0]).hypot(q[1] - q_prev[1]);
        let mut best: Option<(Hit, bool)> = None;
        let mut consider = |j: usize, wrapped: bool| {
            let (d, s) = track.on(q, j);
            let s = if wrapped { s } else { s.max(prev.s) };
            if best.is_none_or(|(b, _)| d < b.d) {
                best = Some((Hit { seg: j, s, d }, wrapped));
            }
        };
        let mut j = prev.seg;
        while j < track.segments() && track.s[j] <= reach {
            consider(j, false);
            j += 1;
        }
        if closed && reach > track.length() {
            let mut j = 0;
            while j < track.segments() && track.s[j] <= reach - track.length() {
                consider(j, true);
                j += 1;
            }
        }
        let Some((hit, wrapped)) = best else { continue };
        // Past the end of an open track: beyond input 1, not a residual.
        if !closed && hit.seg + 1 == track.segments() && hit.s >= track.length() && hit.d > GATE_M {
            continue;
        }
        residuals.push(hit.d);
        if hit.d <= GATE_M {
            if wrapped {
                pass += 1;
            }
            if pass == 0 && !track.outside(q, hit.seg) {
                sb[r] = hit.s;
            }
            last = Some((hit, q));
        }
    }
    if residuals.is_empty() {
        return Err(format!(
            "{names}: no fix of {} near the track of {}",
            b.source(),
            a.source()
        ));
    }
    residuals.sort_by(f64::total_cmp);
    let median = residuals[residuals.len() / 2];
    if median > GATE_M {
        let over = residuals.iter().filter(|&&d| d > GATE_M).count();
        let how_far = if median.is_finite() {
            format!("a median {median:.0} m")
        } else {
            format!(
                "a median over {GATE_M:.0} m ({:.0} % of them over it)",
                100.0 * over as f64 / residuals.len() as f64
            )
        };
        return Err(format!(
            "{names} are not on the same road: the fixes of {} lie {how_far} from the track of {} (at most {GATE_M:.0} m to align by distance)",
            b.source(),
            a.source()
        ));
    }
    let tb = b.time_axis();
    fill_between_fixes(&mut sb, tb, &pb);
    let sa = {
        let mut s = vec![f64::NAN; pa.len()];
        let mut k = 0;
        for (i, q) in pa.iter().enumerate() {
            if finite(q) {
                s[i] = track.s[k];
                k += 1;
            }
        }
        fill_between_fixes(&mut s, a.time_axis(), &pa);
        s
    };
    Ok(DistanceMap {
        at: lookup(&sa, &sb, tb),
        median_residual: median,
        positions,
        closed,
        passes: pass + 1,
    })
}

/// Rows without a fix between two fixes with an `s`, less than
/// [`MAX_GAP_S`] apart, take `s` linearly in time.
fn fill_between_fixes(s: &mut [f64], t: &[f64], p: &Plane) {
    let mut prev: Option<usize> = None;
    for i in 0..s.len() {
        if !finite(&p[i]) {
            continue;
        }
        if let Some(k) = prev {
            if s[k].is_finite() && s[i].is_finite() && t[i] - t[k] <= MAX_GAP_S {
                for m in k + 1..i {
                    s[m] = s[k] + (s[i] - s[k]) * (t[m] - t[k]) / (t[i] - t[k]);
                }
            }
        }
        prev = Some(i);
    }
}

/// For each `sa` (non-decreasing where finite), the rows `j, j + 1` of
/// `sb` (non-decreasing where finite) around it and the fraction between.
fn lookup(sa: &[f64], sb: &[f64], tb: &[f64]) -> Vec<Option<(usize, f64)>> {
    let mut out = vec![None; sa.len()];
    let mut j = 0;
    for (i, &s) in sa.iter().enumerate() {
        if !s.is_finite() {
            continue;
        }
        while j + 1 < sb.len() && (sb[j + 1].is_nan() || sb[j + 1] < s) {
            j += 1;
        }
        if j + 1 >= sb.len() {
            break;
        }
        let (s0, s1) = (sb[j], sb[j + 1]);
        if s0.is_finite() && s0 <= s && tb[j + 1] - tb[j] <= MAX_GAP_S {
            let f = if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
            out[i] = Some((j, f));
        }
    }
    out
}

/// Column `c` of input k at the rows `at` of a [`DistanceMap`].
pub fn read(c: &[f64], at: &[Option<(usize, f64)>]) -> Vec<f64> {
    at.iter()
        .map(|x| match *x {
            Some((j, f)) if j + 1 < c.len() => c[j] + f * (c[j + 1] - c[j]),
            Some((j, _)) => c[j],
            None => f64::NAN,
        })
        .collect()
}

#[cfg(test)]
mod tests;
