//! Eigenvalues of the linearised bicycle at a forward speed.
//!
//! With the state `x = [phi, delta, phi', delta']` the equations of motion
//! become `x' = A x` with
//!
//! ```text
//! A = [[ 0,                      I           ],
//!      [ -M^-1 (g K0 + v^2 K2),  -v M^-1 C1  ]]
//! ```
//!
//! whose eigenvalues are the roots of `det(M s^2 + v C1 s + g K0 + v^2 K2) = 0`.
//! They are computed by a real Schur decomposition of `A` (backward stable)
//! and then polished by Newton's method on that quartic, which removes the
//! error the Schur iteration accumulates relative to the largest eigenvalue
//! (the castering root, up to ~25 s^-1 at 10 m/s) from the small ones.

use nalgebra::{Complex, Matrix4, Schur};

use super::LinearModel;

/// Iteration cap for the Schur decomposition; a 4x4 converges in a few dozen.
const SCHUR_MAX_ITER: usize = 10_000;
/// Newton steps per root; convergence is quadratic, so a handful suffice.
const NEWTON_MAX_ITER: usize = 8;

impl LinearModel {
    /// First-order state matrix `A(v)` for `x = [phi, delta, phi', delta']`.
    pub fn state_matrix(&self, v: f64) -> Matrix4<f64> {
        let [[m00, m01], [m10, m11]] = self.m;
        let det = m00 * m11 - m01 * m10;
        // M is positive definite (checked at construction), so det > 0.
        let m_inv = [[m11 / det, -m01 / det], [-m10 / det, m00 / det]];
        let k = self.stiffness(v);
        let mut a = Matrix4::zeros();
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        for i in 0..2 {
            for j in 0..2 {
                let mut mk = 0.0;
                let mut mc = 0.0;
                for (n, row) in m_inv[i].iter().enumerate() {
                    mk += row * k[n][j];
                    mc += row * self.c1[n][j];
                }
                a[(2 + i, j)] = -mk;
                a[(2 + i, 2 + j)] = -v * mc;
            }
        }
        a
    }

    /// The four eigenvalues at forward speed `v` (m/s), in ascending order
    /// of real part, ties (a conjugate pair) by ascending imaginary part, so
    /// a pair appears as `[re - i im, re + i im]`. Real eigenvalues have an
    /// imaginary part of exactly zero; complex ones come in exact conjugate
    /// pairs. A non-finite `v` gives four NaNs.
    ///
    /// For the benchmark at 5 m/s this is `[castering, weave-, weave+,
    /// capsize]`; use [`LinearModel::modes`] to name them at any speed.
    pub fn eigenvalues(&self, v: f64) -> [Complex<f64>; 4] {
        let nan = Complex::new(f64::NAN, f64::NAN);
        if !v.is_finite() {
            return [nan; 4];
        }
        let poly = self.characteristic_polynomial(v);
        let raw = match Schur::try_new(self.state_matrix(v), f64::EPSILON, SCHUR_MAX_ITER) {
            Some(schur) => {
                let e = schur.complex_eigenvalues();
                [e[0], e[1], e[2], e[3]]
            }
            None => durand_kerner(&poly),
        };
        let mut roots = polish_all(&poly, raw);
        roots.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        roots
    }
}

/// `(p(z), p'(z))` by Horner's scheme, coefficients ascending.
fn horner(poly: &[f64; 5], z: Complex<f64>) -> (Complex<f64>, Complex<f64>) {
    let mut p = Complex::new(poly[4], 0.0);
    let mut dp = Complex::new(0.0, 0.0);
    for &a in poly[..4].iter().rev() {
        dp = dp * z + p;
        p = p * z + a;
    }
    (p, dp)
}

