//! The FIT ride reader on arbitrary bytes: an error or a repaired ride is
//! fine, a panic is a bug; a ride that comes back keeps its invariants.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(ride) = leanest_io::ride::read_ride_bytes("fuzz.fit", data) {
        assert!(ride.records.len() >= 2);
        assert!(ride.records.windows(2).all(|w| w[1].t > w[0].t));
    }
});
