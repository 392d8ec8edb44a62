//! Whole-estimator tests on exact synthetic rides.

use super::synth::{self, run, Biases, PHI};
use super::*;
use crate::math::{cos, exp, sin};
use core::f64::consts::PI;

const DEG: f64 = PI / 180.0;
const NONE: Biases = [0.0; 5];

fn split_cfg(zero: GyroZero) -> SplitConfig {
    SplitConfig {
        zero,
        tracker: None,
        ..Default::default()
    }
}

#[test]
fn speed_and_gyro_methods_are_exact_on_a_steady_turn() {
    for m in [synth::steady_turn as synth::Motion, synth::steady_left_turn] {
        let mut s = SpeedRoll::new(split_cfg(GyroZero::default()), WarpingFunction::Ideal);
        // 200 s: the LF transients from the upright start decay as
        // exp(-2 pi fc t) = 1e-82; the HF part of a constant is zero.
        let (e, last) = run(&mut s, m, 0.01, 20_000, 150.0, NONE);
        assert!(e < 1e-9, "speed {e}");
        assert!(last.valid && !last.saturated);
        for mode in [GyroLfMode::Switching, GyroLfMode::LeastSquares] {
            let mut g = GyroRoll::new(split_cfg(GyroZero::default()), mode);
            let (e, _) = run(&mut g, m, 0.01, 20_000, 150.0, NONE);
            assert!(e < 1e-9, "gyro {mode:?} {e}");
        }
    }
}

#[test]
fn constant_roll_bias_leaves_the_hf_bound_and_naive_drifts() {
    // Unknown roll-gyro bias b on a straight: split error -> b*T*a/(1-a).
    let (b, dt, fc) = (1.0 * DEG, 0.01, 0.15);
    let mut s = SpeedRoll::new(split_cfg(GyroZero::default()), WarpingFunction::Ideal);
    let (_, last) = run(
        &mut s,
        synth::straight,
        dt,
        20_000,
        0.0,
        [b, 0.0, 0.0, 0.0, 0.0],
    );
    let a = exp(-2.0 * PI * fc * dt);
    assert!((last.roll - b * dt * a / (1.0 - a)).abs() < 1e-9);
    let mut n = crate::ahrs::NaiveIntegration::new(0.0);
    let (_, drift) = run(
        &mut n,
        synth::straight,
        dt,
        20_000,
        0.0,
        [b, 0.0, 0.0, 0.0, 0.0],
    );
    // 200 s of integration: b*200 s = 200 degrees, wrapped.
    assert!((drift.roll - crate::kinematics::wrap_pi(b * 200.0)).abs() < 1e-6);
}

#[test]
fn calibrated_bias_leaves_no_error() {
    let b: Biases = [0.02, 0.01, -0.015, 0.01, 0.012];
    let zero = GyroZero {
        x: b[0],
        y: b[1],
        z: b[2],
        y45: b[3],
        z45: b[4],
    };
    let mut g = GyroRoll::new(split_cfg(zero), GyroLfMode::LeastSquares);
    let (e, _) = run(&mut g, synth::steady_turn, 0.01, 20_000, 150.0, b);
    assert!(e < 1e-9, "{e}");
}

