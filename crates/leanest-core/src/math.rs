//! The elementary functions every estimator uses, from one place.
//!
//! With the `std` feature (the default) they are the platform's own (`f64`
//! methods, which call the system's vectorised, FMA-aware C library); without
//! it, the pure-Rust [`libm`] port, so the crate still builds for a bare-metal
//! target. The two agree to an ulp or two; nothing in the estimators depends
//! on the last bit.
//!
//! Why it matters: in the one-sample updates an `asin` or `atan` is a large
//! share of the cost, and `libm`'s portable versions take about twice as long
//! as glibc's on x86-64 (the `update` bench shows it per estimator).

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

#[cfg(test)]
mod tests {
    use super::*;

    /// The platform and portable versions agree to a few ulp.
    #[test]
    fn agrees_with_libm() {
        let mut x = -0.999;
        while x < 1.0 {
            let close = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(1.0);
            assert!(close(asin(x), libm::asin(x)), "asin {x}");
            assert!(close(acos(x), libm::acos(x)), "acos {x}");
            assert!(close(atan(5.0 * x), libm::atan(5.0 * x)), "atan {x}");
            assert!(close(tan(x), libm::tan(x)), "tan {x}");
            assert!(close(sin(7.0 * x), libm::sin(7.0 * x)), "sin {x}");
            assert!(close(cos(7.0 * x), libm::cos(7.0 * x)), "cos {x}");
            assert!(close(exp(3.0 * x), libm::exp(3.0 * x)), "exp {x}");
            assert!(close(atan2(x, 0.3), libm::atan2(x, 0.3)), "atan2 {x}");
            x += 0.0137;
        }
    }
}
