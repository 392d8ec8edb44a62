//! The pipeline's errors are structured: a caller matches on what went wrong.

use leanest_pipeline::car::{vehicle, CarError};
use leanest_pipeline::imu_pipeline::warping_fit::{load_warping, parse_warping, WarpingError};
use leanest_pipeline::imu_pipeline::ImuError;
use leanest_sim::car::CarConfigError;

#[test]
fn warping_file_errors_say_which_rule() {
    let e = parse_warping("kind = \"spline\"\ncoefficients = [1.0]\nx_max = 0.5\n").unwrap_err();
    assert!(
        matches!(e, WarpingError::Kind { ref kind } if kind == "spline"),
        "{e}"
    );
    let e = parse_warping("kind = \"polynomial\"\ncoefficients = []\nx_max = 0.5\n").unwrap_err();
    assert!(matches!(e, WarpingError::Coefficients { count: 0 }), "{e}");
    let e =
        parse_warping("kind = \"polynomial\"\ncoefficients = [1.0]\nx_max = 2.0\n").unwrap_err();
    assert!(matches!(e, WarpingError::XMax { .. }), "{e}");
    assert!(matches!(
        parse_warping("kind = 3"),
        Err(WarpingError::Toml(_))
    ));
    let e = load_warping("/nonexistent/warping.toml").unwrap_err();
    assert!(
        matches!(
            e,
            ImuError::WarpingFile {
                why: WarpingError::Read(_),
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn an_unknown_vehicle_is_a_typed_sim_error() {
    let e = vehicle("tractor", None).unwrap_err();
    assert!(
        matches!(e, CarError::Vehicle(CarConfigError::UnknownPreset { ref name, .. }) if name == "tractor"),
        "{e}"
    );
    assert!(
        e.to_string().starts_with("no vehicle preset 'tractor'"),
        "{e}"
    );
}
