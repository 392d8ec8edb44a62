//! Units a foreign log may use, and the factor that takes each to the SI unit
//! of a canonical column.
//!
//! Every supported unit is linear, so a conversion is one factor:
//! `value_target = value_source * factor(unit) / factor(target unit)`, each
//! factor being the size of the unit in its dimension's SI base (1 deg =
//! pi/180 rad, 1 rpm = 2*pi/60 rad/s, 1 g = 9.80665 m/s^2, ...). The target
//! unit is the canonical column's, which is SI except latitude and longitude
//! (degrees).

use core::f64::consts::PI;
use leanest_core::columns::Quantity;
use leanest_core::G;

use super::error::MappingError;

/// What a unit measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// Seconds.
    Time,
    /// Radians.
    Angle,
    /// Radians per second.
    AngularRate,
    /// Metres per second.
    Speed,
    /// Metres per second squared.
    Acceleration,
    /// Metres.
    Length,
    /// Newton metres.
    Torque,
    /// Per metre.
    Curvature,
}

impl Dimension {
    /// Human name with the SI unit, for error messages.
    pub const fn describe(self) -> &'static str {
        match self {
            Dimension::Time => "a time (s)",
            Dimension::Angle => "an angle (rad)",
            Dimension::AngularRate => "an angular rate (rad/s)",
            Dimension::Speed => "a speed (m/s)",
            Dimension::Acceleration => "an acceleration (m/s^2)",
            Dimension::Length => "a length (m)",
            Dimension::Torque => "a torque (N m)",
            Dimension::Curvature => "a curvature (1/m)",
        }
    }
}

/// A unit: its symbol, dimension (None for the pure number `1`), and size in
/// the dimension's SI base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Symbol as written in a mapping.
    pub symbol: &'static str,
    /// What it measures; `None` for `1` (no conversion).
    pub dimension: Option<Dimension>,
    /// Size of one unit in SI: `1 unit = factor * SI base`.
    pub factor: f64,
}

const fn u(symbol: &'static str, dimension: Dimension, factor: f64) -> Unit {
    Unit {
        symbol,
        dimension: Some(dimension),
        factor,
    }
}

/// Every unit the mapping understands.
const UNITS: &[Unit] = &[
    Unit {
        symbol: "1",
        dimension: None,
        factor: 1.0,
    },
    u("s", Dimension::Time, 1.0),
    u("ms", Dimension::Time, 1e-3),
    u("us", Dimension::Time, 1e-6),
    u("ns", Dimension::Time, 1e-9),
    u("rad", Dimension::Angle, 1.0),
    u("deg", Dimension::Angle, PI / 180.0),
    u("rad/s", Dimension::AngularRate, 1.0),
    u("deg/s", Dimension::AngularRate, PI / 180.0),
    // One revolution (2*pi rad) per 60 s.
    u("rpm", Dimension::AngularRate, 2.0 * PI / 60.0),
    u("m/s", Dimension::Speed, 1.0),
    u("km/h", Dimension::Speed, 1000.0 / 3600.0),
    // International mile 1609.344 m per hour.
    u("mph", Dimension::Speed, 1609.344 / 3600.0),
    // International nautical mile 1852 m per hour.
    u("kn", Dimension::Speed, 1852.0 / 3600.0),
    u("m/s^2", Dimension::Acceleration, 1.0),
    u("g", Dimension::Acceleration, G),
    u("m", Dimension::Length, 1.0),
    u("km", Dimension::Length, 1000.0),
    u("ft", Dimension::Length, 0.3048),
    u("N m", Dimension::Torque, 1.0),
    u("1/m", Dimension::Curvature, 1.0),
];

/// Symbols of every known unit, for error messages.
pub const KNOWN_UNITS: &[&str] = &[
    "1", "s", "ms", "us", "ns", "rad", "deg", "rad/s", "deg/s", "rpm", "m/s", "km/h", "mph", "kn",
    "m/s^2", "g", "m", "km", "ft", "N m", "1/m",
];

/// Find a unit by symbol (exact, after trimming blanks).
pub fn parse_unit(symbol: &str) -> Option<Unit> {
    let s = symbol.trim();
    UNITS.iter().copied().find(|u| u.symbol == s)
}

