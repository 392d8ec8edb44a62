//! The linearised equations of motion `M q'' + v C1 q' + (g K0 + v^2 K2) q = f`
//! of the benchmark bicycle, built from its parameters by Meijaard et al.
//! 2007, Appendix A.
//!
//! `q = [phi, delta]` (roll, steer about the steer axis), `f = [T_phi,
//! T_delta]` (roll torque, steer torque), `v` forward speed of the rear
//! contact point, `g` gravity. The matrices are constant: speed enters only
//! through the factors `v` and `v^2`.

use super::{BenchmarkParams, WhippleError};

/// Intermediate quantities of Appendix A, kept for inspection and tests.
///
/// Subscript T: the whole bicycle as one rigid body (steer locked), about
/// the rear contact point. Subscript A: the front assembly (front frame H
/// plus front wheel F). All in the paper's frame (x forward, z down, origin
/// at the rear contact point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AppendixA {
    /// Total mass `mT = mR + mB + mH + mF`, kg.
    pub m_t: f64,
    /// Total centre of mass `xT = (xB mB + xH mH + w mF) / mT`, m.
    pub x_t: f64,
    /// Total centre of mass `zT = (-rR mR + zB mB + zH mH - rF mF) / mT`, m.
    pub z_t: f64,
    /// `ITxx = IRxx + IBxx + IHxx + IFxx + mR rR^2 + mB zB^2 + mH zH^2 + mF rF^2`, kg m^2.
    pub i_txx: f64,
    /// `ITxz = IBxz + IHxz - mB xB zB - mH xH zH + mF w rF`, kg m^2.
    pub i_txz: f64,
    /// `ITzz = IRzz + IBzz + IHzz + IFzz + mB xB^2 + mH xH^2 + mF w^2`
    /// (wheels axisymmetric: `IRzz = IRxx`, `IFzz = IFxx`), kg m^2.
    pub i_tzz: f64,
    /// Front assembly mass `mA = mH + mF`, kg.
    pub m_a: f64,
    /// `xA = (xH mH + w mF) / mA`, m.
    pub x_a: f64,
    /// `zA = (zH mH - rF mF) / mA`, m.
    pub z_a: f64,
    /// `IAxx = IHxx + IFxx + mH (zH - zA)^2 + mF (rF + zA)^2`, kg m^2.
    pub i_axx: f64,
    /// `IAxz = IHxz - mH (xH - xA)(zH - zA) + mF (w - xA)(rF + zA)`, kg m^2.
    pub i_axz: f64,
    /// `IAzz = IHzz + IFzz + mH (xH - xA)^2 + mF (w - xA)^2`, kg m^2.
    pub i_azz: f64,
    /// Perpendicular distance of the front assembly's centre of mass ahead
    /// of the steer axis, `uA = (xA - w - c) cos(lambda) - zA sin(lambda)`, m.
    pub u_a: f64,
    /// Front assembly inertia about the steer axis,
    /// `IAll = mA uA^2 + IAxx sin^2 + 2 IAxz sin cos + IAzz cos^2` (of lambda), kg m^2.
    pub i_all: f64,
    /// Product of inertia steer axis / x, `IAlx = -mA uA zA + IAxx sin(lambda) + IAxz cos(lambda)`, kg m^2.
    pub i_alx: f64,
    /// Product of inertia steer axis / z, `IAlz = mA uA xA + IAxz sin(lambda) + IAzz cos(lambda)`, kg m^2.
    pub i_alz: f64,
    /// Ratio of front-contact lateral motion to steer angle per wheelbase, `mu = (c / w) cos(lambda)`.
    pub mu: f64,
    /// Rear wheel gyrostatic coefficient `SR = IRyy / rR`, kg m.
    pub s_r: f64,
    /// Front wheel gyrostatic coefficient `SF = IFyy / rF`, kg m.
    pub s_f: f64,
    /// `ST = SR + SF`, kg m.
    pub s_t: f64,
    /// Static moment of the steer axis, `SA = mA uA + mu mT xT`, kg m.
    pub s_a: f64,
}

