//! The 25 design parameters of the benchmark bicycle (Meijaard et al. 2007,
//! Table 1) and their physical checks.
//!
//! Frame of the parameters: origin at the rear-wheel contact point P, x
//! forward, y right, z down (the project's FRD). A rear body centre of mass
//! above the road therefore has `zB < 0`. Inertias are about each body's
//! own centre of mass, in that frame; by the bodies' lateral symmetry only
//! the xx, yy, zz and xz entries are non-zero, and the wheels are
//! axisymmetric (`Izz = Ixx`).

use serde::Deserialize;

use super::WhippleError;

/// Design parameters of the Whipple-Carvallo bicycle, SI units.
///
/// TOML keys are the paper's symbols (`w`, `c`, `lambda`, `g`, `rR`, `mR`,
/// `IRxx`, `IRyy`, `xB`, `zB`, `mB`, `IBxx`, `IByy`, `IBzz`, `IBxz`, `xH`,
/// `zH`, `mH`, `IHxx`, `IHyy`, `IHzz`, `IHxz`, `rF`, `mF`, `IFxx`, `IFyy`);
/// any subset may be given, the rest keep the benchmark values of
/// [`Default`].
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BenchmarkParams {
    /// Wheelbase `w`, m.
    pub w: f64,
    /// Trail `c`, m (positive: front contact behind the steer-axis ground point).
    pub c: f64,
    /// Steer-axis tilt `lambda` from the vertical, rad (the head angle is pi/2 - lambda).
    pub lambda: f64,
    /// Gravitational acceleration `g`, m/s^2.
    pub g: f64,
    /// Rear wheel radius `rR`, m.
    #[serde(rename = "rR")]
    pub r_r: f64,
    /// Rear wheel mass `mR`, kg.
    #[serde(rename = "mR")]
    pub m_r: f64,
    /// Rear wheel inertia about a diameter `IRxx` (= `IRzz`), kg m^2.
    #[serde(rename = "IRxx")]
    pub i_rxx: f64,
    /// Rear wheel polar (spin) inertia `IRyy`, kg m^2.
    #[serde(rename = "IRyy")]
    pub i_ryy: f64,
    /// Rear body (frame + rider) centre of mass, forward of P, `xB`, m.
    #[serde(rename = "xB")]
    pub x_b: f64,
    /// Rear body centre of mass, down from P, `zB`, m (negative: above the road).
    #[serde(rename = "zB")]
    pub z_b: f64,
    /// Rear body mass `mB`, kg.
    #[serde(rename = "mB")]
    pub m_b: f64,
    /// Rear body inertia `IBxx`, kg m^2.
    #[serde(rename = "IBxx")]
    pub i_bxx: f64,
    /// Rear body inertia `IByy`, kg m^2.
    #[serde(rename = "IByy")]
    pub i_byy: f64,
    /// Rear body inertia `IBzz`, kg m^2.
    #[serde(rename = "IBzz")]
    pub i_bzz: f64,
    /// Rear body product of inertia `IBxz`, kg m^2.
    #[serde(rename = "IBxz")]
    pub i_bxz: f64,
    /// Front frame (fork + handlebar) centre of mass, forward of P, `xH`, m.
    #[serde(rename = "xH")]
    pub x_h: f64,
    /// Front frame centre of mass, down from P, `zH`, m.
    #[serde(rename = "zH")]
    pub z_h: f64,
    /// Front frame mass `mH`, kg.
    #[serde(rename = "mH")]
    pub m_h: f64,
    /// Front frame inertia `IHxx`, kg m^2.
    #[serde(rename = "IHxx")]
    pub i_hxx: f64,
    /// Front frame inertia `IHyy`, kg m^2.
    #[serde(rename = "IHyy")]
    pub i_hyy: f64,
    /// Front frame inertia `IHzz`, kg m^2.
    #[serde(rename = "IHzz")]
    pub i_hzz: f64,
    /// Front frame product of inertia `IHxz`, kg m^2.
    #[serde(rename = "IHxz")]
    pub i_hxz: f64,
    /// Front wheel radius `rF`, m.
    #[serde(rename = "rF")]
    pub r_f: f64,
    /// Front wheel mass `mF`, kg.
    #[serde(rename = "mF")]
    pub m_f: f64,
    /// Front wheel inertia about a diameter `IFxx` (= `IFzz`), kg m^2.
    #[serde(rename = "IFxx")]
    pub i_fxx: f64,
    /// Front wheel polar (spin) inertia `IFyy`, kg m^2.
    #[serde(rename = "IFyy")]
    pub i_fyy: f64,
}

