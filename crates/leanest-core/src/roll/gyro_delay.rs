//! The gyros' own low-pass filter delay, and the blend's compensation of
//! it ([`BlendConfig::gyro_delay`](super::BlendConfig::gyro_delay)).
//!
//! **The delay.** An IMU's digital low-pass `H(s)` of unit DC gain passes a
//! slow rate `r` as `H(s) ~ 1 - d s + O(s^2)`, i.e. late by its
//! low-frequency group delay `d = -dH/ds(0)` (the slope of the phase at 0,
//! `-sum(1/p_k)` over the poles): `1/wc` for a first-order and `sqrt(2)/wc`
//! for a second-order Butterworth, `wc = 2 pi fc` ([`lowpass_delay`]:
//! 22.5 ms at 10 Hz, 9.0 ms at 25 Hz). Against a pure delay the
//! Butterworth's phase is `-w d (1 + (w/wc)^2/3 + ...)`, 0.1 % off for a
//! 0.5 Hz slalom through a 10 Hz filter.
//!
//! **Which terms see it.** All three gyros share one filter, so every rate
//! the blend uses is the rate `d` ago: the roll gyro it integrates (the HF
//! path), the yaw rate of the balance `v wz/g` and the ratio `wy/wz`
//! (both LF measurements), and the pitch and yaw rates of the grade
//! filter's HF part. The wheel speed `v` is not late, but it changes by
//! `d dv/dt` only (0.2 m/s in a 10 m/s^2 stop at 22.5 ms). So the whole
//! filter runs in the gyros' time frame: its state is the roll at `t - d`,
//! the learnt lean lead is the rider's (balance and state are both late
//! by `d`), and nothing the gyros measure tells `d` (every gyro is late
//! alike). Only the output is moved.
//!
//! **The compensation.** With `phi_f = phi(t - d)` the state's roll and
//! `y` the filtered roll rate (`wx - b_x - s_x wy`, itself late),
//!
//! ```text
//! phi(t) ~ phi_f + d*y
//! ```
//!
//! is the first-order Taylor step. From rest,
//! `phi - phi_f = L^-1[(1 - H(s))/s R(s)]`, and for the second-order
//! Butterworth `(1 - H)/s = d - s/wc^2 + O(s^2)`, so
//! `phi - phi_f = d r - r'/wc^2 + ...`; with `y = r - d r' + ...` the
//! advanced output is off by `(d^2 - 1/wc^2) r' = (d^2/2) phi''` (since
//! `d^2 = 2/wc^2`): second order, 0.02 deg for a 0.4 rad, 1.8 rad/s weave
//! at 22.5 ms, against the first-order `d phi'` = 0.93 deg without it.
//! Told a delay `d0` when the gyro's is `d`, the error is `(d - d0) phi'`
//! to first order: a population-typical `d0` halves the spread, it does
//! not remove it.
//!
//! **The integration's half sample.** The filter integrates with the
//! newest sample, `phi_k = phi_(k-1) + dt*y_k` (`super::kalman`), and by
//! Euler-Maclaurin `sum_j dt*y_j = int_0^t y + (dt/2)*y + (dt^2/12)*y' + ...`
//! (from rest): the right-endpoint rule leads by half a sample. So the
//! state is the roll at `t - d + dt/2`, and the advance is (for an
//! uneven clock the sum leads by `sum (dt_j^2/2) y'_j`, i.e. `dt` below is
//! `<dt^2>/<dt>` over the last samples, which the blend keeps)
//!
//! ```text
//! phi(t) ~ phi_k + max(d - dt/2, 0)*y_k,
//! ```
//!
//! off by `(d^2/2 - dt^2/12) phi''` when `d >= dt/2`. Measured before this
//! term (tune, `blend_population --per-draw --gyro-delay-truth`, the slope
//! of the error on the true roll rate): told the true `d`, the slalom's
//! tactical and phone draws went from a lag of -0.0 and -0.7 ms to -4.5
//! and -6.4 ms, i.e. `dt/2` = 5 ms too far at 100 Hz; with the half sample
//! off, the slalom's automotive draws' mean RMSE goes 0.52 -> 0.33 deg
//! told the true `d` (0.36 with the plain advance `d*y_k`), and the phone
//! and tactical draws' mean stays at 0.98 and 0.22, as without any advance
//! (1.00 and 0.27 with the plain one). A datasheet's delay is from the
//! motion to the sample's time stamp (a decimating filter's averaging
//! included), so the half sample is the integration's alone, on any IMU.
//! A delay under half a sample is left alone (the retard it would take,
//! under `dt/2`, is not applied, so that a given `d` never moves the
//! output back and `d` = 0 is the uncompensated filter exactly).
//!
//! **Why it is an input.** The only channels not filtered with the gyros
//! are the wheel speed (late by its own counting) and the accelerometers
//! (their own bandwidth; in a balanced turn the lateral one reads about
//! 0), so a per-ride estimate would need the accelerometer's roll
//! acceleration term against the gyro's derivative, whose delays differ by
//! the two filters' settings; not built. The datasheet gives `d` for each
//! filter setting.

