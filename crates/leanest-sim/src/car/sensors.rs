//! The car's virtual sensors: four wheel speeds, the drive torque, two
//! accelerometers and two gyros, each with bandwidth, scale error, bias,
//! white noise and an ADC, deterministic from the seed.
//!
//! Reading `y = adc(scale * lowpass(x) + bias + sigma * w)`, `w ~ N(0, 1)`
//! per output sample, `scale = 1 + U(-scale_max, scale_max)`,
//! `bias = U(-bias_max, bias_max)` drawn once per ride. Defaults, per class:
//!
//! | channel | noise | bias | scale | range, bits | bandwidth |
//! |---|---|---|---|---|---|
//! | wheel speed | 0.03 rad/s | 0 | 0.2 % (tyre radius tolerance) | 500 rad/s, 16 | 20 Hz |
//! | drive torque | 5 N m | 10 N m | 2 % | 10 kN m, 16 | 20 Hz |
//! | accelerometer | 0.01 m/s^2 | 0.05 m/s^2 | 1 % | 20 m/s^2, 16 | 20 Hz |
//! | gyro | 0.002 rad/s | 0.01 rad/s | 1 % | 2.5 rad/s, 16 | 20 Hz |
//!
//! ESC-cluster grade inertial sensors; the torque is the engine controller's
//! estimate through the driveline plus brake pressure times gain, hence
//! its percent-level errors. Wheel-speed dropouts (sensor reads 0, as an
//! ABS channel does when the signal is lost) at `dropout_rate` per wheel per
//! second, each `dropout_time` long; none by default.

use super::dynamics::CarState;
use super::error::CarConfigError;
use crate::sensors::adc::Adc;
use crate::sensors::lowpass::LowPass2;
use crate::sensors::noise::{normal, stream, uniform_sym};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Error model of one channel (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelConfig {
    /// White-noise standard deviation per output sample.
    pub noise: f64,
    /// Largest constant bias.
    pub bias_max: f64,
    /// Largest relative scale error.
    pub scale_max: f64,
    /// ADC full scale (+-).
    pub range: f64,
    /// ADC bits.
    pub bits: u32,
    /// Bandwidth (second-order Butterworth), Hz; 0 = none.
    pub bandwidth: f64,
}

/// Every channel's error model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarSensorConfig {
    /// Wheel speeds, rad/s.
    pub wheel: ChannelConfig,
    /// Drive torque, N m.
    pub torque: ChannelConfig,
    /// Accelerometers, m/s^2.
    pub accel: ChannelConfig,
    /// Gyros, rad/s.
    pub gyro: ChannelConfig,
    /// Wheel-speed dropouts per wheel per second.
    pub dropout_rate: f64,
    /// Length of one dropout, s.
    pub dropout_time: f64,
}

impl Default for CarSensorConfig {
    fn default() -> Self {
        let ch = |noise, bias_max, scale_max, range, bits| ChannelConfig {
            noise,
            bias_max,
            scale_max,
            range,
            bits,
            bandwidth: 20.0,
        };
        CarSensorConfig {
            wheel: ch(0.03, 0.0, 0.002, 500.0, 16),
            torque: ch(5.0, 10.0, 0.02, 10_000.0, 16),
            accel: ch(0.01, 0.05, 0.01, 20.0, 16),
            gyro: ch(0.002, 0.01, 0.01, 2.5, 16),
            dropout_rate: 0.0,
            dropout_time: 0.5,
        }
    }
}

impl CarSensorConfig {
    /// Ideal sensors (no error at all, no ADC): for physics tests.
    pub fn ideal() -> Self {
        let ch = ChannelConfig {
            noise: 0.0,
            bias_max: 0.0,
            scale_max: 0.0,
            range: 0.0,
            bits: 0,
            bandwidth: 0.0,
        };
        CarSensorConfig {
            wheel: ch,
            torque: ch,
            accel: ch,
            gyro: ch,
            dropout_rate: 0.0,
            dropout_time: 0.0,
        }
    }

    /// Check ranges against the fine step `dt`.
    pub fn check(&self, dt: f64) -> Result<(), CarConfigError> {
        for (channel, c) in [
            ("wheel", self.wheel),
            ("torque", self.torque),
            ("accel", self.accel),
            ("gyro", self.gyro),
        ] {
            let ok = [c.noise, c.bias_max, c.scale_max, c.range, c.bandwidth]
                .iter()
                .all(|v| v.is_finite() && *v >= 0.0);
            if !ok {
                return Err(CarConfigError::SensorValue { channel });
            }
            if c.bits != 0 && !(2..=32).contains(&c.bits) {
                return Err(CarConfigError::SensorBits {
                    channel,
                    bits: c.bits,
                });
            }
            if c.bits != 0 && c.range == 0.0 {
                return Err(CarConfigError::SensorRange { channel });
            }
            if c.bandwidth * dt >= 0.5 {
                return Err(CarConfigError::SensorBandwidth {
                    channel,
                    bandwidth: c.bandwidth,
                    limit: 0.5 / dt,
                });
            }
        }
        for (name, value) in [
            ("sensors.dropout_rate", self.dropout_rate),
            ("sensors.dropout_time", self.dropout_time),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(CarConfigError::Negative { name, value });
            }
        }
        Ok(())
    }
}

