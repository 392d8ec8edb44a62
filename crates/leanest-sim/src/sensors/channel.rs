//! One single-axis inertial sensor (gyro or accelerometer): the signal chain
//! shared by both families.
//!
//! ```text
//! m = ADC( LP( (1 + s) * a . v ) + b0 + b_rw(t) + n )
//! ```
//!
//! `v` is the true body-frame vector (angular rate or specific force), `a`
//! the sensing axis: the nominal axis `a0` tilted by two small angles
//! `(alpha, beta) ~ N(0, sigma_m^2)` along the two unit vectors `u, w`
//! orthogonal to it, `a = (a0 + alpha u + beta w) / |...|` (a tilt of
//! `atan(sqrt(alpha^2 + beta^2))`). `s ~ N(0, sigma_s^2)` is the scale-factor
//! error, `LP` the bandwidth filter ([`LowPass2`]), `b0` the turn-on bias
//! (uniform in `+-max` plus normal), `b_rw` the bias random walk, `n` the
//! white noise averaged over the output interval ([`AveragedWhite`]), and the
//! ADC saturates and quantises ([`Adc`]). The bias is added after the filter
//! because it is a slow offset of the electronics, not of the motion.

use super::adc::Adc;
use super::config::InertialParams;
use super::lowpass::LowPass2;
use super::noise::{normal, stream, uniform_sym, AveragedWhite, RandomWalk};
use leanest_core::kinematics::Body;

/// Random-stream tags of a channel's error terms.
const TERM_BUILD: u32 = 0;
const TERM_WALK: u32 = 1;
const TERM_WHITE: u32 = 2;

/// One single-axis inertial sensor (see module docs).
#[derive(Debug, Clone)]
pub struct InertialChannel {
    axis: [f64; 3],
    gain: f64,
    turn_on: f64,
    walk: RandomWalk,
    noise: AveragedWhite,
    filter: LowPass2,
    adc: Adc,
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalised(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// Two unit vectors completing the unit vector `a` to an orthonormal basis.
fn orthonormal_pair(a: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    // Cross with the coordinate axis least aligned with `a`, well conditioned.
    let ax = [a[0].abs(), a[1].abs(), a[2].abs()];
    let e = if ax[0] <= ax[1] && ax[0] <= ax[2] {
        [1.0, 0.0, 0.0]
    } else if ax[1] <= ax[2] {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let u = normalised(cross(a, e));
    (u, cross(a, u))
}

impl InertialChannel {
    /// Channel `id` (its random-stream tag) with nominal unit axis `nominal`
    /// (body FRD), stepped every `fine_dt` s. With `errors == false` the axis
    /// is exact, the gain 1 and bias and noise 0; filter and ADC remain.
    pub fn new(
        p: &InertialParams,
        nominal: [f64; 3],
        errors: bool,
        seed: u64,
        id: u32,
        fine_dt: f64,
    ) -> Self {
        let a0 = normalised(nominal);
        let (mut axis, mut gain, mut turn_on) = (a0, 1.0, 0.0);
        let (mut q, mut nd) = (0.0, 0.0);
        if errors {
            let mut rng = stream(seed, id, TERM_BUILD);
            let (u, w) = orthonormal_pair(a0);
            let alpha = p.misalignment_sigma * normal(&mut rng);
            let beta = p.misalignment_sigma * normal(&mut rng);
            axis = normalised([
                a0[0] + alpha * u[0] + beta * w[0],
                a0[1] + alpha * u[1] + beta * w[1],
                a0[2] + alpha * u[2] + beta * w[2],
            ]);
            gain = 1.0 + p.scale_sigma * normal(&mut rng);
            turn_on =
                uniform_sym(&mut rng, p.turn_on_bias_max) + p.turn_on_bias_sigma * normal(&mut rng);
            q = p.bias_random_walk;
            nd = p.noise_density;
        }
        InertialChannel {
            axis,
            gain,
            turn_on,
            walk: RandomWalk::new(stream(seed, id, TERM_WALK), q, fine_dt),
            noise: AveragedWhite::new(stream(seed, id, TERM_WHITE), nd, fine_dt),
            filter: LowPass2::new(p.bandwidth, fine_dt),
            adc: Adc::new(p.range, p.bits),
        }
    }

    /// The sensed component before filtering: `(1 + s) a . v`.
    fn sensed(&self, v: Body) -> f64 {
        self.gain * dot(self.axis, v.to_array())
    }

    /// Advance one fine step with the true vector `v` at its end.
    pub fn step(&mut self, v: Body) {
        let x = self.sensed(v);
        self.filter.update(x);
        self.walk.step();
        self.noise.step();
    }

    /// The output now; `v` is used only if no step has run yet.
    pub fn read(&mut self, v: Body) -> f64 {
        let filtered = self.filter.output().unwrap_or_else(|| self.sensed(v));
        self.adc.convert(filtered + self.bias() + self.noise.take())
    }

    /// Current total bias (turn-on plus random walk), sensor units.
    pub fn bias(&self) -> f64 {
        self.turn_on + self.walk.value()
    }

    /// The actual (misaligned) unit sensing axis, body FRD.
    pub fn axis(&self) -> [f64; 3] {
        self.axis
    }

    /// The actual gain `1 + s`.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// ADC step, sensor units.
    pub fn lsb(&self) -> f64 {
        self.adc.lsb()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensors::config::GyroConfig;

    #[test]
    fn misalignment_tilts_by_the_drawn_angle_statistics() {
        // The tilt angle of a 2-D isotropic normal offset is Rayleigh:
        // E[tilt^2] = 2 sigma^2. 2000 draws: relative sigma of the mean
        // square is 1/sqrt(2000) (exponential law), allow 5 of those.
        let p = GyroConfig::automotive_gyro().params();
        let nominal = [0.0, 1.0, 1.0];
        let a0 = normalised(nominal);
        let n = 2000;
        let mut ms = 0.0;
        for id in 0..n {
            let c = InertialChannel::new(&p, nominal, true, 1, id, 1e-3);
            let a = c.axis();
            assert!((dot(a, a) - 1.0).abs() < 1e-12);
            let tilt = dot(a, a0).clamp(-1.0, 1.0).acos();
            ms += tilt * tilt / n as f64;
        }
        let want = 2.0 * p.misalignment_sigma * p.misalignment_sigma;
        assert!(
            (ms / want - 1.0).abs() < 5.0 / (n as f64).sqrt(),
            "{ms} vs {want}"
        );
    }

    #[test]
    fn without_errors_the_axis_is_nominal() {
        let p = GyroConfig::automotive_gyro().params();
        let c = InertialChannel::new(&p, [0.0, 0.0, 2.0], false, 1, 0, 1e-3);
        assert_eq!(c.axis(), [0.0, 0.0, 1.0]);
        assert_eq!(c.gain(), 1.0);
        assert_eq!(c.bias(), 0.0);
    }
}
