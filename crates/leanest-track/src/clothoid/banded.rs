//! Symmetric positive definite banded systems: Cholesky `N = L Lᵀ` in band
//! storage, `O(n p²)` for half-bandwidth `p`.

/// Lower band of a symmetric `n × n` matrix: `band[i][k] = N[i][i - k]`.
#[derive(Clone)]
pub(crate) struct Banded {
    n: usize,
    p: usize,
    band: Vec<f64>,
}

impl Banded {
    /// Zero matrix of size `n` and half-bandwidth `p`.
    pub(crate) fn zeros(n: usize, p: usize) -> Self {
        Banded {
            n,
            p,
            band: vec![0.0; n * (p + 1)],
        }
    }
    fn at(&mut self, i: usize, k: usize) -> &mut f64 {
        &mut self.band[i * (self.p + 1) + k]
    }
    /// Add `v` to `N[i][j]` (and its mirror); entries outside the band are a caller bug
    /// and are ignored in release builds.
    pub(crate) fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        debug_assert!(i - j <= self.p);
        if i - j <= self.p {
            *self.at(i, i - j) += v;
        }
    }
    /// Diagonal entry `N[i][i]`.
    pub(crate) fn diag(&self, i: usize) -> f64 {
        self.band[i * (self.p + 1)]
    }
    /// Solve `N x = b` by Cholesky; `None` if `N` is not positive definite.
    pub(crate) fn solve(mut self, b: &[f64]) -> Option<Vec<f64>> {
        let (n, p) = (self.n, self.p);
        for i in 0..n {
            for k in (1..=p.min(i)).rev() {
                let j = i - k;
                // L[i][j] = (N[i][j] - Σ_{m<j} L[i][m] L[j][m]) / L[j][j]
                let mut s = *self.at(i, k);
                for m in j.saturating_sub(p)..j {
                    if i - m <= p {
                        s -= self.band[i * (p + 1) + (i - m)] * self.band[j * (p + 1) + (j - m)];
                    }
                }
                *self.at(i, k) = s / self.band[j * (p + 1)];
            }
            let mut d = *self.at(i, 0);
            for k in 1..=p.min(i) {
                d -= self.band[i * (p + 1) + k].powi(2);
            }
            if d.is_nan() || d <= 0.0 || !d.is_finite() {
                return None;
            }
            *self.at(i, 0) = d.sqrt();
        }
        let mut x = b.to_vec();
        for i in 0..n {
            let mut s = x[i];
            for k in 1..=p.min(i) {
                s -= self.band[i * (p + 1) + k] * x[i - k];
            }
            x[i] = s / self.band[i * (p + 1)];
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for k in 1..=p.min(n - 1 - i) {
                s -= self.band[(i + k) * (p + 1) + k] * x[i + k];
            }
            x[i] = s / self.band[i * (p + 1)];
        }
        Some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::Banded;

    #[test]
    fn solves_a_tridiagonal_and_a_wider_band() {
        // 1-D Laplacian + 1: exact solution x = 1..n checked through N x.
        for p in [1usize, 3] {
            let n = 40;
            let mut m = Banded::zeros(n, p);
            let mut dense = vec![vec![0.0; n]; n];
            for i in 0..n {
                for k in 0..=p.min(i) {
                    let v = if k == 0 {
                        2.0 + p as f64
                    } else {
                        -1.0 / k as f64
                    };
                    m.add(i, i - k, v);
                    dense[i][i - k] = v;
                    dense[i - k][i] = v;
                }
            }
            let x: Vec<f64> = (0..n).map(|i| i as f64 + 1.0).collect();
            let b: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| dense[i][j] * x[j]).sum())
                .collect();
            let got = m.solve(&b).unwrap();
            for (g, e) in got.iter().zip(&x) {
                assert!((g - e).abs() < 1e-12, "{g} {e}");
            }
        }
    }
}
