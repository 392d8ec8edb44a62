//! Saturation and quantisation of an analog reading by a signed ADC.
//!
//! A `bits`-bit converter over `[-range, range]` has step
//! `lsb = 2 range / 2^bits` and codes `-2^(bits-1) ..= 2^(bits-1) - 1`; the
//! reading is `lsb * clamp(round(x / lsb))`. Inside the range the error is at
//! most `lsb/2`; outside it the output sticks at `-range` or
//! `range - lsb`.

/// A signed ADC (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adc {
    lsb: f64,
    min_code: f64,
    max_code: f64,
}

impl Adc {
    /// Converter over `[-range, range]` with `bits` bits (2..=32, checked by
    /// the sensor config).
    pub fn new(range: f64, bits: u32) -> Self {
        let half = 2f64.powi(bits as i32 - 1);
        Adc {
            lsb: range / half,
            min_code: -half,
            max_code: half - 1.0,
        }
    }

    /// Step size, in the reading's units.
    pub fn lsb(&self) -> f64 {
        self.lsb
    }

    /// Saturate and quantise one reading; NaN reads as 0 (a converter
    /// always outputs some code).
    pub fn convert(&self, x: f64) -> f64 {
        let code = (x / self.lsb).round();
        let code = if code.is_nan() {
            0.0
        } else {
            code.clamp(self.min_code, self.max_code)
        };
        code * self.lsb
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantisation_error_is_at_most_half_a_step() {
        let adc = Adc::new(5.0, 10);
        assert!((adc.lsb() - 10.0 / 1024.0).abs() < 1e-15);
        for k in 0..2000 {
            let x = -4.99 + 9.98 * k as f64 / 2000.0;
            let q = adc.convert(x);
            assert!((q - x).abs() <= adc.lsb() / 2.0 + 1e-15);
            // On the grid.
            assert!(((q / adc.lsb()) - (q / adc.lsb()).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn saturates_at_the_extreme_codes() {
        let adc = Adc::new(5.0, 10);
        assert_eq!(adc.convert(100.0), 5.0 - adc.lsb());
        assert_eq!(adc.convert(-100.0), -5.0);
        assert_eq!(adc.convert(f64::INFINITY), 5.0 - adc.lsb());
        assert_eq!(adc.convert(f64::NAN), 0.0);
    }
}
