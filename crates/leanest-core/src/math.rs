//! The elementary functions every estimator uses, from one place.
//!
//! With the `std` feature (the default) they are the platform's own (`f64`
//! methods, which call the system's C library, FMA-aware where the CPU has
//! it); without it, the pure-Rust [`libm`] port, so the crate still builds for
//! a bare-metal target. The two agree to two ulps (the test checks it);
//! nothing in the estimators depends on the last bit.
//!
//! Why: in the one-sample updates an `asin` or `atan` is a large share of
//! the cost, and the platform's versions are the ones a host build should
//! use; on this project's x86-64 machine the two cost about the same per
//! call (about 20 ns for `asin`), so the gain is in the functions `libm`
//! does not inline well, not a rule.

macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident => $method:ident;)*) => {$(
        $(#[$doc])*
        #[inline(always)]
        pub fn $name(x: f64) -> f64 {
            #[cfg(feature = "std")]
            {
                x.$method()
            }
            #[cfg(not(feature = "std"))]
            {
                libm::$name(x)
            }
        }
    )*};
}

unary! {
    /// Square root.
    sqrt => sqrt;
    /// Sine.
    sin => sin;
    /// Cosine.
    cos => cos;
    /// Tangent.
    tan => tan;
    /// Arc sine.
    asin => asin;
    /// Arc cosine.
    acos => acos;
    /// Arc tangent.
    atan => atan;
    /// `e^x`.
    exp => exp;
    /// Cube root.
    cbrt => cbrt;
    /// Absolute value.
    fabs => abs;
}

/// Four-quadrant arc tangent of `y/x`.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        y.atan2(x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::atan2(y, x)
    }
}

/// `sqrt(x^2 + y^2)` without overflow.
#[inline(always)]
pub fn hypot(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.hypot(y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::hypot(x, y)
    }
}

/// IEEE remainder `x - n*y`, `n` the integer nearest `x/y` (std has no
/// equivalent, so always `libm`'s).
#[inline(always)]
pub fn remainder(x: f64, y: f64) -> f64 {
    libm::remainder(x, y)
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    /// Distance in representable doubles between two finite values of the
    /// same sign region.
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |x: f64| {
            let i = x.to_bits() as i64;
            if i < 0 {
                i64::MIN - i
            } else {
                i
            }
        };
        key(a).abs_diff(key(b))
    }

    /// The platform and portable versions agree to two ulps.
    #[test]
    fn agrees_with_libm() {
        let mut x = -0.999;
        while x < 1.0 {
            let pairs = [
                (asin(x), libm::asin(x), "asin"),
                (acos(x), libm::acos(x), "acos"),
                (atan(5.0 * x), libm::atan(5.0 * x), "atan"),
                (tan(x), libm::tan(x), "tan"),
                (sin(7.0 * x), libm::sin(7.0 * x), "sin"),
                (cos(7.0 * x), libm::cos(7.0 * x), "cos"),
                (exp(3.0 * x), libm::exp(3.0 * x), "exp"),
                (atan2(x, 0.3), libm::atan2(x, 0.3), "atan2"),
                (cbrt(9.0 * x), libm::cbrt(9.0 * x), "cbrt"),
                (hypot(x, 0.3), libm::hypot(x, 0.3), "hypot"),
                (sqrt(x + 1.0), libm::sqrt(x + 1.0), "sqrt"),
            ];
            for (a, b, name) in pairs {
                assert!(ulps(a, b) <= 2, "{name}({x}): {a} vs {b}");
            }
            x += 0.0137;
        }
    }
}
