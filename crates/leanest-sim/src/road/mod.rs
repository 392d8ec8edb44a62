//! Roads: a horizontal path from curvature with clothoid transitions, and
//! slope and bank profiles along it.
//!
//! The road is parameterised by its 3-D arc length `s`. Along it:
//!
//! * heading `psi_h(s) = psi_0 + int kappa ds`, with `kappa(s)` piecewise linear
//!   (a linear ramp of curvature is a clothoid, the transition road builders
//!   use), positive turning right;
//! * slope `sigma(s)` (rad, positive uphill) and bank `chi(s)` (rad, positive
//!   right side low), piecewise linear too;
//! * the unit tangent `d(s) = (cos sigma cos psi_h, cos sigma sin psi_h, -sin sigma)`
//!   (NED), its derivative `d'(s) = dd/dpsi_h * kappa + dd/dsigma * sigma'`,
//!   and the position `p(s) = int d ds`, integrated once on a grid and
//!   completed by Simpson's rule in between (error far below a micrometre).

mod builder;
mod profile;

pub use builder::{Course, RoadBuilder};
pub use profile::Profile;

use leanest_core::kinematics::Ned;

/// Grid step of the stored positions, m.
const GRID: f64 = 1.0;

/// Vertical unevenness as a slope perturbation, a sum of cosines in the
/// arc length faded in after `start`:
///
/// ```text
/// du(s) = w(x) sum_i a_i (cos(2 pi n_i x + p_i) - cos p_i),   x = s - start,
/// w(x)  = smoothstep(x / fade)   (0 before start, 1 after start + fade)
/// ```
///
/// Value and derivative are analytic (a sampled, knot-interpolated
/// perturbation would put a kink in the slope rate at every knot, a
/// vibration the road does not have), so the slope stays smooth.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Unevenness {
    /// Where it starts, m.
    pub start: f64,
    /// Length of the fade-in, m (> 0).
    pub fade: f64,
    /// `(n_i, a_i, p_i)`: spatial frequency (cycles/m), slope amplitude
    /// (rad) and phase (rad) of each cosine.
    pub waves: Vec<(f64, f64, f64)>,
}

impl Unevenness {
    fn fade(&self, x: f64) -> (f64, f64) {
        let u = (x / self.fade).clamp(0.0, 1.0);
        let dw = if (0.0..1.0).contains(&u) {
            6.0 * u * (1.0 - u) / self.fade
        } else {
            0.0
        };
        (u * u * (3.0 - 2.0 * u), dw)
    }
    /// Slope perturbation at `s`, rad.
    pub fn value(&self, s: f64) -> f64 {
        let x = s - self.start;
        if x <= 0.0 {
            return 0.0;
        }
        let tau = std::f64::consts::TAU;
        let sum: f64 = self
            .waves
            .iter()
            .map(|&(n, a, p)| a * ((tau * n * x + p).cos() - p.cos()))
            .sum();
        self.fade(x).0 * sum
    }
    /// Its derivative along `s`, rad/m.
    pub fn slope(&self, s: f64) -> f64 {
        let x = s - self.start;
        if x <= 0.0 {
            return 0.0;
        }
        let tau = std::f64::consts::TAU;
        let (w, dw) = self.fade(x);
        let (mut sum, mut dsum) = (0.0, 0.0);
        for &(n, a, p) in &self.waves {
            sum += a * ((tau * n * x + p).cos() - p.cos());
            dsum -= a * tau * n * (tau * n * x + p).sin();
        }
        dw * sum + w * dsum
    }
}

/// A road: curvature, slope and bank along the arc length.
#[derive(Debug, Clone)]
pub struct Road {
    curvature: Profile,
    slope: Profile,
    bank: Profile,
    heading0: f64,
    length: f64,
    /// Unevenness added to the slope (see [`Road::with_unevenness`]).
    unevenness: Option<Unevenness>,
    /// `grid[i] = p(i * GRID)`.
    grid: Vec<Ned>,
}

impl Road {
    /// A road of `length` m starting at the origin with heading `heading0`.
    pub fn new(
        curvature: Profile,
        slope: Profile,
        bank: Profile,
        heading0: f64,
        length: f64,
    ) -> Road {
        let mut road = Road {
            curvature,
            slope,
            bank,
            heading0,
            length,
            unevenness: None,
            grid: Vec::new(),
        };
        road.integrate();
        road
    }

    /// The same road with `unevenness` added to its slope: the
    /// long-wavelength vertical unevenness a population draw puts on a road
    /// (see `crate::population`).
    pub fn with_unevenness(mut self, unevenness: Unevenness) -> Road {
        self.unevenness = Some(unevenness);
        self.integrate();
        self
    }

    /// Integrate the positions onto the grid.
    fn integrate(&mut self) {
        let road = self;
        let length = road.length;
        road.grid.clear();
        let n = (length / GRID).ceil() as usize + 1;
        let mut p = Ned::default();
        road.grid.reserve(n);
        road.grid.push(p);
        for i in 1..n {
            let s0 = (i - 1) as f64 * GRID;
            p = road.advance(p, s0, s0 + GRID);
            road.grid.push(p);
        }
    }

    /// Simpson step of `p' = d(s)` from `s0` to `s1` (two sub-intervals).
    fn advance(&self, p: Ned, s0: f64, s1: f64) -> Ned {
        let h = s1 - s0;
        let (a, m, b) = (
            self.tangent(s0),
            self.tangent(0.5 * (s0 + s1)),
            self.tangent(s1),
        );
        let simpson = |x: f64, y: f64, z: f64| h / 6.0 * (x + 4.0 * y + z);
        Ned {
            n: p.n + simpson(a.n, m.n, b.n),
            e: p.e + simpson(a.e, m.e, b.e),
            d: p.d + simpson(a.d, m.d, b.d),
        }
    }

