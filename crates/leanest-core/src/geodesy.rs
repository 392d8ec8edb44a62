//! WGS84 geodesy: geodetic coordinates to and from a local NED tangent plane.
//!
//! (filled in by the geodesy work; see the module tests)
