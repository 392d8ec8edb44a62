//! The blend's Kalman core, `x = [phi, b_x, b_z, ...]` (see [`super::blend`]
//! for the model), written out for the structure of its matrices and generic
//! over the state size `N >= 3` (the blend adds the lean lead `tau`).
//!
//! **Predict.** `phi` integrates the roll rate less `b_x`; every other state
//! is a random walk, so `F = I - dt e_0 e_1^T` and `F P F^T` only touches the
//! first row and column:
//!
//! ```text
//! P00 += -2 dt P01 + dt^2 P11,   P0j -= dt P1j (j >= 1),   P += diag(q) dt
//! ```
//!
//! **Correct** with a scalar measurement row `h`: `K = P h^T / s`,
//! `s = h P h^T + r`, `x += K nu`, `P -= K (P h^T)^T`. The update term
//! `ph_i ph_j / s` is symmetric in floating point too, so `P` stays exactly
//! symmetric and only its upper triangle is computed (then mirrored). Rows
//! are given by their entries that can be nonzero ([`Sparse`]). A row that
//! is a unit vector `e_j` (the straight-running pseudo-measurements) needs no
//! product at all: `P h^T` is column `j` and `s = P_jj + r`, bit-identical to
//! the general product for a finite `P`.

/// Floor of every variance after an update (a 1e-6 sigma): [`Kalman`]'s
/// `apply`.
pub(crate) const VAR_FLOOR: f64 = 1e-12;

/// A row (a measurement's `h`, a rate's gradient `k`) by its entries that
/// can be nonzero: `h[cols[m]] = v[m]`, every other entry exactly 0, `cols`
/// increasing. Products with the 0 entries are skipped: `x + 0 = x` in IEEE
/// arithmetic and the other terms are summed in the same order, so the
/// result is the dense row's to the bit (for a finite `P`). An entry of a
/// state not carried (`cols[m] >= N`) is dropped: that state is inert.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sparse<const M: usize> {
    pub cols: [usize; M],
    pub v: [f64; M],
}

impl<const M: usize> Sparse<M> {
    /// The entries `cols` of the full row `h`.
    #[inline(always)]
    pub fn pick<const L: usize>(cols: [usize; M], h: [f64; L]) -> Self {
        // The dense row's order of summation is what makes it exact.
        debug_assert!(cols.windows(2).all(|w| w[0] < w[1]), "{cols:?}");
        Sparse {
            cols,
            v: core::array::from_fn(|m| h[cols[m]]),
        }
    }

    /// Every entry of `h`.
    #[cfg(test)]
    pub fn dense(h: [f64; M]) -> Self {
        Sparse {
            cols: core::array::from_fn(|i| i),
            v: h,
        }
    }

    /// `sum_m row[cols[m]] v[m]` over the entries of states carried.
    #[inline(always)]
    fn dot<const N: usize>(&self, row: &[f64; N]) -> f64 {
        self.cols
            .iter()
            .zip(self.v)
            .filter(|(j, _)| **j < N)
            .map(|(&j, v)| row[j] * v)
            .sum()
    }
}

/// State and covariance of the blend's filter. `p` is written only by
/// these methods, which keep it exactly symmetric (the updates rely on it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Kalman<const N: usize> {
    /// `[phi, b_x, b_z, ...]`.
    pub x: [f64; N],
    /// Covariance of `x`.
    pub p: [[f64; N]; N],
}

impl<const N: usize> Kalman<N> {
    /// Zero state, diagonal covariance with standard deviations `std`.
    pub fn new(std: [f64; N]) -> Self {
        Kalman {
            x: [0.0; N],
            p: core::array::from_fn(|i| {
                core::array::from_fn(|j| if i == j { std[i] * std[i] } else { 0.0 })
            }),
        }
    }

    /// Propagate over `dt` with the roll rate `wx` (held without one) and
    /// noise densities `q`: [`Self::predict_rate`] with `k = e_1`.
    #[cfg(test)]
    pub fn predict(&mut self, wx: Option<f64>, dt: f64, q: [f64; N]) {
        let k = Sparse {
            cols: [1],
            v: [1.0],
        };
        self.predict_rate(wx.map(|w| w - self.x[1]), k, dt, q);
    }

