//! Link-time proof that `leanest-core` needs neither `std` nor `alloc`.
//!
//! Built by CI with `cargo build -p nostd-check --profile nostd`. The crate is
//! `#![no_std]`, brings its own panic handler and exports one C symbol that
//! drives the core, so a dependency on `std` anywhere below it fails the build.
#![no_std]

use leanest_core::kinematics::{body_rates, Attitude, AttitudeRates};

/// Body roll rate for a fixed attitude and attitude rate; exists only so the
/// linker keeps a real call into `leanest-core`.
#[no_mangle]
pub extern "C" fn leanest_nostd_probe(roll: f64, yaw_rate: f64) -> f64 {
    let att = Attitude { yaw: 0.0, roll, pitch: 0.1 };
    let rates = AttitudeRates { yaw: yaw_rate, roll: 0.0, pitch: 0.0 };
    body_rates(att, rates).x
}

#[cfg(not(test))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