#[test]
fn hf_follows_a_fast_roll_sinusoid_with_the_predicted_gain() {
    // Straight with a 2 Hz, 5-degree roll oscillation and no yaw: the LF is 0
    // and the total is the HF transfer T*a/(1 - a e^{-jwT}) times jw.
    fn wobble(
        t: f64,
    ) -> (
        kinematics::Attitude,
        kinematics::AttitudeRates,
        f64,
        kinematics::Ned,
    ) {
        let w = 2.0 * PI * 2.0;
        (
            kinematics::Attitude {
                roll: 5.0 * DEG * sin(w * t),
                ..Default::default()
            },
            kinematics::AttitudeRates {
                roll: 5.0 * DEG * w * cos(w * t),
                ..Default::default()
            },
            synth::V,
            Default::default(),
        )
    }
    use crate::kinematics;
    let mut s = SpeedRoll::new(split_cfg(GyroZero::default()), WarpingFunction::Ideal);
    let (e, _) = run(&mut s, wobble, 0.002, 50_000, 60.0, NONE);
    // Error phasor A*(jw*H - 1), H = T*a/(1 - a*e^{-jwT}) (rectangle-rule
    // leaky integrator): ~ wc/w = 7.5 % of 5 degrees plus the half-sample
    // lead wT/2 of forward summation.
    let (w, dt) = (4.0 * PI, 0.002);
    let a = exp(-2.0 * PI * 0.15 * dt);
    let (dr, di) = (1.0 - a * cos(w * dt), a * sin(w * dt));
    let den = dr * dr + di * di;
    let (hr, hi) = (dt * a * dr / den, -dt * a * di / den);
    // jw*(hr + j hi) - 1 = (-w hi - 1) + j w hr
    let want = 5.0 * DEG * crate::math::hypot(-w * hi - 1.0, w * hr);
    assert!((e - want).abs() < 1e-3 * want, "{e} vs {want}");
}

#[test]
fn blend_converges_on_a_steady_turn_with_one_degree_per_second_biases() {
    let b: Biases = [1.0 * DEG, 0.0, 1.0 * DEG, 0.0, 0.0];
    for m in [synth::steady_turn as synth::Motion, synth::steady_left_turn] {
        // A thin disc, told so: in one steady turn with no straight a yaw
        // bias moves the speed reading by S_m*v*b_z/g and a lean gain by
        // kappa*sin(phi_s), both constants, so the two cannot be told
        // apart there (straights and turns both ways separate them).
        let mut f = BlendedRoll::new(BlendConfig {
            lean_gain_std: 0.0,
            ..Default::default()
        });
        let (e, last) = run(&mut f, m, 0.01, 30_000, 200.0, b);
        assert!(e < 0.05 * DEG, "roll error {} deg", e / DEG);
        assert!((last.bias_x.unwrap() - b[0]).abs() < 0.01 * DEG);
        assert!((last.bias_z.unwrap() - b[2]).abs() < 0.05 * DEG);
        assert!(last.valid);
    }
}

#[test]
fn blend_survives_speed_saturation_at_extreme_lean() {
    // Fat tyre (k = 0.09/0.51): lean ramps over 20 s to a thin-disc 55
    // degrees, a true 63.3, past the 61-degree peak of v*wz/g. Past the peak
    // the speed method reads a smaller lean; the filter must drop it there
    // and ride on the gyro method.
    fn extreme(
        t: f64,
    ) -> (
        kinematics::Attitude,
        kinematics::AttitudeRates,
        f64,
        kinematics::Ned,
    ) {
        let k = 0.09 / 0.51;
        let (r, dr) = if t < 20.0 {
            (t / 20.0, 1.0 / 20.0)
        } else {
            (1.0, 0.0)
        };
        let phi0 = 55.0 * DEG * r;
        let phi = phi0 + crate::math::asin(k * sin(phi0));
        let dphi = (1.0 + k * cos(phi0) / crate::math::sqrt(1.0 - k * k * sin(phi0) * sin(phi0)))
            * 55.0
            * DEG
            * dr;
        let om = 1.2;
        let v = crate::G * crate::math::tan(phi0) / om;
        let c0 = cos(phi0);
        let dv = crate::G * 55.0 * DEG * dr / (c0 * c0 * om);
        (
            kinematics::Attitude {
                yaw: om * t,
                roll: phi,
                pitch: 0.0,
            },
            kinematics::AttitudeRates {
                yaw: om,
                roll: dphi,
                pitch: 0.0,
            },
            v,
            // The path's acceleration: dv/dt along it, v*om across it.
            kinematics::Ned {
                n: dv * cos(om * t) - v * om * sin(om * t),
                e: dv * sin(om * t) + v * om * cos(om * t),
                d: 0.0,
            },
        )
    }
    use crate::kinematics;
    let tyre = TyreGeometry::new(0.09, 0.6).unwrap();
    let cfg = BlendConfig {
        warping: WarpingFunction::Tyre(tyre),
        ..Default::default()
    };
    let mut f = BlendedRoll::new(cfg);
    let (e, last) = run(&mut f, extreme, 0.01, 12_000, 60.0, NONE);
    assert!(last.saturated);
    assert!(e < 0.1 * DEG, "{}", e / DEG);
}