impl AppendixA {
    /// Evaluates Appendix A from the parameters (no validation here).
    pub fn from_params(p: &BenchmarkParams) -> Self {
        let (sin_l, cos_l) = p.lambda.sin_cos();
        let m_t = p.m_r + p.m_b + p.m_h + p.m_f;
        let x_t = (p.x_b * p.m_b + p.x_h * p.m_h + p.w * p.m_f) / m_t;
        let z_t = (-p.r_r * p.m_r + p.z_b * p.m_b + p.z_h * p.m_h - p.r_f * p.m_f) / m_t;
        let i_txx = p.i_rxx
            + p.i_bxx
            + p.i_hxx
            + p.i_fxx
            + p.m_r * p.r_r * p.r_r
            + p.m_b * p.z_b * p.z_b
            + p.m_h * p.z_h * p.z_h
            + p.m_f * p.r_f * p.r_f;
        let i_txz =
            p.i_bxz + p.i_hxz - p.m_b * p.x_b * p.z_b - p.m_h * p.x_h * p.z_h + p.m_f * p.w * p.r_f;
        let i_tzz = p.i_rxx
            + p.i_bzz
            + p.i_hzz
            + p.i_fxx
            + p.m_b * p.x_b * p.x_b
            + p.m_h * p.x_h * p.x_h
            + p.m_f * p.w * p.w;

        let m_a = p.m_h + p.m_f;
        let x_a = (p.x_h * p.m_h + p.w * p.m_f) / m_a;
        let z_a = (p.z_h * p.m_h - p.r_f * p.m_f) / m_a;
        let i_axx = p.i_hxx
            + p.i_fxx
            + p.m_h * (p.z_h - z_a) * (p.z_h - z_a)
            + p.m_f * (p.r_f + z_a) * (p.r_f + z_a);
        let i_axz =
            p.i_hxz - p.m_h * (p.x_h - x_a) * (p.z_h - z_a) + p.m_f * (p.w - x_a) * (p.r_f + z_a);
        let i_azz = p.i_hzz
            + p.i_fxx
            + p.m_h * (p.x_h - x_a) * (p.x_h - x_a)
            + p.m_f * (p.w - x_a) * (p.w - x_a);

        let u_a = (x_a - p.w - p.c) * cos_l - z_a * sin_l;
        let i_all = m_a * u_a * u_a
            + i_axx * sin_l * sin_l
            + 2.0 * i_axz * sin_l * cos_l
            + i_azz * cos_l * cos_l;
        let i_alx = -m_a * u_a * z_a + i_axx * sin_l + i_axz * cos_l;
        let i_alz = m_a * u_a * x_a + i_axz * sin_l + i_azz * cos_l;

        let mu = p.c / p.w * cos_l;
        let s_r = p.i_ryy / p.r_r;
        let s_f = p.i_fyy / p.r_f;
        let s_t = s_r + s_f;
        let s_a = m_a * u_a + mu * m_t * x_t;
        Self {
            m_t,
            x_t,
            z_t,
            i_txx,
            i_txz,
            i_tzz,
            m_a,
            x_a,
            z_a,
            i_axx,
            i_axz,
            i_azz,
            u_a,
            i_all,
            i_alx,
            i_alz,
            mu,
            s_r,
            s_f,
            s_t,
            s_a,
        }
    }
}

/// The linearised bicycle `M q'' + v C1 q' + (g K0 + v^2 K2) q = f`,
/// `q = [phi, delta]`, rows = [roll equation, steer equation].
///
/// Entries (Meijaard et al. 2007, eqs. A20-A27, `l` = lambda, `s`/`c` its
/// sine/cosine):
///
/// ```text
/// M    = [[ITxx,                 IAlx + mu ITxz],
///         [IAlx + mu ITxz,       IAll + 2 mu IAlz + mu^2 ITzz]]
/// K0   = [[mT zT,  -SA],
///         [-SA,    -SA s]]
/// K2   = [[0,  (ST - mT zT) c / w],
///         [0,  (SA + SF s) c / w]]
/// C1   = [[0,                    mu ST + SF c + ITxz c / w - mu mT zT],
///         [-(mu ST + SF c),      IAlz c / w + mu (SA + ITzz c / w)]]
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearModel {
    /// Mass matrix `M`, kg m^2.
    pub m: [[f64; 2]; 2],
    /// Speed-proportional (gyroscopic and kinematic) damping `C1`, kg m.
    pub c1: [[f64; 2]; 2],
    /// Gravity-proportional stiffness `K0`, kg m.
    pub k0: [[f64; 2]; 2],
    /// Speed-squared stiffness `K2`, kg.
    pub k2: [[f64; 2]; 2],
    /// Gravity `g` the model was built with, m/s^2.
    pub g: f64,
}