    /// Propagate over `dt` with the roll rate `rate` (held without one), a
    /// function of the states whose gradient is `-k` (`k_0 = 0`: the rate
    /// does not depend on the roll), and noise densities `q`. With
    /// `F = I - dt e_0 k^T`:
    ///
    /// ```text
    /// F P F^T = P - dt (e_0 (P k)^T + (P k) e_0^T) + dt^2 (k^T P k) e_0 e_0^T
    /// ```
    // Index loops mirror the matrix equations in the module docs.
    #[allow(clippy::needless_range_loop)]
    #[inline]
    pub fn predict_rate<const M: usize>(
        &mut self,
        rate: Option<f64>,
        k: Sparse<M>,
        dt: f64,
        q: [f64; N],
    ) {
        if let Some(r) = rate {
            self.x[0] += dt * r;
        }
        let p = &mut self.p;
        let pk: [f64; N] = core::array::from_fn(|i| k.dot(&p[i]));
        let kpk: f64 = k.dot(&pk);
        p[0][0] += -2.0 * dt * pk[0] + dt * dt * kpk;
        for j in 1..N {
            p[0][j] -= dt * pk[j];
            p[j][0] = p[0][j];
        }
        for i in 0..N {
            p[i][i] += q[i] * dt;
        }
    }

    /// `(P h^T, h P h^T + r)`.
    #[inline(always)]
    pub fn innovation<const M: usize>(&self, h: Sparse<M>, r: f64) -> ([f64; N], f64) {
        let p = &self.p;
        let ph: [f64; N] = core::array::from_fn(|i| h.dot(&p[i]));
        let s = h.dot(&ph) + r;
        (ph, s)
    }

    /// Scalar update with row `h`, innovation `nu` and variance `r`.
    #[inline]
    pub fn correct<const M: usize>(&mut self, h: Sparse<M>, nu: f64, r: f64) {
        let (ph, s) = self.innovation(h, r);
        self.apply(ph, s, nu);
    }

    /// [`Self::correct`], skipped when `|nu|` exceeds `gate` innovation sigmas.
    #[inline]
    pub fn correct_gated<const M: usize>(&mut self, h: Sparse<M>, nu: f64, r: f64, gate: f64) {
        let (ph, s) = self.innovation(h, r);
        if nu * nu <= gate * gate * s {
            self.apply(ph, s, nu);
        }
    }

    /// Scalar update of state `j` measured directly (`h = e_j`).
    #[inline]
    pub fn correct_axis(&mut self, j: usize, nu: f64, r: f64) {
        let p = &self.p;
        let ph: [f64; N] = core::array::from_fn(|i| p[i][j]);
        let s = ph[j] + r;
        self.apply(ph, s, nu);
    }

