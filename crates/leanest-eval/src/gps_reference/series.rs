//! Statistics of the reference comparison: Pearson correlation and the
//! vertex of a sampled extremum. Interpolation, the median step and the
//! running integral are [`leanest_core::series`]'s.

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
    fn pearson_of_an_affine_copy_is_one() {
        let a = [1.0, 4.0, 2.0, 8.0];
        let b: Vec<f64> = a.iter().map(|x| 3.0 - 2.0 * x).collect();
        assert!((pearson(&a, &b).unwrap_or(0.0) + 1.0).abs() < 1e-12);
        assert_eq!(pearson(&a, &[1.0; 4]), None);
    }
}
