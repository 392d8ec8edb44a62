//! The spread of a score over a family's draws: median, p95 and worst.
//!
//! With the `n` values sorted, `x_(1) <= ... <= x_(n)` (1-based):
//!
//! ```text
//! median = x_((n+1)/2)                          n odd
//!        = (x_(n/2) + x_(n/2+1)) / 2            n even
//! p95    = x_(ceil(0.95 n))                     nearest rank
//! worst  = x_(n)
//! ```
//!
//! p95 is the nearest-rank percentile: the smallest draw's value that at
//! least 95 % of the draws do not exceed. It is always one of the draws
//! (no interpolation), so with 20 draws it is the 19th, the second worst;
//! with fewer than 20 draws it is the worst.
//!
//! A value that is not finite (a NaN from an estimator that blew up) ranks
//! above every finite value: it can make the worst (and, if common enough,
//! the p95 or median) NaN, never hide. [`Spread::non_finite`] counts them.

use serde::Serialize;

/// Median, p95 and worst of a set of values (see module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// How many values.
    pub n: usize,
    /// Median.
    pub median: f64,
    /// Nearest-rank 95th percentile.
    pub p95: f64,
    /// Largest value.
    pub worst: f64,
    /// How many values were not finite.
    pub non_finite: usize,
}

/// 1-based nearest rank of percentile `p` (0 < p <= 1) among `n` values:
/// `ceil(p n)`, at least 1.
pub fn nearest_rank(p: f64, n: usize) -> usize {
    // The product is computed exactly enough for p = 0.95 and n below 2^40
    // (a tiny relative slack keeps 0.95 * 20 = 19.000000000000004 at 19).
    let r = (p * n as f64 * (1.0 - 1e-12)).ceil() as usize;
    r.clamp(1, n.max(1))
}

impl Spread {
    /// The spread of `values`; `None` when there are none.
    pub fn of(values: &[f64]) -> Option<Spread> {
        if values.is_empty() {
            return None;
        }
        let mut v: Vec<f64> = values.to_vec();
        // Non-finite values last (as "worse than anything"), finite ones in order.
        v.sort_by(|a, b| match (a.is_finite(), b.is_finite()) {
            (true, true) => a.total_cmp(b),
            (true, false) => std::cmp::Ordering::Less,
            (false, true) => std::cmp::Ordering::Greater,
            (false, false) => std::cmp::Ordering::Equal,
        });
        let n = v.len();
        let at = |rank: usize| v[rank - 1];
        let median = if n % 2 == 1 {
            at(n.div_ceil(2))
        } else {
            0.5 * (at(n / 2) + at(n / 2 + 1))
        };
        Some(Spread {
            n,
            median,
            p95: at(nearest_rank(0.95, n)),
            worst: at(n),
            non_finite: values.iter().filter(|x| !x.is_finite()).count(),
        })
    }

    /// `median / p95 / worst` with `digits` decimals.
    pub fn cell(&self, digits: usize) -> String {
        format!(
            "{:.d$} / {:.d$} / {:.d$}",
            self.median,
            self.p95,
            self.worst,
            d = digits
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twenty_values_p95_is_the_second_worst() {
        // 1..=20 shuffled: median (10 + 11) / 2, p95 the 19th, worst 20.
        let v: Vec<f64> = (0..20).map(|k| ((k * 7) % 20 + 1) as f64).collect();
        let s = Spread::of(&v).unwrap();
        assert_eq!(s.n, 20);
        assert_eq!(s.median, 10.5);
        assert_eq!(s.p95, 19.0);
        assert_eq!(s.worst, 20.0);
        assert_eq!(s.non_finite, 0);
    }

    #[test]
    fn odd_count_median_is_the_middle_value() {
        let s = Spread::of(&[3.0, 1.0, 2.0, 10.0, 4.0]).unwrap();
        assert_eq!(s.median, 3.0);
        // ceil(0.95 * 5) = 5: with fewer than 20 draws p95 is the worst.
        assert_eq!(s.p95, 10.0);
        assert_eq!(s.worst, 10.0);
    }

    #[test]
    fn nearest_ranks() {
        assert_eq!(nearest_rank(0.95, 1), 1);
        assert_eq!(nearest_rank(0.95, 19), 19);
        assert_eq!(nearest_rank(0.95, 20), 19);
        assert_eq!(nearest_rank(0.95, 21), 20);
        assert_eq!(nearest_rank(0.95, 40), 38);
        assert_eq!(nearest_rank(0.95, 100), 95);
        assert_eq!(nearest_rank(0.5, 10), 5);
    }

    #[test]
    fn a_nan_is_the_worst_and_counted() {
        let s = Spread::of(&[1.0, f64::NAN, 2.0]).unwrap();
        assert_eq!(s.median, 2.0);
        assert!(s.worst.is_nan());
        assert!(s.p95.is_nan());
        assert_eq!(s.non_finite, 1);
    }

    #[test]
    fn single_and_empty() {
        let s = Spread::of(&[0.7]).unwrap();
        assert_eq!((s.median, s.p95, s.worst), (0.7, 0.7, 0.7));
        assert!(Spread::of(&[]).is_none());
        assert_eq!(s.cell(2), "0.70 / 0.70 / 0.70");
    }
}