#[test]
fn blend_rides_through_a_braking_dive_on_a_straight() {
    // Straight, upright, pitch oscillating +-3 degrees at 1 Hz (dive and
    // rebound): wy = theta_dot up to 0.33 rad/s with wz = 0.
    fn dive(
        t: f64,
    ) -> (
        kinematics::Attitude,
        kinematics::AttitudeRates,
        f64,
        kinematics::Ned,
    ) {
        let w = 2.0 * PI;
        (
            kinematics::Attitude {
                pitch: 3.0 * DEG * sin(w * t),
                ..Default::default()
            },
            kinematics::AttitudeRates {
                pitch: 3.0 * DEG * w * cos(w * t),
                ..Default::default()
            },
            synth::V,
            Default::default(),
        )
    }
    use crate::kinematics;
    let mut f = BlendedRoll::new(BlendConfig::default());
    let (e, _) = run(&mut f, dive, 0.01, 6_000, 10.0, NONE);
    assert!(e < 0.5 * DEG, "{}", e / DEG);
    let _ = PHI;
}

#[test]
fn estimators_are_deterministic() {
    let mut a = BlendedRoll::new(BlendConfig::default());
    let mut b = BlendedRoll::new(BlendConfig::default());
    let (_, x) = run(&mut a, synth::steady_turn, 0.01, 3000, 0.0, [0.01; 5]);
    let (_, y) = run(&mut b, synth::steady_turn, 0.01, 3000, 0.0, [0.01; 5]);
    assert_eq!(x, y);
}

/// Every estimator through a hostile stream: NaN, infinities, zeros, huge
/// values, dt = 0, negative dt and gaps, mixed with real samples.
pub(crate) fn fuzz<E: RollEstimator>(e: &mut E) {
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let pick = |r: u64| -> f64 {
        match r % 9 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1e300,
            3 => 0.0,
            4 => 1e-320,
            5 => 50.0,
            _ => ((r >> 8) % 2000) as f64 / 1000.0 - 1.0,
        }
    };
    for k in 0..20_000 {
        let (mut s, _) = synth::sample(synth::steady_turn, k as f64 * 0.01, 0.01, [0.0; 5]);
        let r = next();
        if r % 3 == 0 {
            s.gyro_x = pick(next());
            s.gyro_y = (r % 5 != 0).then(|| pick(next()));
            s.gyro_z = (r % 7 != 0).then(|| pick(next()));
            s.gyro_y45 = Some(pick(next()));
            s.gyro_z45 = (r % 11 != 0).then(|| pick(next()));
            s.speed = (r % 13 != 0).then(|| pick(next()) * 40.0);
            s.dt = match next() % 6 {
                0 => 0.0,
                1 => -0.01,
                2 => 30.0,
                3 => f64::NAN,
                _ => 0.01,
            };
        }
        let out = e.update(&s);
        assert!(out.roll.is_finite(), "{} at {k}", e.name());
        for v in [
            out.roll_hf,
            out.roll_lf,
            out.roll_lf_speed,
            out.roll_lf_gyro,
            out.bias_x,
            out.bias_z,
            out.roll_std,
        ]
        .into_iter()
        .flatten()
        {
            assert!(v.is_finite(), "{} internal at {k}", e.name());
        }
    }
}

