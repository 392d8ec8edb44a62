//! One clothoid segment: curvature linear in arc length.
//!
//! Plane coordinates are `[north, east]` in metres and the heading `θ` is
//! measured from north towards east (the NED yaw), so positive curvature
//! turns right, as in the project's conventions:
//!
//! ```text
//! κ(s) = κ0 + κ' s,    θ(s) = θ0 + κ0 s + κ' s²/2,
//! [x, y](s) = [x0, y0] + s [X_0, Y_0](κ' s², κ0 s, θ0)
//! ```

use super::fresnel::moments;

/// A clothoid segment of arc length `length` from the pose `(x0, y0, theta0)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Clothoid {
    /// Start north coordinate, m.
    pub x0: f64,
    /// Start east coordinate, m.
    pub y0: f64,
    /// Start heading, rad from north towards east.
    pub theta0: f64,
    /// Start curvature `κ0`, 1/m (positive turning right).
    pub kappa0: f64,
    /// Curvature rate `κ' = dκ/ds`, 1/m².
    pub dkappa: f64,
    /// Arc length, m.
    pub length: f64,
}

impl Clothoid {
    /// Curvature at arc length `s`, 1/m: `κ0 + κ' s`.
    pub fn curvature(&self, s: f64) -> f64 {
        self.kappa0 + self.dkappa * s
    }
    /// Heading at arc length `s`, rad (not wrapped): `θ0 + κ0 s + κ' s²/2`.
    pub fn heading(&self, s: f64) -> f64 {
        self.theta0 + s * (self.kappa0 + 0.5 * self.dkappa * s)
    }
    /// Position `[north, east]` at arc length `s`, m.
    pub fn position(&self, s: f64) -> [f64; 2] {
        let (x, y) = moments(self.dkappa * s * s, self.kappa0 * s, self.theta0);
        [self.x0 + s * x[0], self.y0 + s * y[0]]
    }
    /// End pose `(x, y, θ)`.
    pub fn end_pose(&self) -> (f64, f64, f64) {
        let p = self.position(self.length);
        (p[0], p[1], self.heading(self.length))
    }
    /// Closest point on the segment to `p`: `(s, lateral offset)`, the offset
    /// positive to the right of the direction of travel. Coarse samples
    /// bracket the minimum of `|P(s) - p|²`, then Newton on its derivative
    /// `(P(s) - p) · T(s) = 0`, whose derivative is `1 + κ(s) (P(s) - p) · N(s)`.
    pub fn project(&self, p: [f64; 2]) -> (f64, f64) {
        // Samples close enough that one minimum lies in each bracket: the
        // heading turns by at most 0.5 rad between them.
        let turn = self.kappa0.abs().max(self.curvature(self.length).abs()) * self.length;
        let n = ((turn / 0.5).ceil() as usize).clamp(4, 10_000);
        let d2 = |s: f64| {
            let q = self.position(s);
            (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)
        };
        let mut best = (0.0, d2(0.0));
        for i in 1..=n {
            let s = self.length * i as f64 / n as f64;
            let d = d2(s);
            if d < best.1 {
                best = (s, d);
            }
        }
        let mut s = best.0;
        for _ in 0..30 {
            let q = self.position(s);
            let th = self.heading(s);
            let (sn, cs) = th.sin_cos();
            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
            let g = dx * cs + dy * sn;
            let dg = 1.0 + self.curvature(s) * (-dx * sn + dy * cs);
            let step = if dg > 0.1 { g / dg } else { g };
            let next = (s - step).clamp(0.0, self.length);
            let done = (next - s).abs() < 1e-12 * (1.0 + self.length);
            s = next;
            if done {
                break;
            }
        }
        let q = self.position(s);
        let (sn, cs) = self.heading(s).sin_cos();
        // Right-hand normal of [cos θ, sin θ] in (north, east) is [-sin θ, cos θ].
        let off = -(p[0] - q[0]) * sn + (p[1] - q[1]) * cs;
        (s, off)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn circle_positions() {
        // Right turn of radius 10 m starting north at the origin: centre (0, 10).
        let c = Clothoid {
            x0: 0.0,
            y0: 0.0,
            theta0: 0.0,
            kappa0: 0.1,
            dkappa: 0.0,
            length: 5.0 * PI,
        };
        let p = c.position(5.0 * PI);
        assert!(
            (p[0] - 10.0).abs() < 1e-12 && (p[1] - 10.0).abs() < 1e-12,
            "{p:?}"
        );
        assert!((c.heading(5.0 * PI) - PI / 2.0).abs() < 1e-15);
        // A point at the centre is 10 m to the right of every point.
        let (_, off) = c.project([0.0, 10.0]);
        assert!((off - 10.0).abs() < 1e-9);
        let (s, off) = c.project([
            10.0 * (PI / 8.0).sin() * 1.5,
            10.0 - 15.0 * (PI / 8.0).cos(),
        ]);
        assert!(
            (s - 10.0 * PI / 8.0).abs() < 1e-9 && (off + 5.0).abs() < 1e-9,
            "{s} {off}"
        );
    }
}