impl Default for BenchmarkParams {
    /// The benchmark bicycle of Meijaard et al. 2007, Table 1.
    fn default() -> Self {
        Self {
            w: 1.02,
            c: 0.08,
            lambda: core::f64::consts::PI / 10.0,
            g: 9.81,
            r_r: 0.3,
            m_r: 2.0,
            i_rxx: 0.0603,
            i_ryy: 0.12,
            x_b: 0.3,
            z_b: -0.9,
            m_b: 85.0,
            i_bxx: 9.2,
            i_byy: 11.0,
            i_bzz: 2.8,
            i_bxz: 2.4,
            x_h: 0.9,
            z_h: -0.7,
            m_h: 4.0,
            i_hxx: 0.05892,
            i_hyy: 0.06,
            i_hzz: 0.00708,
            // Negative in Table 1; with +0.00756 the mass matrix entry M_phi_delta
            // comes out 2.3349 instead of the printed 2.31941332208709.
            i_hxz: -0.00756,
            r_f: 0.35,
            m_f: 3.0,
            i_fxx: 0.1405,
            i_fyy: 0.28,
        }
    }
}

/// Inertia of one laterally symmetric body: `[[xx, 0, xz], [0, yy, 0], [xz, 0, zz]]`.
struct SymmetricInertia {
    body: &'static str,
    names: [&'static str; 4],
    xx: f64,
    yy: f64,
    zz: f64,
    xz: f64,
}

impl SymmetricInertia {
    /// Positive semidefinite iff `yy >= 0` and the xz block has non-negative
    /// diagonal and determinant `xx*zz - xz^2 >= 0`. Then the principal
    /// moments `yy` and `(xx+zz)/2 +- sqrt(((xx-zz)/2)^2 + xz^2)` must obey
    /// the triangle inequality `I_i + I_j >= I_k` of a real mass distribution.
    fn check(&self) -> Result<(), WhippleError> {
        let [nxx, nyy, nzz, nxz] = self.names;
        let not_psd = |detail: String| WhippleError::InertiaNotPositive {
            body: self.body,
            detail,
        };
        for (name, value) in [(nxx, self.xx), (nyy, self.yy), (nzz, self.zz)] {
            if value < 0.0 {
                return Err(not_psd(format!("{name} = {value} < 0")));
            }
        }
        let det = self.xx * self.zz - self.xz * self.xz;
        if det < 0.0 {
            return Err(not_psd(format!(
                "{nxx}*{nzz} - {nxz}^2 = {det} < 0 ({nxz} = {} is too large)",
                self.xz
            )));
        }
        let mean = 0.5 * (self.xx + self.zz);
        let radius = (0.5 * (self.xx - self.zz)).hypot(self.xz);
        let principal = [self.yy, mean + radius, mean - radius];
        // Relative slack for parameters rounded when they were measured.
        let slack = 1e-9 * (principal[0] + principal[1] + principal[2]);
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            if principal[i] + principal[j] + slack < principal[k] {
                return Err(WhippleError::InertiaNotRealisable {
                    body: self.body,
                    detail: format!(
                        "principal moments {principal:?} (from {nxx}, {nyy}, {nzz}, {nxz}) break I1 + I2 >= I3"
                    ),
                });
            }
        }
        Ok(())
    }
}

impl BenchmarkParams {
    /// Parses a TOML table of parameter overrides (any subset of the keys;
    /// the rest stay at the benchmark values), then [`validate`](Self::validate)s.
    pub fn from_toml_str(text: &str) -> Result<Self, WhippleError> {
        let params: Self = toml::from_str(text)?;
        params.validate()?;
        Ok(params)
    }