#[test]
fn every_roll_estimator_survives_a_fuzzed_stream() {
    let tyre = TyreGeometry::new(0.09, 0.6).unwrap();
    fuzz(&mut SpeedRoll::new(
        SplitConfig::default(),
        WarpingFunction::Ideal,
    ));
    fuzz(&mut SpeedRoll::new(
        SplitConfig::default(),
        WarpingFunction::Tyre(tyre),
    ));
    fuzz(&mut GyroRoll::new(
        SplitConfig::default(),
        GyroLfMode::Switching,
    ));
    fuzz(&mut GyroRoll::new(
        SplitConfig::default(),
        GyroLfMode::LeastSquares,
    ));
    fuzz(&mut BlendedRoll::new(BlendConfig::default()));
    fuzz(&mut BlendedRoll::new(BlendConfig {
        warping: WarpingFunction::Tyre(tyre),
        ..Default::default()
    }));
}

/// Steady right helix on a 10-degree climb at 40 degrees of lean: body pitch
/// `theta = asin(sin(beta)/cos(phi))` (the nose climbs by `cos(phi)*sin(theta)`
/// in this order) and balance `tan(phi) = v*Omega*cos(theta)/g`.
fn helix(
    t: f64,
) -> (
    kinematics::Attitude,
    kinematics::AttitudeRates,
    f64,
    kinematics::Ned,
) {
    let beta = 10.0 * DEG;
    let theta = crate::math::asin(sin(beta) / cos(PHI));
    let om = crate::G * crate::math::tan(PHI) / (synth::V * cos(theta));
    (
        kinematics::Attitude {
            yaw: om * t,
            roll: PHI,
            pitch: theta,
        },
        kinematics::AttitudeRates {
            yaw: om,
            ..Default::default()
        },
        synth::V,
        Default::default(),
    )
}
use crate::kinematics;

#[test]
fn on_a_slope_speed_method_is_exact_and_gyro_method_reads_tan_over_cos() {
    // Derived in speed_lf / gyro_lf: v*wz/g = sin(phi) exactly on any slope;
    // wy/wz = tan(phi)/cos(theta).
    let mut s = SpeedRoll::new(split_cfg(GyroZero::default()), WarpingFunction::Ideal);
    let (_, last) = run(&mut s, helix, 0.01, 20_000, 150.0, NONE);
    assert!(
        (last.roll_lf.unwrap() - PHI).abs() < 1e-9,
        "speed LF on slope"
    );
    // The HF part is not: with phi_dot = 0 the roll gyro reads
    // wx = -sin(theta)*cos(phi)*psi_dot = -sin(beta)*psi_dot, a constant the
    // leaky integrator turns into wx*T*a/(1 - a) ~ wx/(2 pi fc): 4.4 degrees
    // here. This is the slope sensitivity the paper saw.
    let (_, rates, _, _) = helix(0.0);
    let wx = -sin(10.0 * DEG) * rates.yaw;
    let a = exp(-2.0 * PI * 0.15 * 0.01);
    let hf_want = wx * 0.01 * a / (1.0 - a);
    assert!((last.roll_hf.unwrap() - hf_want).abs() < 1e-9);
    assert!(hf_want.abs() > 4.0 * DEG);
    let mut g = GyroRoll::new(split_cfg(GyroZero::default()), GyroLfMode::LeastSquares);
    let (_, last) = run(&mut g, helix, 0.01, 20_000, 150.0, NONE);
    let theta = crate::math::asin(sin(10.0 * DEG) / cos(PHI));
    let want = crate::math::atan(crate::math::tan(PHI) / cos(theta));
    let lf = last.roll_lf.unwrap();
    assert!((lf - want).abs() < 1e-9, "{lf} vs {want}");
    // ...which is a real bias, 0.8 degrees here.
    assert!(want - PHI > 0.5 * DEG);
}

use crate::kinematics::{Attitude, AttitudeRates, Ned};

