//! The blend's speed measurement (module docs of [`super::blend`], "Speed"):
//! `z = F(phi_s)`, `phi_s = W(atan(v*(wz - b_z)/g))`, with the unknown
//! pitch's noise, the lean lead's prediction `phi - tau*A*(wx - b_x)` and the
//! lean gain's row.

use super::{Blend, LEAN_GAIN_MAX};
use crate::math::{cos, sin};
use crate::roll::kalman::Sparse;
use crate::roll::sample::{CleanSample, INV_G};

impl<const N: usize> Blend<N> {
    /// The speed measurement of one sample: `wz` the yaw rate less its zero
    /// and `b_z`, `v` the speed, `(share, wy_s)` the roll gyro's share of the
    /// pitch rate and the pitch rate it multiplies (both 0 when not learnt),
    /// `(st, ct)` the pitch's sine and cosine, `inv_dt = 1/dt`. Returns the
    /// measured roll `phi_s` (`None` when saturated or past the lean limit)
    /// and whether it was saturated.
    pub(super) fn speed_measurement(
        &mut self,
        c: &CleanSample,
        (wz, v): (f64, f64),
        (share, wy_s): (f64, f64),
        (st, ct): (f64, f64),
        inv_dt: f64,
    ) -> (Option<f64>, bool) {
        let cfg = &self.cfg;
        let kf = &mut self.kf;
        let w = cfg.warping.apply_measurement(v * wz * INV_G, kf.x[0]);
        if w.saturated
            || w.sensitivity.is_nan()
            || w.sensitivity > cfg.max_sensitivity
            || kf.x[0].abs() > self.lean_limit
        {
            return (None, true);
        }
        // The machine's lean from the balance, z = F(phi_s), and
        // F' = 1 + kappa*cos(phi_s), which scales every
        // sensitivity of phi_s (module docs).
        let kap = kf.x[4];
        let (sk, ck) = (sin(w.roll), cos(w.roll));
        let z = w.roll + kap * sk;
        let fp = 1.0 + kap * ck;
        let sm = w.sensitivity * fp;
        let (en, er) = (sm * cfg.speed_noise, cfg.speed_relative * z);
        // Unknown body pitch theta: wz carries sin(theta)*phi_dot, so
        // m is off by v*sin(theta)*phi_dot/g (6 degrees of lean at
        // 50 m/s, 70 deg/s and 3.5 degrees of braking dive).
        // The roll rate, with the pitch term (module docs).
        let rate = c
            .gyro_x
            .map_or(0.0, |w| ct * (w - cfg.zero.x - kf.x[1] - share) + st * wz);
        let ep = sm * v * cfg.pitch_std * rate * INV_G;
        let rc = en * en + er * er + ep * ep;
        // The lean leads the balance of the path by tau
        // (countersteering): phi_s ~ phi - tau*A*(wx - b_x).
        let a = cfg
            .warping
            .lead_amplification(w.sensitivity, v * wz * INV_G)
            * fp;
        let tau = kf.x[3];
        let pred = kf.x[0] - tau * a * rate;
        let hx = if c.gyro_x.is_some() {
            tau * a * ct
        } else {
            0.0
        };
        let hz = sm * v * INV_G
            + if c.gyro_x.is_some() {
                tau * a * st
            } else {
                0.0
            };
        let ht = if self.lead_max.is_some() {
            -a * rate
        } else {
            0.0
        };
        let hk = if cfg.lean_gain_std > 0.0 { -sk } else { 0.0 };
        kf.correct(
            Sparse::pick(
                [0, 1, 2, 3, 4, 8],
                [1.0, hx, hz, ht, hk, 0.0, 0.0, 0.0, hx * wy_s],
            ),
            z - pred,
            rc * inv_dt,
        );
        // A plain projection, as the lead's below: a gain outside
        // the bound is no machine's.
        kf.x[4] = kf.x[4].clamp(-LEAN_GAIN_MAX, LEAN_GAIN_MAX);
        if let Some(max) = self.lead_max {
            // The bound is a plain projection of tau alone (a
            // heuristic: the states correlated with it keep the
            // update that assumed the unclamped value); a lead
            // outside [0, max] is not a rider's.
            kf.x[3] = kf.x[3].clamp(0.0, max);
        }
        (Some(w.roll), false)
    }
}
