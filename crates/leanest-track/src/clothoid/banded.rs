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
    pub(crate) fn solve(self, b: &[f64]) -> Option<Vec<f64>> {
        Some(self.cholesky()?.solve(b))
    }
    /// The Cholesky factor `L` of `N = L Lᵀ`, in the same band storage;
    /// `None` if `N` is not positive definite.
    pub(crate) fn cholesky(mut self) -> Option<Cholesky> {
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
        Some(Cholesky(self))
    }
}

/// The Cholesky factor `L` (lower, band storage) of a banded `N = L Lᵀ`.
pub(crate) struct Cholesky(Banded);

impl Cholesky {
    /// Solve `N x = b`.
    pub(crate) fn solve(&self, b: &[f64]) -> Vec<f64> {
        let Banded { n, p, ref band } = self.0;
        let mut x = b.to_vec();
        for i in 0..n {
            let mut s = x[i];
            for k in 1..=p.min(i) {
                s -= band[i * (p + 1) + k] * x[i - k];
            }
            x[i] = s / band[i * (p + 1)];
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for k in 1..=p.min(n - 1 - i) {
                s -= band[(i + k) * (p + 1) + k] * x[i + k];
            }
            x[i] = s / band[i * (p + 1)];
        }
        x
    }
    /// The entries of `Z = N⁻¹` inside the band (`Z[i][i - k]` at
    /// `[i (p + 1) + k]`), by the Takahashi recursion, `O(n p²)`: from
    /// `Z = L⁻ᵀ L⁻¹`, i.e. `Lᵀ Z = L⁻¹` whose upper triangle is
    /// `diag(1 / L_jj)`,
    ///
    /// ```text
    /// Z_ij = δ_ij / L_jj² - (1 / L_jj) Σ_{m = j+1}^{j+p} L_mj Z_mi     (i ≥ j)
    /// ```
    ///
    /// taken for `j` from `n - 1` down, `i` from `j + p` down to `j`: every
    /// `Z_mi` it needs has `|m - i| ≤ p` and either `min(m, i) > j` (a
    /// later column, already known) or, for `i = j`, is `Z_mj` with `m > j`,
    /// which this column's earlier steps (`i` from `j + p` down to `j + 1`)
    /// have just given.
    pub(crate) fn inverse_band(&self) -> Vec<f64> {
        let Banded { n, p, ref band } = self.0;
        let w = p + 1;
        let mut z = vec![0.0; n * w];
        // Z[a][b] for |a - b| ≤ p from the lower storage.
        let get = |z: &[f64], a: usize, b: usize| {
            let (a, b) = if a >= b { (a, b) } else { (b, a) };
            z[a * w + (a - b)]
        };
        for j in (0..n).rev() {
            let ljj = band[j * w];
            let top = (j + p).min(n - 1);
            for i in (j..=top).rev() {
                let mut s = if i == j { 1.0 / ljj } else { 0.0 };
                for m in j + 1..=top {
                    s -= band[m * w + (m - j)] * get(&z, m, i);
                }
                z[i * w + (i - j)] = s / ljj;
            }
        }
        z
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
    #[test]
    fn inverse_band_matches_the_dense_inverse() {
        // Columns of N^-1 by solves against unit vectors.
        let (n, p) = (30usize, 3usize);
        let mut m = Banded::zeros(n, p);
        for i in 0..n {
            for k in 0..=p.min(i) {
                let v = if k == 0 {
                    3.0 + (i % 5) as f64
                } else {
                    0.7 / k as f64 - 0.2 * (i % 3) as f64
                };
                m.add(i, i - k, v);
            }
        }
        let ch = m.cholesky().unwrap();
        let z = ch.inverse_band();
        for c in 0..n {
            let mut e = vec![0.0; n];
            e[c] = 1.0;
            let col = ch.solve(&e);
            for (r, &x) in col.iter().enumerate() {
                if r >= c && r - c <= p {
                    let got = z[r * (p + 1) + (r - c)];
                    assert!((got - x).abs() < 1e-12, "Z[{r}][{c}] {got} {x}");
                }
            }
        }
    }
}