/// Balance lean of [`tyre_turn`], rad (35 degrees).
const PHI_B: f64 = 35.0 * DEG;
/// Lean gain of [`tyre_turn`]: `ct/(h - ct)` of a 0.08 m crown on a
/// 0.61 m centre of gravity.
const KAPPA: f64 = 0.15;

/// Steady right turn of a machine that leans `PHI_B + KAPPA*sin(PHI_B)`
/// while its path's balance is `PHI_B`: `Omega = g*tan(PHI_B)/v` (a fat
/// tyre, section 1.6 linearised).
fn tyre_turn(t: f64) -> (Attitude, AttitudeRates, f64, Ned) {
    let phi = PHI_B + KAPPA * sin(PHI_B);
    let om = crate::G * crate::math::tan(PHI_B) / synth::V;
    let psi = om * t;
    (
        Attitude {
            yaw: psi,
            roll: phi,
            pitch: 0.0,
        },
        AttitudeRates {
            yaw: om,
            ..Default::default()
        },
        synth::V,
        Ned {
            n: -sin(psi) * synth::V * om,
            e: cos(psi) * synth::V * om,
            d: 0.0,
        },
    )
}
#[test]
fn blend_learns_the_lean_gain_of_a_fat_tyre() {
    // The ideal warping reads phi_s = asin(cos(phi)*tan(PHI_B)) = 32.5
    // degrees for a machine at phi = 39.9; the gyro ratio reads phi. With
    // the gain the filter must find kappa = (phi - phi_s)/sin(phi_s), the
    // one gain that maps phi_s to phi, and the lean; without it, it sits
    // between the two readings, degrees off.
    let phi = PHI_B + KAPPA * sin(PHI_B);
    let m = cos(phi) * crate::math::tan(PHI_B);
    let phi_s = crate::math::asin(m);
    let want = (phi - phi_s) / sin(phi_s);
    // A calibrated yaw gyro (bias known to 0.17 deg/s and constant): in
    // one steady turn a yaw bias and the gain move the speed reading alike
    // (see the test above), so the bias must be known for the gain to be.
    let fixed = BlendConfig {
        lean_lead: LeanLeadMode::Fixed(0.0),
        initial_std: [0.3, 0.003],
        bias_walk: 0.0,
        ..Default::default()
    };
    let mut learnt = BlendedRoll::new(fixed);
    // 300 s; scored over the last 100 s.
    let (e, _) = run(&mut learnt, tyre_turn, 0.01, 30_000, 200.0, NONE);
    let mut off = BlendedRoll::new(BlendConfig {
        lean_gain_std: 0.0,
        ..fixed
    });
    let (e_off, _) = run(&mut off, tyre_turn, 0.01, 30_000, 200.0, NONE);
    // The gain's sigma after 300 s of one reading against the other is
    // about 0.01 (densities of the two measurements, 1e-3 and 3.5e-3
    // rad^2 s, over 300 s, divided by sin(phi_s)); 0.02 is two of them.
    assert!(
        (learnt.lean_gain() - want).abs() < 0.02,
        "kappa {} vs {want}",
        learnt.lean_gain()
    );
    assert!(e < 0.5 * DEG, "learnt: {} deg", e / DEG);
    assert!(e_off > 2.0 * DEG, "off: {} deg", e_off / DEG);
    assert_eq!(off.lean_gain(), 0.0);
}

/// A 10 % grade, rad.
const GRADE: f64 = 0.099_668_652_491_162_04; // atan(0.1)