#[derive(Debug, Clone)]
struct Channel {
    lp: LowPass2,
    adc: Option<Adc>,
    scale: f64,
    bias: f64,
    noise: f64,
    rng: ChaCha8Rng,
}

impl Channel {
    fn new(c: &ChannelConfig, seed: u64, id: u32, dt: f64) -> Self {
        let mut cal = stream(seed, 0x00CA_0000 | id, 0);
        Channel {
            lp: LowPass2::new(c.bandwidth, dt),
            adc: (c.bits != 0).then(|| Adc::new(c.range, c.bits)),
            scale: 1.0 + uniform_sym(&mut cal, c.scale_max),
            bias: uniform_sym(&mut cal, c.bias_max),
            noise: c.noise,
            rng: stream(seed, 0x00CA_0000 | id, 1),
        }
    }
    fn step(&mut self, x: f64) {
        self.lp.update(x);
    }
    fn read(&mut self) -> f64 {
        let x = self.lp.output().unwrap_or(0.0);
        let w = if self.noise > 0.0 {
            normal(&mut self.rng)
        } else {
            0.0
        };
        let y = self.scale * x + self.bias + self.noise * w;
        self.adc.map_or(y, |a| a.convert(y))
    }
}

/// What the sensors measure at one instant (true values).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CarTruthSignals {
    /// Wheel speeds, rad/s.
    pub omega: [f64; 4],
    /// Total wheel torque, N m.
    pub torque: f64,
    /// Specific force, body x, m/s^2.
    pub acc_x: f64,
    /// Specific force, body y, m/s^2.
    pub acc_y: f64,
    /// Roll rate, rad/s.
    pub gyro_x: f64,
    /// Yaw rate, rad/s.
    pub gyro_z: f64,
}

/// One reading of every channel: wheels FL..RR, torque, acc_x, acc_y, gyro_x, gyro_z.
pub type CarReading = [f64; 9];

/// The sensor suite.
#[derive(Debug, Clone)]
pub struct CarSensors {
    ch: Vec<Channel>,
    dropout_p: f64,
    dropout_time: f64,
    dropout_until: [f64; 4],
    fault_rng: ChaCha8Rng,
}

impl CarSensors {
    /// Sensors on fine step `dt`, read every `out_dt`.
    pub fn new(cfg: &CarSensorConfig, seed: u64, dt: f64, out_dt: f64) -> Self {
        let mut ch = Vec::with_capacity(9);
        for i in 0..4 {
            ch.push(Channel::new(&cfg.wheel, seed, i, dt));
        }
        ch.push(Channel::new(&cfg.torque, seed, 4, dt));
        ch.push(Channel::new(&cfg.accel, seed, 5, dt));
        ch.push(Channel::new(&cfg.accel, seed, 6, dt));
        ch.push(Channel::new(&cfg.gyro, seed, 7, dt));
        ch.push(Channel::new(&cfg.gyro, seed, 8, dt));
        CarSensors {
            ch,
            dropout_p: cfg.dropout_rate * out_dt,
            dropout_time: cfg.dropout_time,
            dropout_until: [f64::NEG_INFINITY; 4],
            fault_rng: stream(seed, 0x00CA_00FF, 0),
        }
    }

    /// Feed the true signals of one fine step.
    pub fn step(&mut self, x: &CarTruthSignals) {
        let v = [
            x.omega[0], x.omega[1], x.omega[2], x.omega[3], x.torque, x.acc_x, x.acc_y, x.gyro_x,
            x.gyro_z,
        ];
        for (c, v) in self.ch.iter_mut().zip(v) {
            c.step(v);
        }
    }

    /// Read every channel at time `t`.
    pub fn read(&mut self, t: f64) -> CarReading {
        let mut out = [0.0; 9];
        for (o, c) in out.iter_mut().zip(self.ch.iter_mut()) {
            *o = c.read();
        }
        for (w, until) in self.dropout_until.iter_mut().enumerate() {
            if self.dropout_p > 0.0 && *until < t && self.fault_rng.random::<f64>() < self.dropout_p
            {
                *until = t + self.dropout_time;
            }
            if t < *until {
                out[w] = 0.0;
            }
        }
        out
    }
}

/// Truth signals from the state (module docs of [`super::dynamics`]).
pub fn truth_signals(x: &CarState, acc_x: f64, acc_y: f64, p: f64, r: f64) -> CarTruthSignals {
    CarTruthSignals {
        omega: x.omega,
        torque: x.torque.iter().sum(),
        acc_x,
        acc_y,
        gyro_x: p,
        gyro_z: r,
    }
}
