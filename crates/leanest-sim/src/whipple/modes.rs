//! Naming the eigenvalues (weave, capsize, castering) and finding the speeds
//! where the bicycle becomes, and stops being, self-stable.
//!
//! The benchmark bicycle's eigenvalues have two structures (Meijaard et al.
//! 2007, section 5 and Fig. 3):
//!
//! - below the bifurcation speed (~0.68 m/s) four real roots. At `v = 0`
//!   they are two inverted-pendulum pairs `+-a`, `+-b`; the two positive
//!   ones move together and merge.
//! - above it, one complex pair, the **weave** (steer and roll oscillating
//!   out of phase, the frequency rising with speed), and two real roots: the
//!   very negative **castering** root (the front wheel trailing into line
//!   like a caster) and the slow **capsize** root (falling over like a
//!   capsizing ship, mostly roll).
//!
//! So: castering = the most negative real root; capsize = the next real
//! root; weave = the complex pair, or the two largest real roots below the
//! bifurcation, which are its continuation. The weave's growth rate (its
//! largest real part) is continuous through the bifurcation, which lets a
//! bracketing root finder run from `v = 0`.

use nalgebra::Complex;

use super::{LinearModel, WhippleError};

/// Upper end of the speed range searched for stability boundaries, m/s.
pub const SPEED_SEARCH_MAX: f64 = 30.0;
/// Grid step of the bracketing scan, m/s: much finer than the ~1.7 m/s
/// width of the benchmark's stable range, so no crossing pair is stepped over.
const SCAN_STEP: f64 = 0.05;

/// The weave mode: an oscillation, or below the bifurcation speed the two
/// real roots that merge into it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Weave {
    /// The eigenvalue of the pair with positive imaginary part (rad/s);
    /// its conjugate is the other member.
    Oscillatory(Complex<f64>),
    /// Two real roots, ascending, 1/s.
    Real([f64; 2]),
}

impl Weave {
    /// Largest real part, 1/s: positive means the weave grows.
    pub fn growth_rate(&self) -> f64 {
        match self {
            Self::Oscillatory(z) => z.re,
            Self::Real([_, hi]) => *hi,
        }
    }

    /// Angular frequency of the oscillation, rad/s (zero when not oscillatory).
    pub fn frequency(&self) -> f64 {
        match self {
            Self::Oscillatory(z) => z.im,
            Self::Real(_) => 0.0,
        }
    }
}

/// The four eigenvalues at one speed, named.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modes {
    /// Weave mode.
    pub weave: Weave,
    /// Capsize eigenvalue, 1/s (positive: the bicycle slowly falls over).
    pub capsize: f64,
    /// Castering eigenvalue, 1/s (always strongly negative on the benchmark).
    pub castering: f64,
}

impl Modes {
    /// Names eigenvalues sorted as [`LinearModel::eigenvalues`] returns
    /// them. `None` if any is non-finite or if they form two complex pairs
    /// (a structure the benchmark does not have, so the names would be
    /// guesses).
    pub fn from_eigenvalues(eigs: &[Complex<f64>; 4]) -> Option<Self> {
        if eigs.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return None;
        }
        let mut real: Vec<f64> = eigs.iter().filter(|z| z.im == 0.0).map(|z| z.re).collect();
        real.sort_by(f64::total_cmp);
        let upper = eigs.iter().find(|z| z.im > 0.0);
        match (real.as_slice(), upper) {
            ([r0, r1, r2, r3], None) => Some(Self {
                weave: Weave::Real([*r2, *r3]),
                capsize: *r1,
                castering: *r0,
            }),
            ([r0, r1], Some(z)) => Some(Self {
                weave: Weave::Oscillatory(*z),
                capsize: *r1,
                castering: *r0,
            }),
            _ => None,
        }
    }

    /// True when every mode decays (all real parts negative): the
    /// uncontrolled bicycle is self-stable.
    pub fn is_stable(&self) -> bool {
        self.weave.growth_rate() < 0.0 && self.capsize < 0.0 && self.castering < 0.0
    }
}

impl LinearModel {
    /// The named modes at speed `v`, m/s.
    pub fn modes(&self, v: f64) -> Result<Modes, WhippleError> {
        Modes::from_eigenvalues(&self.eigenvalues(v))
            .ok_or(WhippleError::ModeStructure { speed: v })
    }

    /// Weave speed, m/s: the lowest speed at which the weave's growth rate
    /// falls through zero (Hopf bifurcation; below it the bicycle weaves
    /// with growing amplitude). Benchmark: 4.29238253634111 m/s.
    pub fn weave_speed(&self) -> Result<f64, WhippleError> {
        self.first_crossing("weave", |m| -m.weave.growth_rate())
    }

    /// Capsize speed, m/s: the lowest speed at which the capsize eigenvalue
    /// rises through zero (above it the bicycle slowly falls over).
    /// Benchmark: 6.02426201538837 m/s.
    pub fn capsize_speed(&self) -> Result<f64, WhippleError> {
        self.first_crossing("capsize", |m| m.capsize)
    }

    /// `(weave_speed, capsize_speed)`: the self-stable speed range when the
    /// first is below the second.
    pub fn self_stable_range(&self) -> Result<(f64, f64), WhippleError> {
        Ok((self.weave_speed()?, self.capsize_speed()?))
    }

    /// Lowest speed in `[0, SPEED_SEARCH_MAX]` where `f(modes(v))` goes from
    /// negative to non-negative: a grid scan brackets it, bisection then
    /// halves the bracket until its ends are adjacent floating-point
    /// numbers (or `f` is exactly zero), so the speed is as accurate as the
    /// eigenvalues allow, far below 1e-13 m/s.
    fn first_crossing(
        &self,
        boundary: &'static str,
        f: impl Fn(&Modes) -> f64,
    ) -> Result<f64, WhippleError> {
        let eval = |v: f64| self.modes(v).map(|m| f(&m));
        let steps = (SPEED_SEARCH_MAX / SCAN_STEP).round() as usize;
        let mut lo = 0.0;
        let mut f_lo = eval(lo)?;
        for n in 1..=steps {
            let hi = n as f64 * SCAN_STEP;
            let f_hi = eval(hi)?;
            if f_lo < 0.0 && f_hi >= 0.0 {
                return bisect(&eval, lo, hi);
            }
            lo = hi;
            f_lo = f_hi;
        }
        Err(WhippleError::NoBoundary {
            boundary,
            v_max: SPEED_SEARCH_MAX,
        })
    }
}

/// Bisection on `[lo, hi]` with `g(lo) < 0 <= g(hi)`.
fn bisect(
    g: &impl Fn(f64) -> Result<f64, WhippleError>,
    mut lo: f64,
    mut hi: f64,
) -> Result<f64, WhippleError> {
    // 0.05 m/s down to one ulp of ~10 m/s is < 60 halvings.
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let value = g(mid)?;
        if value == 0.0 {
            return Ok(mid);
        }
        if value < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}
