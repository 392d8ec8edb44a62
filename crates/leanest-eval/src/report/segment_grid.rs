//! A uniform grid over a polyline's segments, so that the segments within
//! a radius of a point are found without looking at the others.
//!
//! Segment `j` (`P_j P_{j+1}`) is listed in every cell its bounding box
//! touches. A point of the segment within `r` of `q` lies in a cell that
//! meets the square `q ± r`, and that cell is in the segment's box, so
//! [`SegmentGrid::near`] returns every segment within `r` of `q` (and some
//! farther ones). With the cell about the radius asked, a query reads a
//! few cells whatever the polyline's length: `O(1)` per query on a road,
//! against `O(M)` for a scan of all `M` segments.
//!
//! A segment whose box spans more than [`MAX_SPAN_CELLS`] cells on an axis
//! (a glitch fix at 0 N 0 E makes one thousands of km long) is not listed
//! in cells but kept aside and returned by every query: listing it would
//! take (length / cell)^2 cells, and returning it always keeps the answer a
//! superset.

use std::collections::HashMap;

/// Widest box, in cells per axis, that a segment is listed in cell by cell.
const MAX_SPAN_CELLS: i64 = 16;

/// Segments of a polyline by grid cell.
pub(super) struct SegmentGrid {
    cell: f64,
    cells: HashMap<(i64, i64), Vec<usize>>,
    /// Segments too long to list by cell: in every answer.
    long: Vec<usize>,
}

impl SegmentGrid {
    /// The grid of the segments of `p` (finite points), cells `cell` m wide.
    pub(super) fn new(p: &[[f64; 2]], cell: f64) -> SegmentGrid {
        let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        let mut long = Vec::new();
        for (j, w) in p.windows(2).enumerate() {
            let ix = Self::span(w[0][0].min(w[1][0]), w[0][0].max(w[1][0]), cell);
            let iy = Self::span(w[0][1].min(w[1][1]), w[0][1].max(w[1][1]), cell);
            // Saturating: a far glitch's index is near i64::MAX.
            if ix.1.saturating_sub(ix.0) > MAX_SPAN_CELLS
                || iy.1.saturating_sub(iy.0) > MAX_SPAN_CELLS
            {
                long.push(j);
                continue;
            }
            for x in ix.0..=ix.1 {
                for y in iy.0..=iy.1 {
                    cells.entry((x, y)).or_default().push(j);
                }
            }
        }
        SegmentGrid { cell, cells, long }
    }

    /// Cell indices covering `[lo, hi]` on one axis.
    fn span(lo: f64, hi: f64, cell: f64) -> (i64, i64) {
        ((lo / cell).floor() as i64, (hi / cell).floor() as i64)
    }

    /// The segments listed in the cells that meet the square `q ± r`, in
    /// increasing order: every segment within `r` of `q` among them.
    pub(super) fn near(&self, q: [f64; 2], r: f64) -> Vec<usize> {
        let ix = Self::span(q[0] - r, q[0] + r, self.cell);
        let iy = Self::span(q[1] - r, q[1] + r, self.cell);
        let mut out = self.long.clone();
        for x in ix.0..=ix.1 {
            for y in iy.0..=iy.1 {
                if let Some(js) = self.cells.get(&(x, y)) {
                    out.extend_from_slice(js);
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_glitch_fix_far_away_is_kept_aside_not_listed_by_cell() {
        // A road with one fix at 0 N 0 E, 5000 km away on the plane: its
        // two segments would cover (5e6 / 50)^2 cells.
        let mut p: Vec<[f64; 2]> = (0..20).map(|i| [10.0 * i as f64, 0.0]).collect();
        p[10] = [-5.0e6, -5.0e6];
        let g = SegmentGrid::new(&p, 50.0);
        assert_eq!(g.long, vec![9, 10]);
        assert!(g.cells.len() < 20, "{} cells", g.cells.len());
        let near = g.near([15.0, 0.0], 50.0);
        assert!(near.contains(&1) && near.contains(&9) && near.contains(&10));
        // Far past f64's useful range: the index saturates, no endless loop.
        p[10] = [1e300, 1e300];
        let g = SegmentGrid::new(&p, 50.0);
        assert_eq!(g.long, vec![9, 10]);
    }

    #[test]
    fn every_segment_within_the_radius_is_found() {
        // A zigzag of 60 m segments, queried on a lattice: the grid's
        // answer holds every segment a full scan finds within 30 m.
        let p: Vec<[f64; 2]> = (0..40)
            .map(|i| [37.0 * i as f64, if i % 2 == 0 { 0.0 } else { 48.0 }])
            .collect();
        let g = SegmentGrid::new(&p, 50.0);
        let dist = |q: [f64; 2], a: [f64; 2], b: [f64; 2]| {
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let u =
                (((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            (q[0] - a[0] - u * dx).hypot(q[1] - a[1] - u * dy)
        };
        for i in -10..160 {
            for k in -10..12 {
                let q = [10.0 * i as f64 + 0.3, 10.0 * k as f64 - 0.7];
                let found = g.near(q, 30.0);
                for j in 0..p.len() - 1 {
                    if dist(q, p[j], p[j + 1]) <= 30.0 {
                        assert!(found.contains(&j), "{q:?}: segment {j}");
                    }
                }
            }
        }
    }
}
