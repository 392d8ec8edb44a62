//! The sensors' bandwidth: a second-order Butterworth low-pass on the fine
//! grid.
//!
//! Analog prototype `H(s) = wc^2 / (s^2 + sqrt(2) wc s + wc^2)`, discretised
//! by the bilinear map `s = (2/T) (1 - z^-1)/(1 + z^-1)` with the cut-off
//! pre-warped, `K = tan(pi fc T)`, so the -3 dB point sits exactly at `fc`:
//!
//! ```text
//! c  = 1 / (1 + sqrt(2) K + K^2)
//! b0 = K^2 c,  b1 = 2 b0,  b2 = b0
//! a1 = 2 (K^2 - 1) c,  a2 = (1 - sqrt(2) K + K^2) c
//! y[k] = b0 u[k] + b1 u[k-1] + b2 u[k-2] - a1 y[k-1] - a2 y[k-2]
//! ```
//!
//! Unit DC gain (`b0 + b1 + b2 = 1 + a1 + a2`), magnitude
//! `1/sqrt(1 + (tan(pi f T)/K)^4)`, which is the analog
//! `1/sqrt(1 + (f/fc)^4)` to within `(pi f T)^2` relative.

/// Second-order Butterworth low-pass (see module docs); a pass-through when
/// built with `fc = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPass2 {
    b0: f64,
    a1: f64,
    a2: f64,
    u1: f64,
    u2: f64,
    y1: f64,
    y2: f64,
    enabled: bool,
    started: bool,
}

impl LowPass2 {
    /// Cut-off `fc` Hz (0 = no filter) on a step of `dt` s; needs
    /// `fc * dt < 0.5`, which the sensor config checks.
    pub fn new(fc: f64, dt: f64) -> Self {
        let k = (core::f64::consts::PI * fc * dt).tan();
        let c = 1.0 / (1.0 + core::f64::consts::SQRT_2 * k + k * k);
        LowPass2 {
            b0: k * k * c,
            a1: 2.0 * (k * k - 1.0) * c,
            a2: (1.0 - core::f64::consts::SQRT_2 * k + k * k) * c,
            u1: 0.0,
            u2: 0.0,
            y1: 0.0,
            y2: 0.0,
            enabled: fc > 0.0,
            started: false,
        }
    }

    /// Filter one input sample. The first sample sets the filter to steady
    /// state at that value, so a ride does not start with a transient from 0.
    pub fn update(&mut self, u: f64) -> f64 {
        if !self.started {
            self.started = true;
            (self.u1, self.u2, self.y1, self.y2) = (u, u, u, u);
        }
        let y = if self.enabled {
            self.b0 * (u + 2.0 * self.u1 + self.u2) - self.a1 * self.y1 - self.a2 * self.y2
        } else {
            u
        };
        (self.u2, self.u1) = (self.u1, u);
        (self.y2, self.y1) = (self.y1, y);
        y
    }

    /// Last output, or `None` before the first input.
    pub fn output(&self) -> Option<f64> {
        self.started.then_some(self.y1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    /// Steady-state amplitude ratio at frequency `f` on a 1 kHz grid,
    /// measured after 40 cycles of settling over 10 more cycles.
    fn gain(fc: f64, f: f64) -> f64 {
        let dt = 1e-3;
        let mut lp = LowPass2::new(fc, dt);
        let settle = (40.0 / f / dt) as usize;
        let measure = (10.0 / f / dt) as usize;
        let mut peak: f64 = 0.0;
        for k in 0..settle + measure {
            let y = lp.update((2.0 * PI * f * k as f64 * dt).sin());
            if k >= settle {
                peak = peak.max(y.abs());
            }
        }
        peak
    }

    #[test]
    fn minus_three_db_at_the_cut_off() {
        // Peak picking on a 1 kHz grid at 10 Hz misses the crest by at most
        // 1 - cos(pi f dt) = 5e-4.
        let g = gain(10.0, 10.0);
        assert!((g - 0.5f64.sqrt()).abs() < 2e-3, "gain at fc {g}");
    }

    #[test]
    fn follows_the_butterworth_magnitude() {
        for f in [2.0, 5.0, 20.0, 40.0] {
            let want = 1.0 / (1.0 + (f / 10.0f64).powi(4)).sqrt();
            let g = gain(10.0, f);
            // (pi f T)^2 warping plus peak-picking error.
            let tol = 2.0 * (PI * f * 1e-3).powi(2) + 1e-3;
            assert!((g / want - 1.0).abs() < tol, "f {f}: {g} vs {want}");
        }
    }

    #[test]
    fn unit_dc_gain_and_steady_start() {
        let mut lp = LowPass2::new(10.0, 1e-3);
        for _ in 0..3 {
            assert!((lp.update(2.5) - 2.5).abs() < 1e-12);
        }
        let mut off = LowPass2::new(0.0, 1e-3);
        assert_eq!(off.update(1.0), 1.0);
        assert_eq!(off.update(-3.0), -3.0);
    }
}
