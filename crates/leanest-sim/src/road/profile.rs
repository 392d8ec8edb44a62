//! A quantity that varies piecewise linearly along the road's arc length.

/// Function of arc length `s` through knots, held constant beyond its first
/// and last knots: piecewise linear, or (`smooth`) a smoothstep
/// `v0 + (v1 - v0) (3x^2 - 2x^3)` between knots, continuous with its first
/// derivative. Curvature is linear (a linear ramp of curvature is exactly a
/// clothoid transition); slope is smooth, because a kink in the slope would be
/// a step in pitch rate and an infinite angular acceleration.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Profile {
    knots: Vec<(f64, f64)>,
    smooth: bool,
    /// `cum[i]` = integral from the first knot to knot `i`.
    cum: Vec<f64>,
}

impl Profile {
    /// A profile through `knots` `(s, value)`, `s` non-decreasing. Two knots
    /// at the same `s` make a step.
    pub fn new(knots: Vec<(f64, f64)>) -> Self {
        Self::build(knots, false)
    }

    /// A smoothstep profile through `knots` (see the type's docs).
    pub fn smooth(knots: Vec<(f64, f64)>) -> Self {
        Self::build(knots, true)
    }

    fn build(knots: Vec<(f64, f64)>, smooth: bool) -> Self {
        debug_assert!(knots.windows(2).all(|w| w[0].0 <= w[1].0));
        let mut cum = Vec::with_capacity(knots.len());
        let mut acc = 0.0;
        for (i, &(s1, v1)) in knots.iter().enumerate() {
            if i > 0 {
                let (s0, v0) = knots[i - 1];
                acc += 0.5 * (v0 + v1) * (s1 - s0);
            }
            cum.push(acc);
        }
        Profile { knots, smooth, cum }
    }

    /// The knots.
    pub fn knots(&self) -> &[(f64, f64)] {
        &self.knots
    }

    /// Index `i` of the segment `[s_i, s_{i+1}]` holding `s`, if inside.
    fn segment(&self, s: f64) -> Option<usize> {
        let k = &self.knots;
        if k.len() < 2 || s < k[0].0 || s > k[k.len() - 1].0 {
            return None;
        }
        // First knot strictly after s, then step back; steps resolve to the later value.
        let i = k.partition_point(|&(ks, _)| ks <= s);
        Some(i.clamp(1, k.len() - 1) - 1)
    }

    /// Interpolation shape on `[0, 1]`.
    fn shape(&self, x: f64) -> f64 {
        if self.smooth {
            x * x * (3.0 - 2.0 * x)
        } else {
            x
        }
    }
    /// Its derivative.
    fn shape_slope(&self, x: f64) -> f64 {
        if self.smooth {
            6.0 * x * (1.0 - x)
        } else {
            1.0
        }
    }
    /// Its integral from 0 to `x`.
    fn shape_integral(&self, x: f64) -> f64 {
        if self.smooth {
            x * x * x - 0.5 * x * x * x * x
        } else {
            0.5 * x * x
        }
    }

    /// Value at `s`.
    pub fn value(&self, s: f64) -> f64 {
        let k = &self.knots;
        match (self.segment(s), k.first(), k.last()) {
            (Some(i), _, _) => {
                let ((s0, v0), (s1, v1)) = (k[i], k[i + 1]);
                if s1 > s0 {
                    v0 + (v1 - v0) * self.shape((s - s0) / (s1 - s0))
                } else {
                    v1
                }
            }
            (None, Some(&(s0, v0)), Some(&(_, vn))) => {
                if s < s0 {
                    v0
                } else {
                    vn
                }
            }
            _ => 0.0,
        }
    }

    /// Derivative `d value / ds` at `s` (the right-hand one at a knot).
    pub fn slope(&self, s: f64) -> f64 {
        match self.segment(s) {
            Some(i) => {
                let ((s0, v0), (s1, v1)) = (self.knots[i], self.knots[i + 1]);
                if s1 > s0 {
                    (v1 - v0) * self.shape_slope((s - s0) / (s1 - s0)) / (s1 - s0)
                } else {
                    0.0
                }
            }
            None => 0.0,
        }
    }

    /// Running integral `int_{s_first}^{s} value ds`, exact (the profile is
    /// piecewise linear, its integral piecewise quadratic). Before the first
    /// knot it is negative-going with the first value; after the last it
    /// grows with the last value.
    pub fn integral(&self, s: f64) -> f64 {
        let k = &self.knots;
        let (Some(&(s_first, v_first)), Some(&(s_last, v_last))) = (k.first(), k.last()) else {
            return 0.0;
        };
        if s <= s_first {
            return v_first * (s - s_first);
        }
        if s >= s_last {
            return self.cum[k.len() - 1] + v_last * (s - s_last);
        }
        match self.segment(s) {
            Some(i) => {
                let ((s0, v0), (s1, v1)) = (k[i], k[i + 1]);
                let len = s1 - s0;
                if len <= 0.0 {
                    return self.cum[i];
                }
                self.cum[i] + v0 * (s - s0) + (v1 - v0) * len * self.shape_integral((s - s0) / len)
            }
            None => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_profile_is_c1_and_integrates_exactly() {
        let p = Profile::smooth(vec![(0.0, 0.0), (10.0, 2.0), (30.0, 2.0)]);
        assert_eq!(p.slope(0.0), 0.0);
        assert!(p.slope(10.0).abs() < 1e-15 && p.slope(9.999_999).abs() < 1e-5);
        assert!((p.value(5.0) - 1.0).abs() < 1e-15);
        assert!((p.slope(5.0) - 0.3).abs() < 1e-15); // 2 * 6 * 0.25 / 10
                                                     // Half the ramp's area by symmetry, then the hold.
        assert!((p.integral(10.0) - 10.0).abs() < 1e-12);
        assert!((p.integral(30.0) - 50.0).abs() < 1e-12);
    }

    #[test]
    fn value_slope_integral_of_a_ramp() {
        let p = Profile::new(vec![
            (0.0, 0.0),
            (10.0, 2.0),
            (20.0, 2.0),
            (20.0, -1.0),
            (30.0, -1.0),
        ]);
        assert_eq!(p.value(5.0), 1.0);
        assert_eq!(p.slope(5.0), 0.2);
        assert_eq!(p.value(20.0), -1.0);
        assert_eq!(p.value(40.0), -1.0);
        assert_eq!(p.value(-1.0), 0.0);
        // 10 (ramp) + 20 (hold) - 10 (after the step)
        assert!((p.integral(30.0) - 20.0).abs() < 1e-12);
        assert!((p.integral(5.0) - 2.5).abs() < 1e-12);
        assert!((p.integral(35.0) - 15.0).abs() < 1e-12);
    }
}
