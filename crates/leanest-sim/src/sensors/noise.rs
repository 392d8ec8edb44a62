//! Seeded random error processes: white noise, random walk, first-order
//! Gauss-Markov, and white noise averaged over an output interval.
//!
//! Every process owns its random stream. [`stream`] derives it from the
//! suite's seed and a fixed tag per sensor and error term, using ChaCha's
//! independent 2^64 streams, so adding a sensor or an error term never shifts
//! another's numbers. A process whose sigma is zero draws nothing.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// The random stream of error term `term` of sensor `sensor` under `seed`.
pub fn stream(seed: u64, sensor: u32, term: u32) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream((u64::from(sensor) << 32) | u64::from(term));
    rng
}

/// One standard normal draw.
pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    rng.sample(StandardNormal)
}

/// One uniform draw in `[-max, max]`.
pub fn uniform_sym(rng: &mut ChaCha8Rng, max: f64) -> f64 {
    max * (2.0 * rng.random::<f64>() - 1.0)
}

/// Random walk `b[k] = b[k-1] + q * sqrt(dt) * w[k]`, `w ~ N(0, 1)`: the
/// discretisation of `db/dt = q * white`, so `var b(t) = q^2 t` exactly at
/// every step.
#[derive(Debug, Clone)]
pub struct RandomWalk {
    rng: ChaCha8Rng,
    step_sigma: f64,
    value: f64,
}

impl RandomWalk {
    /// A walk from 0 with intensity `q` (units/sqrt(s)) stepped every `dt` s.
    pub fn new(rng: ChaCha8Rng, q: f64, dt: f64) -> Self {
        RandomWalk {
            rng,
            step_sigma: q * dt.sqrt(),
            value: 0.0,
        }
    }
    /// Advance one step.
    pub fn step(&mut self) {
        if self.step_sigma > 0.0 {
            self.value += self.step_sigma * normal(&mut self.rng);
        }
    }
    /// Current value.
    pub fn value(&self) -> f64 {
        self.value
    }
}

/// First-order Gauss-Markov process `dx/dt = -x/tau + sqrt(2 sigma^2/tau) w`,
/// discretised exactly for any step `dt`:
///
/// ```text
/// x[k] = exp(-dt/tau) x[k-1] + sigma sqrt(1 - exp(-2 dt/tau)) w[k]
/// ```
///
/// started from its stationary law `N(0, sigma^2)`, so it is stationary from
/// the first sample: variance `sigma^2`, autocorrelation `exp(-|lag|/tau)`.
#[derive(Debug, Clone)]
pub struct GaussMarkov {
    rng: ChaCha8Rng,
    sigma: f64,
    tau: f64,
    value: f64,
}

impl GaussMarkov {
    /// Stationary process with standard deviation `sigma` and correlation
    /// time `tau` (s, > 0).
    pub fn new(mut rng: ChaCha8Rng, sigma: f64, tau: f64) -> Self {
        let value = if sigma > 0.0 {
            sigma * normal(&mut rng)
        } else {
            0.0
        };
        GaussMarkov {
            rng,
            sigma,
            tau,
            value,
        }
    }
    /// Advance by `dt` seconds (any `dt >= 0`).
    pub fn step(&mut self, dt: f64) {
        if self.sigma > 0.0 {
            let a = (-dt / self.tau).exp();
            self.value = a * self.value + self.sigma * (1.0 - a * a).sqrt() * normal(&mut self.rng);
        }
    }
    /// Current value.
    pub fn value(&self) -> f64 {
        self.value
    }
}

/// White noise of density `nd` (units/sqrt(Hz)) drawn on the fine grid and
/// averaged over each output interval.
///
/// Each fine step draws `n[k] ~ N(0, nd^2/dt)` (the sampled form of white
/// noise of density `nd`); [`take`](Self::take) returns the mean of the
/// draws since the last take. The mean of `m` draws has sigma
/// `nd / sqrt(m dt) = nd * sqrt(output rate)`, the per-sample sigma of a
/// sensor sampled at that rate, without the sensor having to know the rate.
/// A take with no step since the last one repeats the last value (an ADC
/// holding its register); the first is 0.
#[derive(Debug, Clone)]
pub struct AveragedWhite {
    rng: ChaCha8Rng,
    step_sigma: f64,
    sum: f64,
    count: u32,
    held: f64,
}