/// Newton's method on the quartic, keeping a step only while it lowers
/// `|p|`: near a double root (the weave's birth from two real roots at
/// ~0.68 m/s on the benchmark) Newton stalls at ~sqrt(eps) and the Schur
/// value may already be the better one.
fn polish(poly: &[f64; 5], z0: Complex<f64>, real: bool) -> Complex<f64> {
    let mut z = z0;
    let mut residual = horner(poly, z).0.norm();
    for _ in 0..NEWTON_MAX_ITER {
        let (p, dp) = horner(poly, z);
        if dp.norm() == 0.0 || residual == 0.0 {
            break;
        }
        let mut step = p / dp;
        if real {
            step.im = 0.0;
        }
        let next = z - step;
        let next_residual = horner(poly, next).0.norm();
        if next_residual.is_nan() || next_residual >= residual {
            break;
        }
        z = next;
        residual = next_residual;
        if step.norm() <= f64::EPSILON * z.norm() {
            break;
        }
    }
    z
}

/// Polishes real roots along the real axis and each complex pair through
/// its upper member, rebuilding the lower one as the exact conjugate (the
/// quartic has real coefficients). Roots that do not pair up are polished
/// one by one.
fn polish_all(poly: &[f64; 5], raw: [Complex<f64>; 4]) -> [Complex<f64>; 4] {
    let upper = raw.iter().filter(|z| z.im > 0.0).count();
    let lower = raw.iter().filter(|z| z.im < 0.0).count();
    if upper != lower {
        return raw.map(|z| polish(poly, z, false));
    }
    let mut out = raw;
    let mut n = 0;
    for z in raw {
        if z.im == 0.0 {
            out[n] = polish(poly, z, true);
            n += 1;
        } else if z.im > 0.0 {
            let p = polish(poly, z, false);
            out[n] = p;
            out[n + 1] = p.conj();
            n += 2;
        }
    }
    out
}

/// Fallback root finder (Weierstrass / Durand-Kerner simultaneous
/// iteration) for the monic quartic, used only if the Schur iteration does
/// not converge. Roots start on a circle of radius the Cauchy bound
/// `1 + max |a_k / a4|`, at angles that break the real-axis symmetry.
fn durand_kerner(poly: &[f64; 5]) -> [Complex<f64>; 4] {
    let lead = poly[4];
    let monic: [f64; 5] = core::array::from_fn(|k| poly[k] / lead);
    let bound = 1.0 + monic[..4].iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    let seed = Complex::from_polar(1.0, 0.4);
    let mut z: [Complex<f64>; 4] = core::array::from_fn(|k| seed.powi(k as i32 * 2 + 1) * bound);
    for _ in 0..500 {
        let mut moved = 0.0_f64;
        for i in 0..4 {
            let mut denom = Complex::new(1.0, 0.0);
            for (j, zj) in z.iter().enumerate() {
                if j != i {
                    denom *= z[i] - zj;
                }
            }
            if denom.norm() == 0.0 {
                continue;
            }
            let step = horner(&monic, z[i]).0 / denom;
            z[i] -= step;
            moved = moved.max(step.norm());
        }
        if moved <= f64::EPSILON * bound {
            break;
        }
    }
    // Snap numerically real roots onto the axis so they polish as real.
    z.map(|r| {
        if r.im.abs() <= 1e-9 * r.norm().max(1.0) {
            Complex::new(r.re, 0.0)
        } else {
            r
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(s + 2)(s - 3)(s^2 + 2 s + 5)`: roots -2, 3, -1 +- 2i.
    const POLY: [f64; 5] = [-30.0, -17.0, -3.0, 1.0, 1.0];

    #[test]
    fn durand_kerner_finds_a_known_quartic() {
        let mut roots = polish_all(&POLY, durand_kerner(&POLY));
        roots.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        let want = [
            Complex::new(-2.0, 0.0),
            Complex::new(-1.0, -2.0),
            Complex::new(-1.0, 2.0),
            Complex::new(3.0, 0.0),
        ];
        for (got, want) in roots.iter().zip(want) {
            // Polished simple roots of an integer polynomial: a few ulps.
            assert!((got - want).norm() < 1e-14, "{roots:?}");
        }
    }

    #[test]
    fn newton_recovers_a_perturbed_root() {
        let z = polish(&POLY, Complex::new(3.001, 0.0), true);
        assert!((z.re - 3.0).abs() < 1e-15 && z.im == 0.0, "{z}");
    }
}