/// Low-frequency group delay of a Butterworth low-pass of cut-off `fc_hz`
/// and order 1 or 2, s: `1/(2 pi fc)` and `sqrt(2)/(2 pi fc)` (the slope of
/// the phase at 0, `-sum(1/p_k)` over the poles `p_k`). 0 for any other
/// order or a cut-off that is not positive and finite.
pub fn lowpass_delay(fc_hz: f64, order: u32) -> f64 {
    if !(fc_hz.is_finite() && fc_hz > 0.0) {
        return 0.0;
    }
    let wc = 2.0 * core::f64::consts::PI * fc_hz;
    match order {
        1 => 1.0 / wc,
        2 => core::f64::consts::SQRT_2 / wc,
        _ => 0.0,
    }
}

/// The roll now from the filter's roll `roll_f`, integrated with the
/// newest sample of (mean) step `dt` from gyros late by `d` s, and the late roll
/// rate `rate` (bias and share removed): `roll_f + max(d - dt/2, 0)*rate`
/// (module docs). `roll_f` itself without a rate, or when `d` or `dt` is
/// not finite or `d` not positive (an unvalidated setting changes nothing).
pub fn advance(roll_f: f64, rate: Option<f64>, d: f64, dt: f64) -> f64 {
    match rate {
        Some(r) if d > 0.0 && d.is_finite() && dt.is_finite() && r.is_finite() => {
            roll_f + (d - 0.5 * dt).max(0.0) * r
        }
        _ => roll_f,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{cos, sin};
    use crate::roll::{BlendConfig, BlendedRoll, ImuSample, RollEstimator};
    use core::f64::consts::PI;

    /// The worst errors after 1 s of [`weave`]'s output (the filter's
    /// transient decays as `exp(-wc t/sqrt(2))`, 1e-19 by then).
    #[derive(Default)]
    struct Worst {
        /// `|phi - phi_f|`, the exact integral of the late rate.
        late: f64,
        /// `|phi - advance(phi_f, y, d, 0)|`.
        advanced: f64,
        /// `|phi - advance(phi_r, y_k, d, dt)|`, `phi_r` the newest-sample
        /// sum of the rate sampled every `dt` = 0.01 s.
        sampled: f64,
        /// The same advanced by `d`, the half sample left in.
        sampled_by_d: f64,
    }

    /// A weave `phi = a (1 - cos(w t))` from rest, its rate through a
    /// second-order Butterworth of cut-off `fc` (`y'' = wc^2 (r - y) -
    /// sqrt(2) wc y'`, RK4 at `h` = 1e-4 s), integrated to `phi_f`.
    fn weave(a: f64, w: f64, fc: f64, d: f64) -> Worst {
        let wc = 2.0 * core::f64::consts::PI * fc;
        let s2 = core::f64::consts::SQRT_2;
        let (h, dt) = (1e-4, 0.01);
        let r = |t: f64| a * w * sin(w * t);
        // State (y, y', phi_f).
        let f = |t: f64, x: [f64; 3]| [x[1], wc * wc * (r(t) - x[0]) - s2 * wc * x[1], x[0]];
        let mut x = [0.0; 3];
        let mut rect = 0.0;
        let mut o = Worst::default();
        for k in 0..60_000 {
            let t = k as f64 * h;
            let add = |x: [f64; 3], k: [f64; 3], c: f64| {
                [x[0] + c * k[0], x[1] + c * k[1], x[2] + c * k[2]]
            };
            let k1 = f(t, x);
            let k2 = f(t + 0.5 * h, add(x, k1, 0.5 * h));
            let k3 = f(t + 0.5 * h, add(x, k2, 0.5 * h));
            let k4 = f(t + h, add(x, k3, h));
            for i in 0..3 {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            let t = (k + 1) as f64 * h;
            let sample = (k + 1) % 100 == 0;
            if sample {
                rect += dt * x[0];
            }
            if t > 1.0 {
                let phi = a * (1.0 - cos(w * t));
                o.late = o.late.max((phi - x[2]).abs());
                o.advanced = o
                    .advanced
                    .max((phi - advance(x[2], Some(x[0]), d, 0.0)).abs());
                if sample {
                    let e = phi - advance(rect, Some(x[0]), d, dt);
                    o.sampled = o.sampled.max(e.abs());
                    let e = phi - advance(rect, Some(x[0]), d, 0.0);
                    o.sampled_by_d = o.sampled_by_d.max(e.abs());
                }
            }
        }
        o
    }

    #[test]
    fn the_advance_leaves_the_second_order_term_of_a_butterworth() {
        // 10 Hz, second order: d = 22.5 ms. The late roll is off by
        // d*phi' (peak d a w = 0.0162 rad) up to the relative
        // O((w/wc)^2) = 1e-4 of the next term; advanced, by
        // (d^2/2)*phi'' (peak d^2/2 a w^2 = 3.3e-4 rad) up to the relative
        // O(w d) = 0.04 of the third-order term.
        let (a, w, fc) = (0.4, 1.8, 10.0);
        let d = lowpass_delay(fc, 2);
        let o = weave(a, w, fc, d);
        let first = d * a * w;
        let second = 0.5 * d * d * a * w * w;
        assert!(
            (o.late / first - 1.0).abs() < 0.02,
            "late {} vs {first}",
            o.late
        );
        assert!(
            (o.advanced / second - 1.0).abs() < 0.1,
            "advanced {} vs {second}",
            o.advanced
        );
        // Sampled at 100 Hz and summed with the newest sample: the half
        // sample taken off leaves (d^2/2 - dt^2/12)*phi'' (2.45e-4 over
        // a w^2), advancing by d alone leaves (dt/2)*phi' (3.6e-3 rad).
        let dt = 0.01;
        let sampled = (0.5 * d * d - dt * dt / 12.0) * a * w * w;
        assert!(
            (o.sampled / sampled - 1.0).abs() < 0.1,
            "sampled {} vs {sampled}",
            o.sampled
        );
        let half = 0.5 * dt * a * w;
        assert!(
            (o.sampled_by_d / half - 1.0).abs() < 0.1,
            "by d {} vs {half}",
            o.sampled_by_d
        );
        // A wrong delay leaves (d - d0)*phi' to first order: half of it.
        let o = weave(a, w, fc, 0.5 * d);
        assert!(
            (o.advanced / (0.5 * first) - 1.0).abs() < 0.05,
            "{}",
            o.advanced
        );
    }

    #[test]
    fn no_advance_without_a_rate_or_a_delay() {
        assert_eq!(advance(0.3, None, 0.02, 0.01), 0.3);
        for d in [0.0, -0.01, f64::NAN, f64::INFINITY] {
            assert_eq!(advance(0.3, Some(1.0), d, 0.01), 0.3);
        }
        assert_eq!(advance(0.3, Some(f64::NAN), 0.02, 0.01), 0.3);
        assert_eq!(advance(0.3, Some(1.0), 0.02, f64::NAN), 0.3);
        // Less the half sample: 0.01 - 0.004 at 125 Hz.
        assert!((advance(0.3, Some(2.0), 0.01, 0.008) - 0.312).abs() < 1e-15);
        // Under half a sample: no retard.
        assert_eq!(advance(0.3, Some(2.0), 0.004, 0.01), 0.3);
    }

    #[test]
    fn blend_advances_its_roll_by_the_gyro_delay() {
        // The roll gyro alone (nothing else to pull the state), `late` s
        // behind the motion, summed with the newest sample at dt = 0.01 s:
        // the filter's roll is phi(t - late + dt/2) (roll::gyro_delay), off
        // by about (late - dt/2)*phi' (0.72 deg here for a 10 Hz
        // second-order filter's 22.5 ms); advancing by the delay less the
        // half sample leaves (d^2/2 - dt^2/12)*phi'' (0.02 deg).
        let d = lowpass_delay(10.0, 2);
        assert!((d - 0.0225).abs() < 1e-4, "{d}");
        assert!((lowpass_delay(10.0, 1) - 1.0 / (20.0 * PI)).abs() < 1e-15);
        for (fc, order) in [(0.0, 2), (f64::NAN, 1), (10.0, 3)] {
            assert_eq!(lowpass_delay(fc, order), 0.0);
        }
        let (a, w, dt) = (0.4, 1.8, 0.01);
        let late = weave_worst(d, 0.0, &[dt], None);
        let advanced = weave_worst(d, d, &[dt], None);
        assert!(late > 0.95 * (d - 0.5 * dt) * a * w, "late {late}");
        assert!(advanced < 0.05 * late, "advanced {advanced} vs late {late}");
    }

    /// Worst error after the first second of the roll gyro alone on
    /// `phi = a (1 - cos(w t))` (a = 0.4 rad, w = 1.8 rad/s), read `late` s
    /// late, with the steps `dts` cycled and the sample `repeat` (if any)
    /// sent twice, the second time with `dt` 0 (a repeated stamp).
    fn weave_worst(late: f64, delay: f64, dts: &[f64], repeat: Option<usize>) -> f64 {
        let (a, w) = (0.4, 1.8);
        let mut est = BlendedRoll::new(BlendConfig {
            gyro_delay: delay,
            ..Default::default()
        });
        let (mut t, mut worst) = (0.0, 0.0_f64);
        for k in 0..2000 {
            let dt = dts[k % dts.len()];
            t += dt;
            let sample = ImuSample {
                dt,
                gyro_x: if t >= late {
                    a * w * sin(w * (t - late))
                } else {
                    0.0
                },
                ..Default::default()
            };
            let first = est.update(&sample).roll;
            if repeat == Some(k) {
                let again = est.update(&ImuSample { dt: 0.0, ..sample }).roll;
                // Nothing was integrated: the same stamp, the same roll.
                assert!((again - first).abs() < 1e-15, "{first} -> {again}");
            }
            if t > 1.0 {
                worst = worst.max((first - a * (1.0 - cos(w * t))).abs());
            }
        }
        worst
    }

    #[test]
    fn a_repeated_stamp_or_a_jittery_clock_moves_no_advanced_roll() {
        let d = lowpass_delay(10.0, 2);
        // A repeated stamp: the same roll both times (checked inside).
        let steady = weave_worst(d, d, &[0.01], Some(1500));
        // Steps alternating 5 and 15 ms (a 10 ms mean): advancing by half of
        // each step instead of half their mean would add (0.005/2)*a*w =
        // 0.10 deg of chatter, over five times what the advance leaves.
        let late = weave_worst(d, 0.0, &[0.005, 0.015], None);
        let jittery = weave_worst(d, d, &[0.005, 0.015], None);
        assert!(late > 0.9 * (d - 0.005) * 0.4 * 1.8, "late {late}");
        assert!(jittery < 0.05 * late, "jittery {jittery} vs late {late}");
        assert!(steady < 0.05 * late, "steady {steady}");
    }
}