    /// `x += K nu`, `P -= ph ph^T / s` (module docs); skipped when `s` or
    /// `nu` is not finite or `s <= 0` (the sample carries nothing usable).
    /// Each variance is floored at [`VAR_FLOOR`], so a state held fixed (zero
    /// process noise, zero cross-covariances) shows a 1e-6 sigma, not 0.
    // Index loops mirror the matrix equations in the module docs.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn apply(&mut self, ph: [f64; N], s: f64, nu: f64) {
        if !(s.is_finite() && s > 0.0 && nu.is_finite()) {
            return;
        }
        let inv = 1.0 / s;
        // Only this type's methods write `P`, and each keeps it exactly
        // symmetric: the triangle below relies on it.
        debug_assert!(
            (0..N).all(|i| (0..i).all(|j| self.p[i][j].to_bits() == self.p[j][i].to_bits()))
        );
        for i in 0..N {
            self.x[i] += ph[i] * inv * nu;
        }
        // `(ph_i ph_j)/s` is the same number for (i, j) and (j, i) (the
        // product commutes exactly) and `P` is exactly symmetric on entry,
        // so the upper triangle mirrored is the full square to the bit.
        let p = &mut self.p;
        for i in 0..N {
            for j in i..N {
                let v = p[i][j] - ph[i] * ph[j] * inv;
                p[i][j] = v;
                p[j][i] = v;
            }
        }
        for i in 0..N {
            p[i][i] = p[i][i].max(VAR_FLOOR);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_update_is_bit_identical_to_the_general_one() {
        let mut a = Kalman::new([0.3, 0.03, 0.03]);
        a.predict(Some(0.1), 0.01, [4e-4, 4e-8, 4e-8]);
        a.correct(Sparse::dense([1.0, 0.15, 2.0]), 0.05, 0.4);
        for j in 0..3 {
            let (mut g, mut u) = (a, a);
            let mut h = [0.0; 3];
            h[j] = 1.0;
            g.correct(Sparse::dense(h), 0.02, 0.04);
            u.correct_axis(j, 0.02, 0.04);
            assert_eq!(g, u, "axis {j}");
        }
    }

    #[test]
    fn scalar_update_matches_the_matrix_formula() {
        // One update against K = P h^T / (h P h^T + r) computed by hand on a
        // diagonal P: K = (p0 h0, p1 h1, p2 h2)/s.
        let mut k = Kalman::new([0.5, 0.1, 0.1]);
        let (h, r, nu) = ([1.0, 0.2, 3.0], 0.01, 0.3);
        let d = [0.25, 0.01, 0.01];
        let s = d[0] * h[0] * h[0] + d[1] * h[1] * h[1] + d[2] * h[2] * h[2] + r;
        k.correct(Sparse::dense(h), nu, r);
        for i in 0..3 {
            assert!((k.x[i] - d[i] * h[i] * nu / s).abs() < 1e-15);
            for j in 0..3 {
                let want = if i == j { d[i] } else { 0.0 } - d[i] * h[i] * d[j] * h[j] / s;
                assert!((k.p[i][j] - want).abs() < 1e-15, "{i}{j}");
            }
        }
    }

    /// A four-state filter (the blend uses five): `predict` is `F P F^T + Q dt`
    /// with `F = I - dt e_0 e_1^T`, written out as matrix products here.
    // Index loops mirror the matrix product.
    #[allow(clippy::needless_range_loop)]
    #[test]
    fn four_state_predict_is_the_matrix_product() {
        let mut k = Kalman::new([0.3, 0.03, 0.02, 0.1]);
        k.correct(Sparse::dense([1.0, 0.1, 2.0, -0.5]), 0.05, 0.4);
        let (p0, dt, q) = (k.p, 0.01, [4e-4, 4e-8, 3e-8, 9e-6]);
        let mut f = [[0.0; 4]; 4];
        for (i, row) in f.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        f[0][1] = -dt;
        let mut want = [[0.0; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                let mut v = 0.0;
                for a in 0..4 {
                    for b in 0..4 {
                        v += f[i][a] * p0[a][b] * f[j][b];
                    }
                }
                want[i][j] = v + if i == j { q[i] * dt } else { 0.0 };
            }
        }
        k.predict(Some(0.2), dt, q);
        for i in 0..4 {
            for j in 0..4 {
                assert!((k.p[i][j] - want[i][j]).abs() < 1e-16, "{i}{j}");
            }
        }
    }

    /// Every update keeps `P` exactly symmetric (the product `ph_i ph_j`
    /// commutes in floating point), gated or not.
    #[test]
    fn four_state_updates_keep_p_exactly_symmetric() {
        let mut k = Kalman::new([0.3, 0.03, 0.02, 0.1]);
        for n in 0..200 {
            let x = n as f64 * 0.37;
            k.predict(Some(0.1 * x.sin()), 0.01, [4e-4, 4e-8, 4e-8, 9e-6]);
            k.correct(
                Sparse::dense([1.0, 0.15 * x.cos(), 2.0, -0.3 * x.sin()]),
                0.01 * x.sin(),
                0.04,
            );
            k.correct_gated(Sparse::dense([1.0, 0.0, 0.7, 0.0]), 0.02, 0.01, 5.0);
            if n % 7 == 0 {
                k.correct_axis(2, 0.001, 0.04);
            }
            for i in 0..4 {
                for j in 0..4 {
                    assert_eq!(k.p[i][j].to_bits(), k.p[j][i].to_bits(), "{n}: {i}{j}");
                }
            }
        }
    }
}

#[cfg(test)]
mod rate_tests {
    use super::*;

