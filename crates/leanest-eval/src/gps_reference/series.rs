//! Time series helpers: linear interpolation on a strictly increasing time
//! axis, and the running integral of a rate.

/// Linear interpolation of `ys(xs)` at `x`; `xs` strictly increasing.
/// `None` outside `[xs[0], xs[n-1]]` (no extrapolation: a reference value
/// outside the recording is unknown, not the nearest end value).
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    let n = xs.len().min(ys.len());
    if n == 0 || !x.is_finite() || x < xs[0] || x > xs[n - 1] {
        return None;
    }
    if n == 1 {
        return Some(ys[0]);
    }
    let i = xs[..n].partition_point(|&a| a <= x).clamp(1, n - 1);
    let (x0, x1) = (xs[i - 1], xs[i]);
    let w = if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.0 };
    Some(ys[i - 1] + w * (ys[i] - ys[i - 1]))
}

/// The trapezoidal running integral `Psi(t_i) = sum_j (r_j + r_{j+1})/2 (t_{j+1} - t_j)`,
/// `Psi(t_0) = 0`, of the rate `r` sampled at `t`.
pub fn integrate(t: &[f64], r: &[f64]) -> Vec<f64> {
    let n = t.len().min(r.len());
    let mut out = Vec::with_capacity(n);
    let mut acc = 0.0;
    for i in 0..n {
        if i > 0 {
            acc += 0.5 * (r[i] + r[i - 1]) * (t[i] - t[i - 1]);
        }
        out.push(acc);
    }
    out
}

/// Median of the positive steps of `t` (the nominal sample period), `None`
/// with fewer than two samples.
pub fn median_step(t: &[f64]) -> Option<f64> {
    let mut d: Vec<f64> = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    if d.is_empty() {
        return None;
    }
    d.sort_by(f64::total_cmp);
    Some(d[d.len() / 2])
}

/// Pearson correlation of `a` and `b` (equal lengths); `None` when either
/// is constant or there are fewer than 3 pairs.
pub fn pearson(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len().min(b.len());
    if n < 3 {
        return None;
    }
    let ma = a[..n].iter().sum::<f64>() / n as f64;
    let mb = b[..n].iter().sum::<f64>() / n as f64;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (da, db) = (a[i] - ma, b[i] - mb);
        sab += da * db;
        saa += da * da;
        sbb += db * db;
    }
    (saa > 0.0 && sbb > 0.0).then(|| sab / (saa * sbb).sqrt())
}

/// Offset, in grid steps, of the vertex of the parabola through three
/// equally spaced values `(y_minus, y0, y_plus)` from the middle one:
/// `(y_minus - y_plus) / (2 (y_minus - 2 y0 + y_plus))`, clamped to half a
/// step; 0 when the three are collinear or not finite. With `y0` the
/// grid's extremum the parabola is that extremum's (a peak or a trough).
pub fn parabola_vertex(y_minus: f64, y0: f64, y_plus: f64) -> f64 {
    let den = y_minus - 2.0 * y0 + y_plus;
    if den.is_finite() && den != 0.0 {
        (0.5 * (y_minus - y_plus) / den).clamp(-0.5, 0.5)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    /// A parabola's vertex comes back exactly, either way up; a line or a
    /// NaN gives no offset.
    #[test]
    fn parabola_vertex_is_exact() {
        use super::parabola_vertex;
        for (a, x0) in [(2.0, 0.3), (-1.5, -0.2)] {
            let y = |x: f64| a * (x - x0) * (x - x0) + 4.0;
            let v = parabola_vertex(y(-1.0), y(0.0), y(1.0));
            assert!((v - x0).abs() < 1e-12, "{v}");
        }
        assert_eq!(parabola_vertex(1.0, 2.0, 3.0), 0.0);
        assert_eq!(parabola_vertex(f64::NAN, 2.0, 3.0), 0.0);
    }

    use super::*;

    #[test]
    fn interp_is_exact_on_lines_and_refuses_outside() {
        let t = [0.0, 1.0, 3.0];
        let y = [1.0, 3.0, 7.0];
        assert_eq!(interp(&t, &y, 2.0), Some(5.0));
        assert_eq!(interp(&t, &y, 3.0), Some(7.0));
        assert_eq!(interp(&t, &y, -0.1), None);
        assert_eq!(interp(&t, &y, 3.1), None);
    }

    #[test]
    fn trapezoid_integrates_a_linear_rate_exactly() {
        let t: Vec<f64> = (0..11).map(|i| 0.1 * i as f64).collect();
        let r: Vec<f64> = t.iter().map(|t| 2.0 * t).collect();
        let psi = integrate(&t, &r);
        assert!((psi[10] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn pearson_of_an_affine_copy_is_one() {
        let a = [1.0, 4.0, 2.0, 8.0];
        let b: Vec<f64> = a.iter().map(|x| 3.0 - 2.0 * x).collect();
        assert!((pearson(&a, &b).unwrap_or(0.0) + 1.0).abs() < 1e-12);
        assert_eq!(pearson(&a, &[1.0; 4]), None);
    }
}