impl AveragedWhite {
    /// Density `nd` units/sqrt(Hz) on a fine grid of step `dt` s.
    pub fn new(rng: ChaCha8Rng, nd: f64, dt: f64) -> Self {
        AveragedWhite {
            rng,
            step_sigma: nd / dt.sqrt(),
            sum: 0.0,
            count: 0,
            held: 0.0,
        }
    }
    /// Draw the noise of one fine step.
    pub fn step(&mut self) {
        if self.step_sigma > 0.0 {
            self.sum += self.step_sigma * normal(&mut self.rng);
        }
        self.count = self.count.saturating_add(1);
    }
    /// The mean noise since the last take.
    pub fn take(&mut self) -> f64 {
        if self.count > 0 {
            self.held = self.sum / f64::from(self.count);
            self.sum = 0.0;
            self.count = 0;
        }
        self.held
    }
}

/// Sample mean and (unbiased) standard deviation; `(0, 0)` when empty.
pub fn mean_std(x: &[f64]) -> (f64, f64) {
    if x.is_empty() {
        return (0.0, 0.0);
    }
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, v.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_independent_and_reproducible() {
        let a: Vec<f64> = (0..5).map(|_| normal(&mut stream(7, 1, 2))).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        let x = normal(&mut stream(7, 1, 2));
        assert_ne!(x, normal(&mut stream(7, 1, 3)));
        assert_ne!(x, normal(&mut stream(7, 2, 2)));
        assert_ne!(x, normal(&mut stream(8, 1, 2)));
    }

    #[test]
    fn random_walk_variance_grows_linearly_in_time() {
        // M independent walks; var at step n should be q^2 n dt. The sample
        // variance of M normals has relative sigma sqrt(2/M) = 3.2 %: allow 5
        // sigma.
        let (q, dt, m) = (0.2, 1e-3, 2000);
        let (n1, n2) = (250, 1000);
        let mut at1 = Vec::with_capacity(m);
        let mut at2 = Vec::with_capacity(m);
        for i in 0..m {
            let mut w = RandomWalk::new(stream(11, i as u32, 0), q, dt);
            for k in 1..=n2 {
                w.step();
                if k == n1 {
                    at1.push(w.value());
                }
            }
            at2.push(w.value());
        }
        let tol = 5.0 * (2.0 / m as f64).sqrt();
        for (x, n) in [(&at1, n1), (&at2, n2)] {
            let (_, s) = mean_std(x);
            let want = q * q * n as f64 * dt;
            assert!((s * s / want - 1.0).abs() < tol, "{} vs {want}", s * s);
        }
    }

    #[test]
    fn gauss_markov_is_stationary_with_the_right_correlation() {
        // One long run of an AR(1) with rho = exp(-dt/tau): the sample
        // variance has relative sigma sqrt(2 (1 + rho^2) / ((1 - rho^2) N)),
        // 1 % here; the lag-1 estimate sigma ~ sqrt((1 - rho^2)/N) = 0.1 %.
        // Both bounds are 5 sigma.
        let (sigma, tau, dt, n) = (1.5, 1.0, 0.1, 200_000);
        let mut g = GaussMarkov::new(stream(3, 0, 0), sigma, tau);
        let mut x = Vec::with_capacity(n);
        for _ in 0..n {
            g.step(dt);
            x.push(g.value());
        }
        let (m, s) = mean_std(&x);
        assert!(
            (s * s / (sigma * sigma) - 1.0).abs() < 0.05,
            "var {}",
            s * s
        );
        assert!(m.abs() < 5.0 * sigma * (2.0 * tau / (n as f64 * dt)).sqrt());
        let lag1 =
            x.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum::<f64>() / ((n - 1) as f64 * s * s);
        assert!((lag1 - (-dt / tau).exp()).abs() < 0.005, "rho {lag1}");
    }

    #[test]
    fn averaged_white_noise_has_the_density_sigma_of_the_output_rate() {
        // 10 fine steps per take: sigma = nd / sqrt(10 dt). Sample std of N
        // normals has relative sigma 1/sqrt(2N) = 0.5 % for N = 20000.
        let (nd, dt, n) = (0.01, 1e-3, 20_000);
        let mut w = AveragedWhite::new(stream(5, 0, 0), nd, dt);
        let x: Vec<f64> = (0..n)
            .map(|_| {
                for _ in 0..10 {
                    w.step();
                }
                w.take()
            })
            .collect();
        let (m, s) = mean_std(&x);
        let want = nd / (10.0 * dt).sqrt();
        assert!(
            (s / want - 1.0).abs() < 5.0 / (2.0 * n as f64).sqrt(),
            "{s} vs {want}"
        );
        assert!(m.abs() < 5.0 * want / (n as f64).sqrt());
        // Holding: a take without steps repeats the value.
        let last = w.take();
        assert_eq!(last, x[n - 1]);
    }
}