impl LinearModel {
    /// Validates the parameters, evaluates Appendix A and assembles the four
    /// matrices; fails if a parameter is unphysical or `M` is not positive
    /// definite.
    pub fn from_params(p: &BenchmarkParams) -> Result<Self, WhippleError> {
        p.validate()?;
        let a = AppendixA::from_params(p);
        let (sin_l, cos_l) = p.lambda.sin_cos();
        let m_phi_delta = a.i_alx + a.mu * a.i_txz;
        let m = [
            [a.i_txx, m_phi_delta],
            [
                m_phi_delta,
                a.i_all + 2.0 * a.mu * a.i_alz + a.mu * a.mu * a.i_tzz,
            ],
        ];
        let k0 = [[a.m_t * a.z_t, -a.s_a], [-a.s_a, -a.s_a * sin_l]];
        let k2 = [
            [0.0, (a.s_t - a.m_t * a.z_t) * cos_l / p.w],
            [0.0, (a.s_a + a.s_f * sin_l) * cos_l / p.w],
        ];
        let c1 = [
            [
                0.0,
                a.mu * a.s_t + a.s_f * cos_l + a.i_txz * cos_l / p.w - a.mu * a.m_t * a.z_t,
            ],
            [
                -(a.mu * a.s_t + a.s_f * cos_l),
                a.i_alz * cos_l / p.w + a.mu * (a.s_a + a.i_tzz * cos_l / p.w),
            ],
        ];
        let det_m = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let positive_definite = m[0][0] > 0.0 && det_m > 0.0 && det_m.is_finite();
        if !positive_definite {
            return Err(WhippleError::SingularMassMatrix { m });
        }
        Ok(Self {
            m,
            c1,
            k0,
            k2,
            g: p.g,
        })
    }

    /// Total stiffness at speed `v`: `K(v) = g K0 + v^2 K2`.
    pub fn stiffness(&self, v: f64) -> [[f64; 2]; 2] {
        let mut k = [[0.0; 2]; 2];
        for (i, row) in k.iter_mut().enumerate() {
            for (j, kij) in row.iter_mut().enumerate() {
                *kij = self.g * self.k0[i][j] + v * v * self.k2[i][j];
            }
        }
        k
    }

    /// Coefficients `[a0, a1, a2, a3, a4]` (ascending powers of `s`) of the
    /// characteristic quartic `det(M s^2 + v C1 s + g K0 + v^2 K2)`.
    ///
    /// With `P_ij(s) = M_ij s^2 + v C1_ij s + K_ij` the determinant is
    /// `P_00 P_11 - P_01 P_10`, and each product of two quadratics
    /// `(a s^2 + b s + c)(d s^2 + e s + f)` has coefficients
    /// `[cf, bf + ce, af + be + cd, ae + bd, ad]`. `a0 = det K(v)` vanishes
    /// exactly where a real root crosses zero (the capsize boundary) and
    /// `a4 = det M > 0`.
    pub fn characteristic_polynomial(&self, v: f64) -> [f64; 5] {
        let k = self.stiffness(v);
        let quad = |i: usize, j: usize| [k[i][j], v * self.c1[i][j], self.m[i][j]];
        let product = |p: [f64; 3], q: [f64; 3]| {
            [
                p[0] * q[0],
                p[1] * q[0] + p[0] * q[1],
                p[2] * q[0] + p[1] * q[1] + p[0] * q[2],
                p[2] * q[1] + p[1] * q[2],
                p[2] * q[2],
            ]
        };
        let diag = product(quad(0, 0), quad(1, 1));
        let off = product(quad(0, 1), quad(1, 0));
        core::array::from_fn(|n| diag[n] - off[n])
    }
}
