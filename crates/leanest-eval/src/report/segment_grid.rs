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

use std::collections::HashMap;

/// Segments of a polyline by grid cell.
pub(super) struct SegmentGrid {
    cell: f64,
    cells: HashMap<(i64, i64), Vec<usize>>,
}

impl SegmentGrid {
    /// The grid of the segments of `p` (finite points), cells `cell` m wide.
    pub(super) fn new(p: &[[f64; 2]], cell: f64) -> SegmentGrid {
        let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        for (j, w) in p.windows(2).enumerate() {
            let ix = Self::span(w[0][0].min(w[1][0]), w[0][0].max(w[1][0]), cell);
            let iy = Self::span(w[0][1].min(w[1][1]), w[0][1].max(w[1][1]), cell);
            for x in ix.0..=ix.1 {
                for y in iy.0..=iy.1 {
                    cells.entry((x, y)).or_default().push(j);
                }
            }
        }
        SegmentGrid { cell, cells }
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
        let mut out = Vec::new();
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
