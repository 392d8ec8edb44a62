//! Helpers shared by the population test binaries.
#![allow(dead_code)] // each test binary uses a different subset

use leanest_sim::population::{UNEVENNESS_BAND, UNEVENNESS_GD};
use leanest_sim::ride::SimulatedRide;

pub fn col<'a>(r: &'a SimulatedRide, name: &str) -> &'a [f64] {
    r.column(name).unwrap_or_else(|| panic!("column {name}"))
}

pub fn bits(r: &SimulatedRide) -> Vec<u64> {
    r.columns.iter().flatten().map(|v| v.to_bits()).collect()
}

/// Largest slope the unevenness can add: 16 cosines, each contributing at
/// most twice its amplitude `sqrt(2 (2 pi n0)^2 Gd dn)` (see the module docs).
pub fn unevenness_slope_bound() -> f64 {
    let g = (std::f64::consts::TAU * 0.1).powi(2) * UNEVENNESS_GD.hi;
    let dn = (UNEVENNESS_BAND.hi - UNEVENNESS_BAND.lo) / 16.0;
    32.0 * (2.0 * g * dn).sqrt()
}
