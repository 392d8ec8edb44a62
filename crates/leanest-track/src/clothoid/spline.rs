//! A clothoid spline: clothoid segments end to end, evaluated by arc length.

use super::curve::Clothoid;
use super::smooth::SmoothConfig;
use super::ClothoidError;

/// How [`ClothoidSpline::fit`] turns the points into a spline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FitMethod {
    /// Bertolazzi & Frego's interpolation: a G1 clothoid between each pair of
    /// consecutive points, headings from the circle through each point and
    /// its two neighbours. Passes through every point (after merging points
    /// closer than `min_spacing` m), so GPS noise goes straight into the curvature.
    Interpolate {
        /// Points closer than this to the last kept one are merged into it, m.
        min_spacing: f64,
    },
    /// Least-squares clothoid spline with a curvature-rate penalty (see
    /// [`SmoothConfig`]): curvature piecewise linear in arc length.
    Smooth(SmoothConfig),
}

impl FitMethod {
    /// Interpolation with the default 1 m minimum spacing.
    pub fn interpolate() -> Self {
        FitMethod::Interpolate { min_spacing: 1.0 }
    }
    /// The smoothing fit with [`SmoothConfig::default`].
    pub fn smooth() -> Self {
        FitMethod::Smooth(SmoothConfig::default())
    }
}

impl Default for FitMethod {
    /// The smoothing fit: interpolating noisy fixes differentiates their
    /// noise twice into the curvature, while the fit trades the fixes
    /// against a curvature-rate penalty (docs/methods.md section 2.2;
    /// `tests/clothoid_sim.rs` compares the two).
    fn default() -> Self {
        FitMethod::smooth()
    }
}

/// Where a smoothing fit's curvature-rate penalty `λ` came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum LambdaSource {
    /// The configured `lambda` (interpolation: not applicable, also this).
    Config,
    /// Chosen by generalised cross-validation ([`super::gcv`]).
    CrossValidation,
    /// Cross-validation was asked for but its criterion was degenerate
    /// (no finite minimum, flat, or a minimum at the least smoothing,
    /// which correlated fix errors produce): the configured `lambda` kept,
    /// and the curve fitted at its plain (unshortened) length.
    PriorKept,
}

/// Clothoid segments joined end to end, parametrised by the total arc length
/// `s ∈ [0, length()]`; queries outside are clamped to the ends.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClothoidSpline {
    segments: Vec<Clothoid>,
    /// Arc length at the start of each segment, plus the total at the end.
    starts: Vec<f64>,
    /// Arc length of each input point's place on the spline.
    fix_s: Vec<f64>,
    /// Signed lateral offset of each input point from the spline, m (right positive).
    offsets: Vec<f64>,
    /// Largest position jump between consecutive segments, m (0 for interpolation).
    max_gap: f64,
    /// Iterations the smoothing fit took (0 for interpolation).
    iterations: usize,
    /// Whether the smoothing fit met its stopping test (true for interpolation).
    converged: bool,
    /// The smoothing fit's `λ`, m³ (0 for interpolation).
    lambda: f64,
    /// Where `lambda` came from.
    lambda_source: LambdaSource,
}

impl ClothoidSpline {
    /// Fit a spline through `points` (`[north, east]`, m, in travel order).
    pub fn fit(points: &[[f64; 2]], method: FitMethod) -> Result<ClothoidSpline, ClothoidError> {
        if points
            .iter()
            .any(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(ClothoidError::NonFinite);
        }
        match method {
            FitMethod::Interpolate { min_spacing } => {
                super::interpolate::interpolate(points, min_spacing)
            }
            FitMethod::Smooth(cfg) => super::smooth::smooth(points, &cfg),
        }
    }

    /// Assemble from segments (`fix_s`, `offsets` per input point).
    pub(crate) fn from_parts(
        segments: Vec<Clothoid>,
        fix_s: Vec<f64>,
        offsets: Vec<f64>,
        max_gap: f64,
        iterations: usize,
    ) -> Self {
        let mut starts = Vec::with_capacity(segments.len() + 1);
        let mut s = 0.0;
        for c in &segments {
            starts.push(s);
            s += c.length;
        }
        starts.push(s);
        ClothoidSpline {
            segments,
            starts,
            fix_s,
            offsets,
            max_gap,
            iterations,
            converged: true,
            lambda: 0.0,
            lambda_source: LambdaSource::Config,
        }
    }

    /// Record the smoothing fit's `λ` and where it came from.
    pub(crate) fn with_lambda(mut self, lambda: f64, source: LambdaSource) -> Self {
        self.lambda = lambda;
        self.lambda_source = source;
        self
    }

