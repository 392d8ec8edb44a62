//! What the GPS pipeline did with a ride: its segments, the tracker's
//! windows, the stretches that fell back to the steady estimate and why,
//! and the share of the moving distance the tracker covered.
//!
//! A ride is never thrown away for one stretch the tracker cannot ride
//! ([`super::segments`], [`super::window`]); this is how the user learns
//! which stretches those were.

use serde::Serialize;

use super::pipeline::{Estimate, SOURCE_OCP, SOURCE_STANDING};
use super::segments::{Segment, SegmentEnd};

/// A stretch of a segment the tracker could not solve: it holds the
/// steady estimate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FallbackReport {
    /// Arc length where it starts, m.
    pub s_start: f64,
    /// Arc length where it ends, m.
    pub s_end: f64,
    /// What the solver said.
    pub reason: String,
}

/// One moving segment and what the tracker made of it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentReport {
    /// Time of its first fix, s from the ride's first fix.
    pub t_start: f64,
    /// Time of its last fix, s.
    pub t_end: f64,
    /// Arc length of its first fix, m.
    pub s_start: f64,
    /// Arc length of its last fix, m.
    pub s_end: f64,
    /// Its fixes.
    pub fixes: usize,
    /// Why it ended.
    pub end: SegmentEnd,
    /// Windows the tracker solved it in (0 for the steady method or a
    /// skipped segment).
    pub windows: usize,
    /// Whether every window the tracker solved converged.
    pub converged: bool,
    /// Why the tracker did not run on it, if it did not.
    pub skipped: Option<String>,
    /// The stretches that fell back to the steady estimate.
    pub fallbacks: Vec<FallbackReport>,
}

impl SegmentReport {
    /// The report of `seg` before any solve, from the fixes of `est`.
    pub fn new(seg: &Segment, est: &Estimate) -> SegmentReport {
        SegmentReport {
            t_start: est.t[seg.first],
            t_end: est.t[seg.last],
            s_start: est.s[seg.first],
            s_end: est.s[seg.last],
            fixes: seg.fixes(),
            end: seg.end,
            windows: 0,
            converged: true,
            skipped: None,
            fallbacks: Vec::new(),
        }
    }
}

/// The whole ride's account ([module docs](self)).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Fixes in the ride.
    pub fixes: usize,
    /// Fixes at or above the vehicle's `min_speed` inside a segment.
    pub moving_fixes: usize,
    /// Moving fixes whose roll the tracker gave.
    pub ocp_fixes: usize,
    /// Fixes standing or too slow (roll 0).
    pub standing_fixes: usize,
    /// Distance covered by the moving segments, m.
    pub moving_distance: f64,
    /// Of it, the distance between consecutive fixes that both have the
    /// tracker's roll, m.
    pub ocp_distance: f64,
    /// `ocp_distance / moving_distance` (0 when the OCP gave no fix: the
    /// steady method, or no segment long enough; 1 when it did on a ride
    /// whose segments cover no distance).
    pub ocp_coverage: f64,
    /// Windows solved, over all segments.
    pub windows: usize,
    /// Fallback stretches, over all segments.
    pub fallbacks: usize,
    /// Moving segments too short for the tracker.
    pub skipped_segments: usize,
    /// Every moving segment.
    pub segments: Vec<SegmentReport>,
}

impl Summary {
    /// The account of `est` (whose `source` is final), split into
    /// `segments`, with the tracker's `reports` of them (empty for the
    /// steady method: each segment then gets a plain report).
    pub fn new(est: &Estimate, segments: &[Segment], reports: Vec<SegmentReport>) -> Summary {
        let reports = if reports.is_empty() {
            segments
                .iter()
                .map(|g| SegmentReport::new(g, est))
                .collect()
        } else {
            reports
        };
        let moving_distance: f64 = segments
            .iter()
            .map(|g| est.s[g.last] - est.s[g.first])
            .sum();
        let ocp_distance: f64 = segments
            .iter()
            .flat_map(|g| g.first..g.last)
            .filter(|&i| est.source[i] == SOURCE_OCP && est.source[i + 1] == SOURCE_OCP)
            .map(|i| est.s[i + 1] - est.s[i])
            .sum();
        let ocp_fixes = est.source.iter().filter(|&&x| x == SOURCE_OCP).count();
        let ocp_coverage = if ocp_fixes == 0 {
            0.0
        } else if moving_distance > 0.0 {
            ocp_distance / moving_distance
        } else {
            1.0
        };
        Summary {
            fixes: est.t.len(),
            moving_fixes: segments.iter().map(Segment::fixes).sum(),
            ocp_fixes,
            standing_fixes: est.source.iter().filter(|&&x| x == SOURCE_STANDING).count(),
            moving_distance,
            ocp_distance,
            ocp_coverage,
            windows: reports.iter().map(|r| r.windows).sum(),
            fallbacks: reports.iter().map(|r| r.fallbacks.len()).sum(),
            skipped_segments: reports.iter().filter(|r| r.skipped.is_some()).count(),
            segments: reports,
        }
    }

    /// One line for the user: segments, windows, coverage.
    pub fn line(&self) -> String {
        format!(
            "{} moving segments, {} windows, {} fallbacks, {} segments too short; OCP covered {:.1} % of {:.1} km moving ({} of {} moving fixes); {} fixes standing",
            self.segments.len(),
            self.windows,
            self.fallbacks,
            self.skipped_segments,
            100.0 * self.ocp_coverage,
            self.moving_distance.max(0.0) / 1000.0,
            self.ocp_fixes,
            self.moving_fixes,
            self.standing_fixes
        )
    }

    /// A warning naming the fallbacks, when there were any.
    pub fn warning(&self) -> Option<String> {
        if self.fallbacks == 0 {
            return None;
        }
        let list: Vec<String> = self
            .segments
            .iter()
            .flat_map(|g| &g.fallbacks)
            .take(5)
            .map(|f| format!("{:.0}-{:.0} m ({})", f.s_start, f.s_end, f.reason))
            .collect();
        Some(format!(
            "{} stretch{} took the steady estimate (source = 1) where the OCP could not solve or left the GPS speed: {}{}",
            self.fallbacks,
            if self.fallbacks == 1 { "" } else { "es" },
            list.join(", "),
            if self.fallbacks > 5 { ", ..." } else { "" }
        ))
    }
}
