//! The smoothing fit on every real ride file: finite, plausible, residuals reported.

use leanest_io::ride::read_ride;
use leanest_track::clothoid::{ClothoidSpline, FitMethod};
use std::path::PathBuf;

#[test]
fn every_real_ride_fits() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/rides");
    if !dir.is_dir() {
        eprintln!("skipping: {} is absent", dir.display());
        return;
    }
    for name in [
        "garmin-edge-500-activity.fit",
        "Edge810-Vector-2013-08-16-15-35-10.fit",
        "2019-02-17-062644-ELEMNT-297E-195-0.fit",
        "1292585194-20906.gpx",
        "2008_12_28_08_13_27.tcx",
    ] {
        let ride = read_ride(dir.join(name)).unwrap();
        let track = leanest_track::plane::local_track(&ride);
        let t0 = std::time::Instant::now();
        let sp = ClothoidSpline::fit(&track.points, FitMethod::default()).unwrap();
        let secs = t0.elapsed().as_secs_f64();
        let kmax = (0..=1000)
            .map(|i| sp.curvature(sp.length() * i as f64 / 1000.0).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{name}: {} fixes, {:.1} km, residual RMS {:.2} m, max |offset| {:.1} m, max |kappa| {kmax:.3} 1/m, gap {:.1e} m, {} iterations, {secs:.1} s",
            track.points.len(),
            sp.length() / 1000.0,
            sp.residual_rms(),
            sp.fix_offsets().iter().fold(0.0f64, |a, b| a.max(b.abs())),
            sp.max_gap(),
            sp.iterations()
        );
        assert!(sp.fix_s().iter().all(|s| s.is_finite()));
        assert!(
            sp.residual_rms().is_finite() && sp.residual_rms() < 10.0,
            "{name}"
        );
        // Road curvature above 1/3 m (a hairpin is ~1/8 m) is a fit failure.
        assert!(kmax < 0.35, "{name}: max curvature {kmax}");
    }
}