/// Steady right turn climbing a constant grade `GRADE` at lean `PHI`, with
/// no side slip (the body x axis along the path, as the simulator rides):
/// `sin(theta) = sin(grade)/cos(phi)`; the body yaw trails the path's
/// heading by `delta`, `tan(delta) = sin(phi) sin(theta)/cos(theta)`; the
/// balance of the horizontal centripetal force `v cos(grade) Omega` along
/// body y gives `tan(phi) = v cos(grade) cos(delta) Omega/g`, and
/// `cos(grade) cos(delta) = cos(theta)`.
fn grade_turn(
    t: f64,
) -> (
    kinematics::Attitude,
    kinematics::AttitudeRates,
    f64,
    kinematics::Ned,
) {
    let theta = crate::math::asin(sin(GRADE) / cos(PHI));
    let delta = crate::math::atan2(sin(PHI) * sin(theta), cos(theta));
    let om = crate::G * crate::math::tan(PHI) / (synth::V * cos(theta));
    let psi = om * t;
    let a = synth::V * cos(GRADE) * om;
    (
        kinematics::Attitude {
            yaw: psi - delta,
            roll: PHI,
            pitch: theta,
        },
        kinematics::AttitudeRates {
            yaw: om,
            ..Default::default()
        },
        synth::V,
        kinematics::Ned {
            n: -sin(psi) * a,
            e: cos(psi) * a,
            d: 0.0,
        },
    )
}

#[test]
fn blend_keeps_the_pitch_term_in_a_turn_on_a_grade() {
    // With phi_dot = 0 the roll gyro reads wx = -sin(theta) cos(phi) psi_dot
    // = -sin(grade) psi_dot (2.4 deg/s here). Kinematics that integrate wx
    // alone can only hold a steady roll by taking that rate for a bias,
    // b_x -> wx, which they then carry into the next turn, where the rate
    // flips sign with psi_dot. With phi_dot = cos(theta) wx + sin(theta) wz
    // and the grade from f_x/g (exact here: constant speed, f_x = g
    // sin(grade)) the rate is 0 and b_x stays at the gyro's true 0.
    let (_, rates, _, _) = grade_turn(0.0);
    let wx = -sin(GRADE) * rates.yaw;
    assert!(wx.abs() > 2.0 * DEG);
    // The sampled body rates agree (a check of the motion above).
    let (s, _) = synth::sample(grade_turn, 1.0, 0.01, NONE);
    assert!((s.gyro_x - wx).abs() < 1e-12, "{} vs {wx}", s.gyro_x);
    assert!((s.acc.unwrap().x - crate::G * sin(GRADE)).abs() < 1e-12);
    // A thin disc, told so: in one steady turn the lean gain and a yaw
    // bias move the speed reading alike (see the steady-turn test), so
    // whatever the start leaves in them would stay.
    // The pitch term is off by default (docs/methods.md section 1.11). The
    // low-pass elevation is exact here (constant speed, f_x = g
    // sin(grade)); with the gyros' HF a roll error `dphi` feeds the
    // elevation rate by -psi_dot*dphi, a coupling that settles over minutes
    // (0.004 of elevation left after 300 s), not what this test is about.
    let cfg = BlendConfig {
        lean_gain_std: 0.0,
        grade_time: 10.0,
        grade_gyro: false,
        ..Default::default()
    };
    let mut new = BlendedRoll::new(cfg);
    let (e_new, last_new) = run(&mut new, grade_turn, 0.01, 30_000, 200.0, NONE);
    let mut old = BlendedRoll::new(BlendConfig {
        grade_time: 0.0,
        ..cfg
    });
    let (_, last_old) = run(&mut old, grade_turn, 0.01, 30_000, 200.0, NONE);
    // Old: b_x absorbs the whole false rate (a random-walk bias absorbs a
    // constant rate offset; 300 s is many of its time constants).
    let bx_old = last_old.bias_x.unwrap();
    assert!(
        (bx_old - wx).abs() < 0.05 * wx.abs(),
        "old b_x {bx_old} vs {wx}"
    );
    // New: the same measurements, so the same tolerance on a true 0.
    let bx_new = last_new.bias_x.unwrap();
    assert!(bx_new.abs() < 0.05 * wx.abs(), "new b_x {bx_new}");
    assert!(e_new < 0.05 * DEG, "new roll error {} deg", e_new / DEG);
    assert!((new.grade_sin() - sin(GRADE)).abs() < 1e-9);
}