    /// Every parameter with its paper symbol, in Table 1 order.
    pub fn named(&self) -> [(&'static str, f64); 26] {
        [
            ("w", self.w),
            ("c", self.c),
            ("lambda", self.lambda),
            ("g", self.g),
            ("rR", self.r_r),
            ("mR", self.m_r),
            ("IRxx", self.i_rxx),
            ("IRyy", self.i_ryy),
            ("xB", self.x_b),
            ("zB", self.z_b),
            ("mB", self.m_b),
            ("IBxx", self.i_bxx),
            ("IByy", self.i_byy),
            ("IBzz", self.i_bzz),
            ("IBxz", self.i_bxz),
            ("xH", self.x_h),
            ("zH", self.z_h),
            ("mH", self.m_h),
            ("IHxx", self.i_hxx),
            ("IHyy", self.i_hyy),
            ("IHzz", self.i_hzz),
            ("IHxz", self.i_hxz),
            ("rF", self.r_f),
            ("mF", self.m_f),
            ("IFxx", self.i_fxx),
            ("IFyy", self.i_fyy),
        ]
    }

    /// Checks physical sense: every value finite; wheelbase, gravity, wheel
    /// radii and the four masses strictly positive; `|lambda| < pi/2`; each
    /// body's inertia matrix positive semidefinite and realisable (principal
    /// moments obey the triangle inequality). The wheels are axisymmetric,
    /// so their matrices are `diag(Ixx, Iyy, Ixx)`.
    pub fn validate(&self) -> Result<(), WhippleError> {
        for (name, value) in self.named() {
            if !value.is_finite() {
                return Err(WhippleError::NotFinite { name, value });
            }
        }
        let positive = [
            ("w", self.w),
            ("g", self.g),
            ("rR", self.r_r),
            ("mR", self.m_r),
            ("mB", self.m_b),
            ("mH", self.m_h),
            ("rF", self.r_f),
            ("mF", self.m_f),
        ];
        for (name, value) in positive {
            if value <= 0.0 {
                return Err(WhippleError::NotPositive { name, value });
            }
        }
        if self.lambda.abs() >= core::f64::consts::FRAC_PI_2 {
            return Err(WhippleError::SteerAxisTilt { value: self.lambda });
        }
        let bodies = [
            SymmetricInertia {
                body: "rear wheel",
                names: ["IRxx", "IRyy", "IRxx", "0"],
                xx: self.i_rxx,
                yy: self.i_ryy,
                zz: self.i_rxx,
                xz: 0.0,
            },
            SymmetricInertia {
                body: "rear body",
                names: ["IBxx", "IByy", "IBzz", "IBxz"],
                xx: self.i_bxx,
                yy: self.i_byy,
                zz: self.i_bzz,
                xz: self.i_bxz,
            },
            SymmetricInertia {
                body: "front frame",
                names: ["IHxx", "IHyy", "IHzz", "IHxz"],
                xx: self.i_hxx,
                yy: self.i_hyy,
                zz: self.i_hzz,
                xz: self.i_hxz,
            },
            SymmetricInertia {
                body: "front wheel",
                names: ["IFxx", "IFyy", "IFxx", "0"],
                xx: self.i_fxx,
                yy: self.i_fyy,
                zz: self.i_fxx,
                xz: 0.0,
            },
        ];
        bodies.iter().try_for_each(SymmetricInertia::check)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn benchmark_is_valid() {
        assert!(BenchmarkParams::default().validate().is_ok());
    }

    #[test]
    fn a_product_of_inertia_too_large_is_named() {
        // IBxx*IBzz = 25.76, so IBxz = 5.1 gives a negative determinant.
        let p = BenchmarkParams {
            i_bxz: 5.1,
            ..Default::default()
        };
        match p.validate() {
            Err(WhippleError::InertiaNotPositive { body, detail }) => {
                assert_eq!(body, "rear body");
                assert!(detail.contains("IBxz"), "{detail}");
            }
            other => panic!("expected InertiaNotPositive, got {other:?}"),
        }
    }

    #[test]
    fn a_wheel_spinning_too_heavily_is_not_realisable() {
        // A thin disc has Iyy = 2 Ixx at most; 3 Ixx is impossible.
        let p = BenchmarkParams {
            i_fyy: 3.0 * 0.1405,
            ..Default::default()
        };
        assert!(matches!(
            p.validate(),
            Err(WhippleError::InertiaNotRealisable {
                body: "front wheel",
                ..
            })
        ));
    }
}
