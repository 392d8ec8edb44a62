//! Where the tracker's speed left the GPS speed: its roll there is not the
//! path's, and the fix falls back to the steady balance (reported).
//!
//! The tracker's roll is its pendulum's balance, `tan(phi) = ay / g` with
//! `ay = v^2 delta / L`; while it follows the path, `delta / L` is the
//! path's curvature `k`, so at a fix
//!
//! ```text
//! tan(phi_ocp) / tan(phi_steady) = (v_ocp / v_gps)^2 = (1 + dv / v_gps)^2
//! ```
//!
//! with `dv = v_ocp - v_gps`: a speed departure moves the lean by the
//! relative error twice over. The speed term of the cost, `((v - v_gps) /
//! dw_v)^2` with `dw_v` = 1 m/s ([`super::Weights::speed`]), keeps the
//! tracker within about `dw_v` of the measured speed wherever the dynamics
//! can follow it; the GPS speed's own error is well under that (Doppler
//! ~0.1-0.3 m/s, a 1 Hz position difference ~0.5 m/s). A departure of
//! several `dw_v` means the solve kept a minimum that does not follow the
//! measured speed: on the 1 Hz tune draws (`gps_peak` example) the
//! tracker releases its brake through hairpins (W_n ~ 0 at the no-pedalling
//! cap) and enters them at 10 m/s where the fixes say 6.5, so it rides the
//! lateral-acceleration bound (45 deg) where the rider leaned 37. There its
//! lean is the bound's, and the measured speed's balance is the better
//! estimate.

use super::summary::FallbackReport;

/// Whether each fix's tracker speed `v_ocp[i]` departs from the GPS speed
/// `v_gps[i]` by more than `limit`, m/s (`limit <= 0`: never). A fix with a
/// non-finite speed on either side (NaN: not solved there) is not judged
/// (false).
pub fn departed(v_ocp: &[f64], v_gps: &[f64], limit: f64) -> Vec<bool> {
    v_ocp
        .iter()
        .zip(v_gps)
        .map(|(a, b)| limit > 0.0 && a.is_finite() && b.is_finite() && (a - b).abs() > limit)
        .collect()
}

/// The runs of `true` in `flags`, as inclusive index ranges, in order.
pub fn runs(flags: &[bool]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, &f) in flags.iter().enumerate() {
        match (f, start) {
            (true, None) => start = Some(i),
            (false, Some(a)) => {
                out.push((a, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(a) = start {
        out.push((a, flags.len() - 1));
    }
    out
}

/// One [`FallbackReport`] per run of departed fixes (`off`), from the
/// first fix's station `s` to the last's, naming the run's largest
/// departure `|v_ocp - v_gps|` and the `limit`.
pub fn fallbacks(
    off: &[bool],
    v_ocp: &[f64],
    v_gps: &[f64],
    s: &[f64],
    limit: f64,
) -> Vec<FallbackReport> {
    runs(off)
        .into_iter()
        .map(|(a, b)| {
            let worst = (a..=b)
                .map(|j| (v_ocp[j] - v_gps[j]).abs())
                .fold(0.0, f64::max);
            FallbackReport {
                s_start: s[a],
                s_end: s[b],
                reason: format!(
                    "tracker speed {worst:.1} m/s off the GPS speed (speed_departure {limit:.1})"
                ),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The limit is strict, NaN is never departed, 0 turns it off.
    #[test]
    fn departed_flags_only_beyond_the_limit() {
        let v_ocp = [10.0, 10.0, 10.0, f64::NAN, 13.5, f64::INFINITY];
        let v_gps = [10.0, 8.0, 7.9, 5.0, 10.0, 5.0];
        assert_eq!(
            departed(&v_ocp, &v_gps, 2.0),
            [false, false, true, false, true, false]
        );
        assert_eq!(departed(&v_ocp, &v_gps, 0.0), [false; 6]);
    }

    /// The balance ratio the module's doc states: at the 1 Hz hairpin the
    /// example found (10.35 against 6.78 m/s on k = 0.1055 1/m) the
    /// tracker's own balance is past the 45 deg the lateral bound allows,
    /// while the measured speed's is 26.3 deg.
    #[test]
    fn a_speed_departure_scales_the_balance_by_its_square() {
        let (k, g) = (0.10552, 9.81);
        let (v_ocp, v_gps) = (10.35_f64, 6.78_f64);
        let ocp = v_ocp * v_ocp * k / g;
        let steady = v_gps * v_gps * k / g;
        assert!((ocp / steady - (1.0 + (v_ocp - v_gps) / v_gps).powi(2)).abs() < 1e-12);
        assert!(ocp > 1.0, "tan {ocp}: past 45 deg");
        assert!((steady.atan().to_degrees() - 26.3).abs() < 0.05, "{steady}");
    }

    #[test]
    fn runs_are_the_true_stretches() {
        assert_eq!(runs(&[]), vec![]);
        assert_eq!(runs(&[true, true, false, true]), vec![(0, 1), (3, 3)]);
        assert_eq!(runs(&[false, true, true]), vec![(1, 2)]);
    }
}