    /// Total length, m.
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Curvature `kappa(s)`, 1/m, positive turning right.
    pub fn curvature(&self, s: f64) -> f64 {
        self.curvature.value(s)
    }
    /// Curvature profile.
    pub fn curvature_profile(&self) -> &Profile {
        &self.curvature
    }
    /// Slope profile (without the unevenness).
    /// The bank profile.
    pub fn bank_profile(&self) -> &Profile {
        &self.bank
    }
    /// The slope profile (without unevenness).
    pub fn slope_profile(&self) -> &Profile {
        &self.slope
    }
    /// The unevenness on the slope, if any.
    pub fn unevenness(&self) -> Option<&Unevenness> {
        self.unevenness.as_ref()
    }
    /// Heading `psi_h(s)`, rad, unwrapped (continuous).
    pub fn heading(&self, s: f64) -> f64 {
        self.heading0 + self.curvature.integral(s)
    }
    /// Slope `sigma(s)`, rad, positive uphill.
    pub fn slope(&self, s: f64) -> f64 {
        match &self.unevenness {
            None => self.slope.value(s),
            Some(u) => self.slope.value(s) + u.value(s),
        }
    }
    /// `d sigma / ds`, rad/m.
    pub fn slope_rate(&self, s: f64) -> f64 {
        match &self.unevenness {
            None => self.slope.slope(s),
            Some(u) => self.slope.slope(s) + u.slope(s),
        }
    }
    /// Bank `chi(s)`, rad, positive right side low.
    pub fn bank(&self, s: f64) -> f64 {
        self.bank.value(s)
    }
    /// Unit tangent `d(s)` in NED.
    pub fn tangent(&self, s: f64) -> Ned {
        let (sp, cp) = self.heading(s).sin_cos();
        let (ss, cs) = self.slope(s).sin_cos();
        Ned {
            n: cs * cp,
            e: cs * sp,
            d: -ss,
        }
    }
    /// `dd/ds`: the path's curvature vector (horizontal turn plus vertical crest or dip).
    pub fn tangent_rate(&self, s: f64) -> Ned {
        let (sp, cp) = self.heading(s).sin_cos();
        let (ss, cs) = self.slope(s).sin_cos();
        let (k, sr) = (self.curvature(s), self.slope_rate(s));
        Ned {
            n: -cs * sp * k - ss * cp * sr,
            e: cs * cp * k - ss * sp * sr,
            d: -cs * sr,
        }
    }
    /// Position `p(s)` relative to the road's start, NED, m. Beyond either
    /// end the road carries on with its end curvature and slope (a ride's
    /// last sample may overshoot the end by a fraction of a step).
    pub fn position(&self, s: f64) -> Ned {
        let i = ((s.max(0.0) / GRID).floor() as usize).min(self.grid.len() - 1);
        let s0 = i as f64 * GRID;
        if s == s0 {
            return self.grid[i];
        }
        self.advance(self.grid[i], s0, s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_circle_closes_on_itself() {
        let r = 50.0;
        let len = 2.0 * std::f64::consts::PI * r;
        let road = Road::new(
            Profile::new(vec![(0.0, 1.0 / r), (len, 1.0 / r)]),
            Profile::new(vec![(0.0, 0.0)]),
            Profile::new(vec![(0.0, 0.0)]),
            0.0,
            len,
        );
        // Simpson's error per 1 m step is h^5/2880 * max|p'''''| = 1/(2880 r^4),
        // about 6e-11 m here; ~314 steps leave < 2e-8 m.
        let tol = 2e-8;
        let end = road.position(len);
        assert!(end.n.abs() < tol && end.e.abs() < tol, "{end:?}");
        // Quarter circle turning right from north ends at (r, r).
        let q = road.position(len / 4.0);
        assert!((q.n - r).abs() < tol && (q.e - r).abs() < tol, "{q:?}");
    }

    #[test]
    fn a_constant_grade_climbs_linearly() {
        let sigma = 0.08f64.atan();
        let road = Road::new(
            Profile::new(vec![(0.0, 0.0)]),
            Profile::new(vec![(0.0, sigma)]),
            Profile::new(vec![(0.0, 0.0)]),
            0.0,
            1000.0,
        );
        let p = road.position(500.0);
        assert!((-p.d - 500.0 * sigma.sin()).abs() < 1e-9);
        assert!((p.n - 500.0 * sigma.cos()).abs() < 1e-9);
    }

    #[test]
    fn tangent_rate_is_the_derivative_of_the_tangent() {
        let road = Road::new(
            Profile::new(vec![(0.0, 0.0), (100.0, 0.02), (200.0, -0.01)]),
            Profile::new(vec![(0.0, 0.0), (150.0, 0.07)]),
            Profile::new(vec![(0.0, 0.0)]),
            0.3,
            200.0,
        );
        let h = 1e-5;
        for s in [10.0, 77.0, 123.0, 180.0] {
            let (a, b) = (road.tangent(s + h), road.tangent(s - h));
            let want = road.tangent_rate(s);
            assert!(((a.n - b.n) / (2.0 * h) - want.n).abs() < 1e-8);
            assert!(((a.e - b.e) / (2.0 * h) - want.e).abs() < 1e-8);
            assert!(((a.d - b.d) / (2.0 * h) - want.d).abs() < 1e-8);
        }
    }
}
