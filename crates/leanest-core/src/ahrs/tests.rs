//! Baselines on exact synthetic rides.

use super::*;
use crate::roll::synth::{self, run, PHI};
use crate::roll::RollEstimator;

const DEG: f64 = core::f64::consts::PI / 180.0;

/// `tol`: steady tilt error allowed. Madgwick's normalised gradient step has
/// a fixed size `beta*dt` per sample, so it limit-cycles around the answer
/// with that amplitude; the others converge exponentially.
fn check<E: RollEstimator>(tol: f64, mut make: impl FnMut() -> E) {
    // Level at rest.
    let (e, _) = run(&mut make(), synth::straight, 0.01, 6000, 30.0, [0.0; 5]);
    assert!(e < 0.01 * DEG, "{} level: {}", make().name(), e / DEG);
    // Static tilt, no turning: reads the tilt (20 deg roll, 10 deg pitch).
    let (e, _) = run(
        &mut make(),
        synth::static_tilt,
        0.01,
        12_000,
        90.0,
        [0.0; 5],
    );
    assert!(e < tol, "{} tilt: {}", make().name(), e / DEG);
    // Steady 40-degree coordinated turn for 60 s: sags towards upright.
    let (_, last) = run(&mut make(), synth::steady_turn, 0.01, 6000, 0.0, [0.0; 5]);
    // Wrong by more than 10 degrees, on the upright side.
    assert!(
        last.roll < PHI - 10.0 * DEG,
        "{} turn: {}",
        make().name(),
        last.roll / DEG
    );
    crate::roll::tests::fuzz(&mut make());
}

#[test]
fn gravity_referenced_baselines_read_tilt_but_sag_in_a_turn() {
    check(1.5 * madgwick::DEFAULT_BETA * 0.01, || {
        Madgwick::new(madgwick::DEFAULT_BETA)
    });
    check(1e-6, || Mahony::new(mahony::DEFAULT_KP, mahony::DEFAULT_KI));
    check(1e-6, || FusionAhrs::new(FusionConfig::default()));
    check(1e-12, Inclinometer::new);
}

#[test]
fn fusion_rejection_holds_through_a_short_corner() {
    // Level for 10 s (settled), then a 4 s turn shorter than the 5 s
    // timeout: rejected throughout, so the gyro alone carries the roll.
    fn ride(
        t: f64,
    ) -> (
        crate::kinematics::Attitude,
        crate::kinematics::AttitudeRates,
        f64,
        crate::kinematics::Ned,
    ) {
        if t < 10.0 {
            return synth::straight(t);
        }
        // Roll in over 1 s at constant rate, then steady.
        let (mut a, mut r, v, acc) = synth::steady_turn(t - 10.0);
        if t < 11.0 {
            a.roll = PHI * (t - 10.0);
            r.roll = PHI;
        }
        (a, r, v, acc)
    }
    let mut f = FusionAhrs::new(FusionConfig::default());
    let mut m = Madgwick::new(madgwick::DEFAULT_BETA);
    let mut worst_f: f64 = 0.0;
    let mut worst_m: f64 = 0.0;
    for k in 0..1400 {
        let t = k as f64 * 0.01;
        let (s, att) = synth::sample(ride, t, 0.01, [0.0; 5]);
        let (ef, em) = (f.update(&s).roll - att.roll, m.update(&s).roll - att.roll);
        if t > 5.0 {
            worst_f = worst_f.max(ef.abs());
            worst_m = worst_m.max(em.abs());
        }
    }
    // Gyro-only through the corner: error is only the early roll-in
    // transient before rejection trips (the 10-degree threshold).
    assert!(worst_f < 2.0 * DEG, "fusion {}", worst_f / DEG);
    assert!(worst_m > 3.0 * worst_f, "madgwick {}", worst_m / DEG);
}
