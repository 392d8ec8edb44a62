//! The canonical CSV log reader on arbitrary bytes: an error is fine, a
//! panic is a bug. What it reads must write back and read again unchanged.
#![no_main]

use leanest_io::log::{ColumnMapping, Log};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mapping = ColumnMapping::identity();
    if let Ok(log) = Log::from_reader(data, "fuzz.csv", &mapping) {
        let mut out = Vec::new();
        log.write_to(&mut out).expect("a log that was read writes");
        let again = Log::from_reader(out.as_slice(), "fuzz.csv", &mapping).expect("reads back");
        assert_eq!(again.names(), log.names());
        assert_eq!(again.len(), log.len());
    }
});
