//! Sampled-series helpers: linear interpolation, the median sample step and
//! the trapezoidal running integral, written once for every crate.
//!
//! Slices in, values out: nothing here allocates. A function that needs
//! working space (the medians sort the steps) takes a `scratch` slice.
//!
//! **Abscissae.** `xs` (or `t`) must be non-decreasing; a repeated value is
//! a step in the series. With decreasing abscissae the results are
//! unspecified (but nothing panics). When `xs` and `ys` differ in length
//! only their common prefix is used.
//!
//! **Which interpolation.** The two differ only outside the samples and on
//! non-finite input:
//!
//! | input                         | [`interp_clamped`]       | [`interp_within`] |
//! |-------------------------------|--------------------------|-------------------|
//! | no samples                    | NaN                      | `None`            |
//! | one sample `(x0, y0)`         | `y0` (any non-NaN `x`)   | `Some(y0)` at `x == x0`, else `None` |
//! | `x < xs[0]` (or `-inf`)       | `ys[0]`                  | `None`            |
//! | `x > xs[n-1]` (or `+inf`)     | `ys[n-1]`                | `None`            |
//! | `x` NaN                       | NaN                      | `None`            |
//! | `x` at a repeated abscissa    | one of the repeated `ys` (inside: the last one's) | the same |
//! | inside                        | `y0 + (x - x0)/(x1 - x0)*(y1 - y0)` | the same, `Some` |
//!
//! Use [`interp_clamped`] for a profile that holds its end values (a road
//! slope beyond its grid, a speed beyond the last fix), [`interp_within`]
//! for a reference whose value outside the recording is unknown.

/// Index `i` of the segment `[xs[i-1], xs[i]]` holding `x`: the first
/// abscissa past `x`, kept inside `1..n` (`n >= 2`).
fn segment(xs: &[f64], x: f64) -> usize {
    let n = xs.len();
    xs.partition_point(|&a| a <= x).clamp(1, n - 1)
}

/// `y0 + (x - x0)/(x1 - x0)*(y1 - y0)`, the line through the segment's
/// ends; `y0` on a zero-length segment (decreasing abscissae only).
fn on_segment(xs: &[f64], ys: &[f64], i: usize, x: f64) -> f64 {
    let (x0, x1) = (xs[i - 1], xs[i]);
    let w = if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.0 };
    ys[i - 1] + w * (ys[i] - ys[i - 1])
}

/// Linear interpolation of `ys(xs)` at `x`, holding the end values outside
/// `[xs[0], xs[n-1]]`; NaN for no samples or a NaN `x` (see the module
/// table for every edge).
pub fn interp_clamped(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len().min(ys.len());
    let (xs, ys) = (&xs[..n], &ys[..n]);
    if n == 0 || x.is_nan() {
        return f64::NAN;
    }
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    on_segment(xs, ys, segment(xs, x), x)
}

/// Linear interpolation of `ys(xs)` at `x`; `None` outside
/// `[xs[0], xs[n-1]]`, for no samples and for a non-finite `x` (no
/// extrapolation: a value outside the recording is unknown, not the
/// nearest end value; see the module table for every edge).
pub fn interp_within(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    let n = xs.len().min(ys.len());
    let (xs, ys) = (&xs[..n], &ys[..n]);
    if n == 0 || !x.is_finite() || x < xs[0] || x > xs[n - 1] {
        return None;
    }
    if n == 1 {
        return Some(ys[0]);
    }
    Some(on_segment(xs, ys, segment(xs, x), x))
}

/// The upper median (element `len/2` in [`f64::total_cmp`] order) of the
/// values in `v`, which it reorders; `None` when `v` is empty.
fn upper_median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let mid = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
    Some(*m)
}

/// Copies the steps `t[i+1] - t[i]` that pass `keep` into `scratch`;
/// returns how many.
///
/// # Panics
/// If `scratch` is shorter than the number of steps kept.
fn steps_into(t: &[f64], scratch: &mut [f64], keep: impl Fn(f64) -> bool) -> usize {
    let mut k = 0;
    for d in t.windows(2).map(|w| w[1] - w[0]).filter(|&d| keep(d)) {
        scratch[k] = d;
        k += 1;
    }
    k
}

/// The median of all the steps `t[i+1] - t[i]`, zero and negative ones
/// included (the upper median for an even count, in [`f64::total_cmp`]
/// order, so a positive NaN step sorts last);
/// `None` with fewer than two samples. `scratch` holds the steps.
///
/// # Panics
/// If `scratch` is shorter than `t.len() - 1`.
pub fn median_step(t: &[f64], scratch: &mut [f64]) -> Option<f64> {
    let k = steps_into(t, scratch, |_| true);
    upper_median(&mut scratch[..k])
}