    /// `predict_rate` with a general `k` is `F P F^T + Q dt` for
    /// `F = I - dt e_0 k^T` (the blend's pitch term: `k = (0, cos, sin, ...)`).
    // Index loops mirror the matrix product.
    #[allow(clippy::needless_range_loop)]
    #[test]
    fn general_rate_predict_is_the_matrix_product() {
        let mut k = Kalman::new([0.3, 0.03, 0.02, 0.1, 0.05]);
        k.correct(Sparse::dense([1.0, 0.1, 2.0, -0.5, 0.3]), 0.05, 0.4);
        let (p0, dt, q) = (k.p, 0.01, [4e-4, 4e-8, 3e-8, 9e-6, 1e-6]);
        let kv = [0.0, 0.995, 0.1, 0.0, 0.4];
        let mut f = [[0.0; 5]; 5];
        for (i, row) in f.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        for j in 0..5 {
            f[0][j] -= dt * kv[j];
        }
        let mut want = [[0.0; 5]; 5];
        for i in 0..5 {
            for j in 0..5 {
                let mut v = 0.0;
                for a in 0..5 {
                    for b in 0..5 {
                        v += f[i][a] * p0[a][b] * f[j][b];
                    }
                }
                want[i][j] = v + if i == j { q[i] * dt } else { 0.0 };
            }
        }
        let x0 = k.x[0];
        k.predict_rate(Some(0.2), Sparse::dense(kv), dt, q);
        assert_eq!(k.x[0], x0 + dt * 0.2);
        for i in 0..5 {
            for j in 0..5 {
                assert!((k.p[i][j] - want[i][j]).abs() < 1e-16, "{i}{j}");
            }
        }
    }
}

#[cfg(test)]
mod sparse_tests {
    use super::*;

    /// Every entry of the state and covariance the same bits (`==` would
    /// not tell -0 from +0).
    fn same_bits<const N: usize>(a: &Kalman<N>, b: &Kalman<N>) -> bool {
        let same = |x: &[f64], y: &[f64]| x.iter().zip(y).all(|(u, v)| u.to_bits() == v.to_bits());
        same(&a.x, &b.x) && (0..N).all(|i| same(&a.p[i], &b.p[i]))
    }

    /// A sparse row gives the dense row's update to the bit (module docs of
    /// [`Sparse`]), in the predict, the plain and the gated update, on a
    /// full covariance; an entry past the states carried is dropped.
    #[test]
    fn sparse_rows_are_the_dense_ones_to_the_bit() {
        let mut a = Kalman::new([0.3, 0.03, 0.02, 0.1, 0.05, 0.01]);
        for n in 0..50 {
            let x = n as f64 * 0.37;
            let h = [1.0, 0.0, 2.0 * x.cos(), -0.3 * x.sin(), 0.0, 0.2];
            let k = [0.0, 0.99, 0.1 * x.sin(), 0.0, 0.0, 0.3 * x.cos()];
            let mut b = a;
            a.predict_rate(Some(0.1), Sparse::dense(k), 0.01, [4e-4; 6]);
            let k9 = [0.0, k[1], k[2], 0.0, 0.0, k[5], 0.0, 0.0, 7.0];
            b.predict_rate(Some(0.1), Sparse::pick([1, 2, 5, 8], k9), 0.01, [4e-4; 6]);
            assert!(same_bits(&a, &b), "predict {n}");
            a.correct(Sparse::dense(h), 0.01 * x.sin(), 0.04);
            b.correct(Sparse::pick([0, 2, 3, 5], h), 0.01 * x.sin(), 0.04);
            assert!(same_bits(&a, &b), "correct {n}");
            let g = [1.0, 0.0, 0.7, 0.0, 0.0, 0.0];
            a.correct_gated(Sparse::dense(g), 0.02, 0.01, 5.0);
            b.correct_gated(Sparse::pick([0, 2], g), 0.02, 0.01, 5.0);
            assert!(same_bits(&a, &b), "gated {n}");
        }
        // Not vacuous: the rows have filled the covariance.
        assert!(a.p[3][5] != 0.0 && a.p[1][3] != 0.0);
    }
}
