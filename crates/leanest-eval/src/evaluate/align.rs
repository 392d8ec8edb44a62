//! Time alignment of an estimate with its reference: the reference is
//! linearly interpolated at each estimate time, never across a missing
//! sample.

use leanest_core::kinematics::wrap_pi;

/// An estimate and its reference on the estimate's sample times.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Aligned {
    /// Estimate sample times used, seconds.
    pub t: Vec<f64>,
    /// Errors `estimate - reference` (headings wrapped to (-pi, pi]).
    pub err: Vec<f64>,
    /// Reference at those times (headings unwrapped, continuous).
    pub truth: Vec<f64>,
}

/// Align estimate `(est_t, est)` with reference `(ref_t, reference)` on the
/// estimate times that fall inside `[from, to]`.
///
/// At an estimate time `t` with `ref_t[k] < t < ref_t[k+1]`:
/// `r(t) = r_k + (r_{k+1} - r_k) * (t - t_k) / (t_{k+1} - t_k)`, used only
/// when both neighbouring rows hold a sample (an interpolation across a gap
/// is refused); at `t == ref_t[k]` the sample `r_k` itself is used. Estimate
/// rows without a sample are skipped.
///
/// For a heading (`heading = true`) the reference is first unwrapped
/// (`u_k = u_{k-1} + wrap_pi(r_k - r_{k-1})` over the rows with a sample) so
/// interpolation never runs the long way round, and the error is
/// `wrap_pi(estimate - r(t))`.
///
/// Both time series must be strictly increasing (as every [`leanest_io::log::Log`]
/// is).
pub fn align(
    est_t: &[f64],
    est: &[f64],
    ref_t: &[f64],
    reference: &[f64],
    from: f64,
    to: f64,
    heading: bool,
) -> Aligned {
    let reference = if heading {
        unwrap(reference)
    } else {
        reference.to_vec()
    };
    let n = ref_t.len().min(reference.len());
    let mut out = Aligned::default();
    let mut k = 0usize;
    for (&t, &x) in est_t.iter().zip(est) {
        if x.is_nan() || t < from || t > to || n == 0 {
            continue;
        }
        while k + 1 < n && ref_t[k + 1] <= t {
            k += 1;
        }
        let r = if ref_t[k] == t {
            reference[k]
        } else if ref_t[k] < t && k + 1 < n {
            let (r0, r1) = (reference[k], reference[k + 1]);
            // NaN on either side propagates and the sample is skipped below.
            r0 + (r1 - r0) * (t - ref_t[k]) / (ref_t[k + 1] - ref_t[k])
        } else {
            f64::NAN
        };
        if r.is_nan() {
            continue;
        }
        let e = if heading { wrap_pi(x - r) } else { x - r };
        out.t.push(t);
        out.err.push(e);
        out.truth.push(r);
    }
    out
}

/// Continuous version of a wrapped angle series; NaN rows stay NaN and the
/// unwrapping continues from the last sample across them.
fn unwrap(angles: &[f64]) -> Vec<f64> {
    let mut last: Option<(f64, f64)> = None;
    angles
        .iter()
        .map(|&a| {
            if a.is_nan() {
                return a;
            }
            let u = match last {
                None => a,
                Some((raw, un)) => un + wrap_pi(a - raw),
            };
            last = Some((a, u));
            u
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwrap_crosses_pi_smoothly() {
        use core::f64::consts::PI;
        let u = unwrap(&[PI - 0.1, f64::NAN, -PI + 0.1]);
        assert!(u[1].is_nan());
        assert!((u[2] - (PI + 0.1)).abs() < 1e-12);
    }
}