/// The median of the positive steps `t[i+1] - t[i]` (the nominal sample
/// period of a log with repeated or backward stamps; the upper median for
/// an even count); `None` when no step is positive (fewer than two
/// samples included). NaN steps are left out. `scratch` holds the steps.
///
/// # Panics
/// If `scratch` is shorter than the number of positive steps (at most
/// `t.len() - 1`).
pub fn median_positive_step(t: &[f64], scratch: &mut [f64]) -> Option<f64> {
    let k = steps_into(t, scratch, |d| d > 0.0);
    upper_median(&mut scratch[..k])
}

/// The trapezoidal running integral of the rate `r` sampled at `t`:
/// `out[0] = 0`, `out[i] = out[i-1] + (r[i-1] + r[i])/2*(t[i] - t[i-1])`,
/// written for the first `min(t.len(), r.len(), out.len())` samples, which
/// it returns. A NaN sample makes every later value NaN.
pub fn trapezoid_cumulative(t: &[f64], r: &[f64], out: &mut [f64]) -> usize {
    let n = t.len().min(r.len()).min(out.len());
    let mut acc = 0.0;
    for i in 0..n {
        if i > 0 {
            acc += 0.5 * (r[i] + r[i - 1]) * (t[i] - t[i - 1]);
        }
        out[i] = acc;
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: [f64; 3] = [0.0, 1.0, 3.0];
    const Y: [f64; 3] = [1.0, 3.0, 7.0];

    #[test]
    fn both_interpolations_are_exact_on_a_line_inside() {
        for x in [0.0, 0.25, 1.0, 2.0, 2.9, 3.0] {
            let want = if x <= 1.0 {
                1.0 + 2.0 * x
            } else {
                3.0 + 2.0 * (x - 1.0)
            };
            assert!((interp_clamped(&T, &Y, x) - want).abs() < 1e-15, "{x}");
            assert!(
                (interp_within(&T, &Y, x).unwrap() - want).abs() < 1e-15,
                "{x}"
            );
        }
    }

    #[test]
    fn outside_the_range_one_holds_the_ends_the_other_refuses() {
        for x in [-0.1, -1e300, f64::NEG_INFINITY] {
            assert_eq!(interp_clamped(&T, &Y, x), 1.0);
            assert_eq!(interp_within(&T, &Y, x), None);
        }
        for x in [3.1, 1e300, f64::INFINITY] {
            assert_eq!(interp_clamped(&T, &Y, x), 7.0);
            assert_eq!(interp_within(&T, &Y, x), None);
        }
    }

    #[test]
    fn empty_one_point_and_nan() {
        assert!(interp_clamped(&[], &[], 0.0).is_nan());
        assert_eq!(interp_within(&[], &[], 0.0), None);
        for x in [-1.0, 2.0, 5.0] {
            assert_eq!(interp_clamped(&[2.0], &[4.0], x), 4.0);
        }
        assert_eq!(interp_within(&[2.0], &[4.0], 2.0), Some(4.0));
        assert_eq!(interp_within(&[2.0], &[4.0], 2.1), None);
        assert!(interp_clamped(&T, &Y, f64::NAN).is_nan());
        assert!(interp_clamped(&[2.0], &[4.0], f64::NAN).is_nan());
        assert_eq!(interp_within(&T, &Y, f64::NAN), None);
        // A NaN sample spreads over its two segments only.
        let y = [1.0, f64::NAN, 7.0, 9.0];
        let t = [0.0, 1.0, 2.0, 3.0];
        assert!(interp_clamped(&t, &y, 1.5).is_nan());
        assert_eq!(interp_clamped(&t, &y, 2.5), 8.0);
    }

    #[test]
    fn a_repeated_abscissa_is_a_step() {
        let t = [0.0, 1.0, 1.0, 2.0];
        let y = [0.0, 1.0, 5.0, 6.0];
        // At the step: the last of the repeated samples; either side: its line.
        assert_eq!(interp_clamped(&t, &y, 1.0), 5.0);
        assert_eq!(interp_within(&t, &y, 1.0), Some(5.0));
        assert_eq!(interp_clamped(&t, &y, 0.5), 0.5);
        assert_eq!(interp_clamped(&t, &y, 1.5), 5.5);
        assert!(interp_within(&t, &y, 1.5 - 1e-12).unwrap().is_finite());
    }

    #[test]
    fn unequal_lengths_use_the_common_prefix() {
        assert_eq!(interp_clamped(&T, &Y[..2], 10.0), 3.0);
        assert_eq!(interp_within(&T[..2], &Y, 2.0), None);
    }

    /// On random non-decreasing grids: the clamped value stays between the
    /// smallest and largest sample, and the two agree wherever `within`
    /// answers (a tiny deterministic generator: no dev-dependency).
    #[test]
    fn property_bounds_and_agreement_on_random_grids() {
        let mut s = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..500 {
            let n = 1 + (next() * 8.0) as usize;
            let (mut xs, mut ys) = ([0.0; 8], [0.0; 8]);
            let mut x = next() * 2.0 - 1.0;
            for i in 0..n {
                // A quarter of the steps repeat the abscissa.
                x += if next() < 0.25 { 0.0 } else { next() };
                xs[i] = x;
                ys[i] = next() * 10.0 - 5.0;
            }
            let (xs, ys) = (&xs[..n], &ys[..n]);
            let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            for _ in 0..20 {
                let q = xs[0] - 0.5 + next() * (xs[n - 1] - xs[0] + 1.0);
                let c = interp_clamped(xs, ys, q);
                assert!(c >= lo - 1e-12 && c <= hi + 1e-12, "{c} {xs:?} {ys:?}");
                match interp_within(xs, ys, q) {
                    Some(w) => assert_eq!(w.to_bits(), c.to_bits(), "{q} {xs:?}"),
                    None => assert!(q < xs[0] || q > xs[n - 1] || n == 1),
                }
            }
        }
    }

    #[test]
    fn medians_of_steps() {
        let mut sc = [0.0; 8];
        assert_eq!(median_step(&[], &mut sc), None);
        assert_eq!(median_step(&[1.0], &mut sc), None);
        assert_eq!(median_positive_step(&[1.0], &mut sc), None);
        assert_eq!(median_step(&[0.0, 0.5], &mut sc), Some(0.5));
        // Steps 0.1, 0, 0.1, -0.05, 0.2: all sorted -0.05 0 0.1 0.1 0.2.
        let t = [0.0, 0.1, 0.1, 0.2, 0.15, 0.35];
        let all = median_step(&t, &mut sc).unwrap();
        assert!((all - 0.1).abs() < 1e-12, "{all}");
        // Positive only: 0.1 0.1 0.2 (upper median 0.1); repeated and
        // backward stamps do not count.
        let pos = median_positive_step(&t, &mut sc).unwrap();
        assert!((pos - 0.1).abs() < 1e-12, "{pos}");
        assert_eq!(median_step(&[0.0, 0.0, 0.0], &mut sc), Some(0.0));
        assert_eq!(median_positive_step(&[0.0, 0.0, 0.0], &mut sc), None);
        // Even count: the upper median.
        assert_eq!(median_step(&[0.0, 1.0, 3.0], &mut sc), Some(2.0));
        // NaN steps are left out of the positive median (in `median_step`
        // they take their `total_cmp` place: positive NaN sorts last).
        let nan = [0.0, 1.0, f64::NAN, 3.0, 4.0];
        assert_eq!(median_positive_step(&nan, &mut sc), Some(1.0));
    }

    #[test]
    #[should_panic]
    fn a_short_scratch_panics() {
        let _ = median_step(&[0.0, 1.0, 2.0], &mut [0.0; 1]);
    }

    #[test]
    fn trapezoid_is_exact_on_a_linear_rate() {
        let mut t = [0.0; 11];
        let mut r = [0.0; 11];
        for i in 0..11 {
            t[i] = 0.1 * i as f64;
            r[i] = 2.0 * t[i];
        }
        let mut psi = [f64::NAN; 11];
        assert_eq!(trapezoid_cumulative(&t, &r, &mut psi), 11);
        assert_eq!(psi[0], 0.0);
        assert!((psi[10] - 1.0).abs() < 1e-12);
        let mut short = [0.0; 3];
        assert_eq!(trapezoid_cumulative(&t, &r, &mut short), 3);
        assert_eq!(trapezoid_cumulative(&[], &[], &mut short), 0);
        let mut one = [9.0; 1];
        assert_eq!(trapezoid_cumulative(&[5.0], &[1.0], &mut one), 1);
        assert_eq!(one[0], 0.0);
    }
}