    /// The smoothing fit's curvature-rate penalty `λ`, m³ (0 for
    /// interpolation).
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// Where [`Self::lambda`] came from.
    pub fn lambda_source(&self) -> LambdaSource {
        self.lambda_source
    }

    /// Set the convergence flag.
    pub(crate) fn with_convergence(mut self, converged: bool) -> Self {
        self.converged = converged;
        self
    }

    /// Whether the smoothing fit met its stopping test (step and
    /// re-projection moves below [`SmoothConfig::tolerance`]) before its
    /// iteration cap; a `false` fit is the best iterate and must be flagged.
    pub fn converged(&self) -> bool {
        self.converged
    }

    /// Total arc length, m.
    pub fn length(&self) -> f64 {
        self.starts.last().copied().unwrap_or(0.0)
    }
    /// The segments, in order.
    pub fn segments(&self) -> &[Clothoid] {
        &self.segments
    }
    /// Arc length of each input point's place on the spline (its projection
    /// for the smoothing fit, its knot for the interpolation), m, one per input point.
    pub fn fix_s(&self) -> &[f64] {
        &self.fix_s
    }
    /// Signed lateral offset of each input point from the spline, m
    /// (positive right of the direction of travel), one per input point.
    pub fn fix_offsets(&self) -> &[f64] {
        &self.offsets
    }
    /// Root mean square of [`Self::fix_offsets`], m.
    pub fn residual_rms(&self) -> f64 {
        let n = self.offsets.len().max(1) as f64;
        (self.offsets.iter().map(|o| o * o).sum::<f64>() / n).sqrt()
    }
    /// Largest position mismatch between one segment's end and the next
    /// one's start, m (the smoothing fit enforces continuity by a stiff penalty).
    pub fn max_gap(&self) -> f64 {
        self.max_gap
    }
    /// Gauss–Newton iterations of the smoothing fit (0 for interpolation).
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Segment index and local arc length of `s` (clamped to the spline).
    fn locate(&self, s: f64) -> (usize, f64) {
        let n = self.segments.len();
        if n == 0 {
            return (0, 0.0);
        }
        let s = if s.is_nan() {
            0.0
        } else {
            s.clamp(0.0, self.length())
        };
        // Last segment whose start is <= s.
        let i = self.starts[..n]
            .partition_point(|&a| a <= s)
            .saturating_sub(1);
        (i, (s - self.starts[i]).min(self.segments[i].length))
    }
    /// Curvature at arc length `s`, 1/m (positive turning right).
    pub fn curvature(&self, s: f64) -> f64 {
        let (i, u) = self.locate(s);
        self.segments.get(i).map_or(0.0, |c| c.curvature(u))
    }
    /// Heading at arc length `s`, rad from north towards east (continuous, not wrapped).
    pub fn heading(&self, s: f64) -> f64 {
        let (i, u) = self.locate(s);
        self.segments.get(i).map_or(0.0, |c| c.heading(u))
    }
    /// Position `[north, east]` at arc length `s`, m.
    pub fn position(&self, s: f64) -> [f64; 2] {
        let (i, u) = self.locate(s);
        self.segments.get(i).map_or([0.0; 2], |c| c.position(u))
    }
    /// Closest point of the whole spline to `p`: `(s, lateral offset)`, the
    /// offset positive right of the direction of travel. Scans every segment
    /// (cost linear in the number of segments); use
    /// [`Self::project_near`] along a track.
    pub fn project(&self, p: [f64; 2]) -> (f64, f64) {
        self.project_range(p, 0, self.segments.len())
    }
    /// Like [`Self::project`] but only over segments within `window` m of arc length of `s_guess`.
    pub fn project_near(&self, p: [f64; 2], s_guess: f64, window: f64) -> (f64, f64) {
        let (a, _) = self.locate(s_guess - window.abs());
        let (b, _) = self.locate(s_guess + window.abs());
        self.project_range(p, a, b + 1)
    }
    fn project_range(&self, p: [f64; 2], from: usize, to: usize) -> (f64, f64) {
        let mut best = (0.0, 0.0, f64::INFINITY);
        for i in from..to.min(self.segments.len()) {
            let c = &self.segments[i];
            // A segment whose chord-disc cannot hold a closer point is skipped.
            let mid = c.position(0.5 * c.length);
            let reach = 0.5 * c.length;
            let dm = (mid[0] - p[0]).hypot(mid[1] - p[1]);
            if dm - reach > best.2 {
                continue;
            }
            let (u, off) = c.project(p);
            let q = c.position(u);
            let d = (q[0] - p[0]).hypot(q[1] - p[1]);
            if d < best.2 {
                best = (self.starts[i] + u, off, d);
            }
        }
        (best.0, best.1)
    }
}
