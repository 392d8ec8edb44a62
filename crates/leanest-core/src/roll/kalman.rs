//! The blend's three-state Kalman core, `x = [phi, b_x, b_z]`, written out
//! for the structure of its matrices (see [`super::blend`] for the model).
//!
//! **Predict.** `F = [[1, -dt, 0], [0, 1, 0], [0, 0, 1]]`, so `F P F^T` only
//! touches the first row and column:
//!
//! ```text
//! P00 += -2 dt P01 + dt^2 P11,   P0j -= dt P1j (j = 1, 2),   P += diag(q_r, q_b, q_b) dt
//! ```
//!
//! **Correct** with a scalar measurement row `h`: `K = P h^T / s`,
//! `s = h P h^T + r`, `x += K nu`, `P -= K (P h^T)^T`. The update term
//! `ph_i ph_j / s` is symmetric, so only the upper triangle is computed and
//! mirrored: `P` stays exactly symmetric without a separate pass. A row that
//! is a unit vector `e_j` (the straight-running pseudo-measurements) needs no
//! product at all: `P h^T` is column `j` and `s = P_jj + r`, bit-identical to
//! the general product for a finite `P`.

/// State and covariance (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Kalman3 {
    pub x: [f64; 3],
    pub p: [[f64; 3]; 3],
}

impl Kalman3 {
    /// Roll 0, biases 0, diagonal covariance `(sr^2, sb^2, sb^2)`.
    pub fn new(sr: f64, sb: f64) -> Self {
        Kalman3 {
            x: [0.0; 3],
            p: [
                [sr * sr, 0.0, 0.0],
                [0.0, sb * sb, 0.0],
                [0.0, 0.0, sb * sb],
            ],
        }
    }

    /// Propagate over `dt` with the roll rate `wx` (bias-uncorrected by the
    /// filter's own `b_x`; `None`: roll held) and densities `qr`, `qb`.
    #[inline]
    pub fn predict(&mut self, wx: Option<f64>, dt: f64, qr: f64, qb: f64) {
        if let Some(w) = wx {
            self.x[0] += dt * (w - self.x[1]);
        }
        let p = &mut self.p;
        p[0][0] += -2.0 * dt * p[0][1] + dt * dt * p[1][1];
        p[0][1] -= dt * p[1][1];
        p[0][2] -= dt * p[1][2];
        p[1][0] = p[0][1];
        p[2][0] = p[0][2];
        p[0][0] += qr * dt;
        p[1][1] += qb * dt;
        p[2][2] += qb * dt;
    }

    /// `P h^T` and the innovation variance `s = h P h^T + r`.
    #[inline]
    pub fn innovation(&self, h: [f64; 3], r: f64) -> ([f64; 3], f64) {
        let p = &self.p;
        let ph: [f64; 3] =
            core::array::from_fn(|i| p[i][0] * h[0] + p[i][1] * h[1] + p[i][2] * h[2]);
        (ph, h[0] * ph[0] + h[1] * ph[1] + h[2] * ph[2] + r)
    }

    /// Scalar update with row `h`, innovation `nu`, variance `r`.
    #[inline]
    pub fn correct(&mut self, h: [f64; 3], nu: f64, r: f64) {
        let (ph, s) = self.innovation(h, r);
        self.apply(ph, s, nu);
    }

    /// [`Self::correct`] unless the normalised innovation `nu^2/s` exceeds
    /// `gate^2` (an outlier).
    #[inline]
    pub fn correct_gated(&mut self, h: [f64; 3], nu: f64, r: f64, gate: f64) {
        let (ph, s) = self.innovation(h, r);
        if nu * nu <= gate * gate * s {
            self.apply(ph, s, nu);
        }
    }

    /// [`Self::correct`] with `h = e_j` (module docs).
    #[inline]
    pub fn correct_axis(&mut self, j: usize, nu: f64, r: f64) {
        let p = &self.p;
        let ph = [p[0][j], p[1][j], p[2][j]];
        let s = ph[j] + r;
        self.apply(ph, s, nu);
    }

    /// `x += K nu`, `P -= K (P h^T)^T` with `K = P h^T / s`, upper triangle
    /// mirrored; a non-positive or non-finite `s` or `nu` is skipped.
    // Index loops mirror the matrix equations in the module docs.
    #[allow(clippy::needless_range_loop)]
    #[inline]
    fn apply(&mut self, ph: [f64; 3], s: f64, nu: f64) {
        if !(s.is_finite() && s > 0.0 && nu.is_finite()) {
            return;
        }
        let inv = 1.0 / s;
        let k = [ph[0] * inv, ph[1] * inv, ph[2] * inv];
        let p = &mut self.p;
        for i in 0..3 {
            self.x[i] += k[i] * nu;
            for j in i..3 {
                let v = p[i][j] - k[i] * ph[j];
                p[i][j] = v;
                p[j][i] = v;
            }
            p[i][i] = p[i][i].max(1e-12);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_update_is_bit_identical_to_the_general_one() {
        let mut a = Kalman3::new(0.3, 0.03);
        a.predict(Some(0.1), 0.01, 4e-4, 4e-8);
        a.correct([1.0, 0.15, 2.0], 0.05, 0.4);
        for j in 0..3 {
            let (mut g, mut u) = (a, a);
            let mut h = [0.0; 3];
            h[j] = 1.0;
            g.correct(h, 0.02, 0.04);
            u.correct_axis(j, 0.02, 0.04);
            assert_eq!(g, u, "axis {j}");
        }
    }

    #[test]
    fn scalar_update_matches_the_matrix_formula() {
        // One update against K = P h^T / (h P h^T + r) computed by hand on a
        // diagonal P: K = (p0 h0, p1 h1, p2 h2)/s.
        let mut k = Kalman3::new(0.5, 0.1);
        let (h, r, nu) = ([1.0, 0.2, 3.0], 0.01, 0.3);
        let d = [0.25, 0.01, 0.01];
        let s = d[0] * h[0] * h[0] + d[1] * h[1] * h[1] + d[2] * h[2] * h[2] + r;
        k.correct(h, nu, r);
        for i in 0..3 {
            assert!((k.x[i] - d[i] * h[i] * nu / s).abs() < 1e-15);
            for j in 0..3 {
                let want = if i == j { d[i] } else { 0.0 } - d[i] * h[i] * d[j] * h[j] / s;
                assert!((k.p[i][j] - want).abs() < 1e-15, "{i}{j}");
            }
        }
    }
}
