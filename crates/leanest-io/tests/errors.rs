//! The readers' errors are structured: a caller matches on what went wrong.

use leanest_io::preset::npy::{parse, NpyError};
use leanest_io::preset::pose_reference::{road_reference, ReferenceError, ReferenceOptions};

#[test]
fn npy_errors_say_what_is_wrong() {
    assert_eq!(parse(b"not an array at all").unwrap_err(), NpyError::Magic);
    let mut h = "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }".to_string();
    while !(10 + h.len() + 1).is_multiple_of(16) {
        h.push(' ');
    }
    h.push('\n');
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    b.extend_from_slice(&(h.len() as u16).to_le_bytes());
    b.extend_from_slice(h.as_bytes());
    b.extend_from_slice(&1.0f64.to_le_bytes());
    let e = parse(&b).unwrap_err();
    assert!(
        matches!(
            e,
            NpyError::DataLength {
                want: 24,
                got: 8,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("truncated"), "{e}");
}

#[test]
fn no_poses_no_reference() {
    let opts = ReferenceOptions {
        mean_bank: 0.0,
        pitch_gradient: 0.0,
        roll_gradient: 0.0,
    };
    assert_eq!(
        road_reference(&[], &opts).unwrap_err(),
        ReferenceError::NoPoses
    );
}