/// The dimension a canonical quantity is measured in, and the size of its
/// canonical unit in that dimension's SI base (1 except for latitude and
/// longitude, stored in degrees). `None`: no physical dimension known.
pub fn quantity_dimension(q: Quantity) -> Option<(Dimension, f64)> {
    match q {
        Quantity::Time => Some((Dimension::Time, 1.0)),
        Quantity::Angle | Quantity::Heading => Some((Dimension::Angle, 1.0)),
        Quantity::GeodeticDeg => Some((Dimension::Angle, PI / 180.0)),
        Quantity::AngularRate => Some((Dimension::AngularRate, 1.0)),
        Quantity::Acceleration => Some((Dimension::Acceleration, 1.0)),
        Quantity::Speed => Some((Dimension::Speed, 1.0)),
        Quantity::Length => Some((Dimension::Length, 1.0)),
        Quantity::Torque => Some((Dimension::Torque, 1.0)),
        Quantity::Curvature => Some((Dimension::Curvature, 1.0)),
        Quantity::Other => None,
    }
}

/// Factor taking values in `unit` to the unit of column `target`:
/// `factor = unit.factor / canonical_unit.factor`.
///
/// Unit `1` is always accepted (factor 1). A non-canonical target (quantity
/// [`Quantity::Other`]) takes any unit and receives the SI base of that
/// unit's dimension. A unit of another dimension than the target's is an
/// error naming both.
pub fn conversion_factor(target: &str, unit_symbol: &str) -> Result<f64, MappingError> {
    let unit = parse_unit(unit_symbol).ok_or_else(|| MappingError::UnknownUnit {
        target: target.to_string(),
        unit: unit_symbol.to_string(),
    })?;
    let Some(unit_dim) = unit.dimension else {
        return Ok(1.0);
    };
    let quantity = leanest_core::columns::quantity_of(target);
    match quantity_dimension(quantity) {
        None => Ok(unit.factor),
        Some((dim, base)) if dim == unit_dim => Ok(unit.factor / base),
        Some((dim, _)) => Err(MappingError::IncompatibleUnit {
            target: target.to_string(),
            expected: expected_text(quantity, dim),
            unit: unit.symbol.to_string(),
            unit_measures: unit_dim.describe().to_string(),
        }),
    }
}

fn expected_text(q: Quantity, dim: Dimension) -> String {
    if q == Quantity::GeodeticDeg {
        "an angle (deg)".to_string()
    } else {
        dim.describe().to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_units_lists_every_unit() {
        assert_eq!(KNOWN_UNITS.len(), UNITS.len());
        for (a, b) in KNOWN_UNITS.iter().zip(UNITS) {
            assert_eq!(*a, b.symbol);
        }
    }

    #[test]
    fn factors_follow_definitions() {
        let f = |t: &str, u: &str| conversion_factor(t, u).expect("valid");
        assert_eq!(f("t", "ms"), 1e-3);
        assert_eq!(f("gyro_x", "deg/s"), PI / 180.0);
        // 60 rpm is one revolution per second.
        assert!((60.0 * f("wheel_speed_fl", "rpm") - 2.0 * PI).abs() < 1e-15);
        // 3.6 km/h is exactly 1 m/s.
        assert!((3.6 * f("speed", "km/h") - 1.0).abs() < 1e-15);
        assert_eq!(f("acc_y", "g"), G);
        assert_eq!(f("alt", "ft"), 0.3048);
        // Latitude is stored in degrees: deg is the identity, rad is 180/pi.
        assert_eq!(f("lat", "deg"), 1.0);
        assert!((f("lat", "rad") - 180.0 / PI).abs() < 1e-12);
        assert_eq!(f("roll_ref", "deg"), PI / 180.0);
        assert_eq!(f("drive_torque", "1"), 1.0);
        assert_eq!(f("my_channel", "km/h"), 1000.0 / 3600.0);
    }

    #[test]
    fn wrong_dimension_names_both() {
        let e = conversion_factor("speed", "deg/s").expect_err("speed is not a rate");
        let msg = e.to_string();
        assert!(msg.contains("speed") && msg.contains("deg/s"), "{msg}");
        assert!(matches!(e, MappingError::IncompatibleUnit { .. }));
        assert!(matches!(
            conversion_factor("speed", "furlong/fortnight"),
            Err(MappingError::UnknownUnit { .. })
        ));
    }
}
