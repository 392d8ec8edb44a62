//! The reference the rider tracks, sampled on the uniform arc-length mesh:
//! curvature k(s) of the fitted path, road slope beta(s) and GPS speed v*(s).

use super::integrate::Interval;
use super::model::Road;
use super::{OcpError, TrackError};

/// Reference on the mesh `s_k = k * mesh`, `k = 0..=N` (all vectors N + 1 long).
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Mesh spacing h, m (the paper's 0.5 m).
    pub mesh: f64,
    /// Path curvature k(s_k), 1/m (positive turning right).
    pub curvature: Vec<f64>,
    /// Road slope beta(s_k), rad (positive uphill).
    pub slope: Vec<f64>,
    /// GPS speed v*(s_k), m/s.
    pub speed: Vec<f64>,
}

impl Track {
    /// Sample `reference(s) -> (curvature, slope, speed)` over `[0, length]`
    /// at spacing close to `mesh` (the last node lands on `length`).
    pub fn sample(
        length: f64,
        mesh: f64,
        mut reference: impl FnMut(f64) -> (f64, f64, f64),
    ) -> Result<Track, OcpError> {
        if !(mesh.is_finite() && mesh > 0.0) {
            return Err(TrackError::Mesh { mesh }.into());
        }
        if !(length.is_finite() && length >= 2.0 * mesh) {
            return Err(TrackError::TooShort { length, mesh }.into());
        }
        let n = (length / mesh).round().max(2.0) as usize;
        let h = length / n as f64;
        let (mut curvature, mut slope, mut speed) = (
            Vec::with_capacity(n + 1),
            Vec::with_capacity(n + 1),
            Vec::with_capacity(n + 1),
        );
        for k in 0..=n {
            let (c, b, v) = reference(k as f64 * h);
            curvature.push(c);
            slope.push(b);
            speed.push(v);
        }
        let t = Track {
            mesh: h,
            curvature,
            slope,
            speed,
        };
        t.validate()?;
        Ok(t)
    }

    /// A synthetic road `length` m long for timing the solver: every 400 m a
    /// 150 m straight, a 25 m clothoid entry, a 50 m arc of radius 25-105 m
    /// (alternating sides), a 25 m clothoid exit and a 150 m straight; the
    /// reference speed drops from 15 to 9 m/s through each corner (about
    /// the criterium's lateral accelerations) and the slope swings by
    /// +-2 % over 4.4 km.
    pub fn synthetic(length: f64, mesh: f64) -> Result<Track, OcpError> {
        Track::sample(length, mesh, |s| {
            let i = (s / 400.0) as u64;
            let x = s - 400.0 * i as f64;
            let radius = 25.0 + ((i * 37) % 11) as f64 * 8.0;
            let side = if i.is_multiple_of(2) { 1.0 } else { -1.0 };
            let ramp = ((x - 150.0) / 25.0).clamp(0.0, 1.0) - ((x - 225.0) / 25.0).clamp(0.0, 1.0);
            (
                side * ramp / radius,
                0.02 * (s / 700.0).sin(),
                15.0 - 6.0 * ramp,
            )
        })
    }

    /// Number of mesh intervals N.
    pub fn intervals(&self) -> usize {
        self.curvature.len().saturating_sub(1)
    }

    /// Arc length of node k, m.
    pub fn s(&self, k: usize) -> f64 {
        k as f64 * self.mesh
    }

    /// Road at node k.
    pub fn road(&self, k: usize) -> Road {
        Road::new(self.curvature[k], self.slope[k])
    }

    /// Interval k (nodes k and k + 1; the middle is their mean, exact for
    /// a clothoid's linear curvature).
    pub fn interval(&self, k: usize) -> Interval {
        let (a, b) = (self.road(k), self.road(k + 1));
        Interval {
            start: a,
            mid: Road::new(0.5 * (a.curvature + b.curvature), 0.5 * (a.slope + b.slope)),
            end: b,
            h: self.mesh,
        }
    }

    /// Check lengths agree, values are finite, speeds positive and the
    /// curvature leaves room for the rider (|k| * 1 m < 1).
    pub fn validate(&self) -> Result<(), OcpError> {
        let n = self.curvature.len();
        if n < 3 || self.slope.len() != n || self.speed.len() != n {
            return Err(TrackError::Lengths {
                curvature: n,
                slope: self.slope.len(),
                speed: self.speed.len(),
            }
            .into());
        }
        if !(self.mesh.is_finite() && self.mesh > 0.0) {
            return Err(TrackError::Mesh { mesh: self.mesh }.into());
        }
        for k in 0..n {
            let (c, b, v) = (self.curvature[k], self.slope[k], self.speed[k]);
            if !(c.is_finite() && b.is_finite() && v.is_finite()) {
                return Err(TrackError::NonFinite {
                    node: k,
                    s: self.s(k),
                }
                .into());
            }
            if c.abs() >= 1.0 {
                return Err(TrackError::Curvature {
                    curvature: c,
                    node: k,
                    s: self.s(k),
                }
                .into());
            }
            if b.abs() >= 0.5 {
                return Err(TrackError::Slope {
                    slope: b,
                    node: k,
                    s: self.s(k),
                }
                .into());
            }
            if v < 0.0 {
                return Err(TrackError::NegativeSpeed {
                    speed: v,
                    node: k,
                    s: self.s(k),
                }
                .into());
            }
        }
        Ok(())
    }
}
