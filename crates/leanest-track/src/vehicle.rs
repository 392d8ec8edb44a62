//! Vehicle presets for the GPS pipeline: the bike-rider model's physical
//! parameters, its limits and the speed below which the vehicle is
//! standing, for the machines people log.
//!
//! A preset is a full [`Params`]; a vehicle file is TOML with the keys of
//! [`Params`] and an optional `base = "NAME"` naming the preset it
//! overrides (the road bike when absent):
//!
//! ```toml
//! base = "motorcycle"
//! mass = 300.0        # a tourer with luggage
//! tyre_radius = 0.07
//! ```
//!
//! Where the numbers come from (each preset's doc says more):
//!
//! | | road bike | MTB | city bike | motorcycle | motorcycle-track |
//! |---|---|---|---|---|---|
//! | mass, kg | 85 (paper) | 89 | 94 | 270 | 270 |
//! | CoG height, m | 1.0 (paper) | 1.0 | 1.05 | 0.60 | 0.60 |
//! | roll inertia, kg m^2 | 77 (paper) | 80 | 93 | 130 | 130 |
//! | wheelbase, m | 1.4 (paper) | 1.15 | 1.1 | 1.40 | 1.40 |
//! | power, W | 1200 (paper) | 1200 | 600 | 100 000 | 100 000 |
//! | lateral limit | 1 g | 1 g | 0.8 g | 1.75 g (60 deg) | 1.75 g |
//! | tyre radius ct, m | 0 | 0.03 | 0.02 | 0.08 | 0.08 |
//! | rider's CoM offset, m | 0 | 0 | 0 | 0.045 (unknown posture) | 0.09 (hangs off) |
//! | `min_speed`, m/s | 2 | 1.5 | 2 | 3 | 3 |

use serde::Deserialize;

use crate::error::ParamError;
use crate::ocp::segments::SegmentSettings;
use crate::ocp::{OcpError, Params};

/// The preset names, the default first.
pub const VEHICLES: &[&str] = &[
    "road-bike",
    "mtb",
    "city-bike",
    "motorcycle",
    "motorcycle-track",
];

/// The lean lead of the bicycle presets, s: how far ahead of a fix's
/// time stamp the path is read ([`Params::lean_lead`]). Not the rider's
/// lead alone: a fix is stamped after the instant it describes by the
/// receiver's latency (0.05-1.0 s across bike computers, phones and
/// loggers, docs/populations.md) and a bike computer's own position
/// filter lags further, so a GPS-only user who knows neither gets the
/// population's typical rider lead (0-0.3 s) plus its typical delay.
/// `--lean-lead` replaces it with a measured one (`estimate gps
/// --reference imu` measures lead and latency on a ride with an IMU).
// Tuned: `cargo run --release -p leanest-eval --example gps_population --
// --variant ...` (tune seeds 1000-1019, bicycle families, steady): at 0,
// 0.2, 0.3, 0.4, 0.6 s the 1 Hz Doppler bike computers' median RMSE fell
// 6.50 / 5.20 / 4.62 / 4.12 / 3.60 deg (criterium) while the 10 Hz
// loggers' rose above 0.3 s (2.77 / 2.54 / 2.41 / 2.82 / 3.79 deg); 0.4 s
// is the best of the 1 Hz receivers taken together (the issue's target).
// Re-checked in session 30 with the OCP on the tree with the speed-scaled
// position fit (`GPSPEAK_LEAD=L cargo run --release -p leanest-eval
// --example gps_peak -- --draws 20 --worst 0`, tune, 1 Hz, OCP RMSE
// median / p95, descent / criterium / mountain): 0.3 s 4.75/7.27,
// 4.25/5.77, 3.47/5.51; 0.4 s 4.72/7.13, 3.96/5.82, 3.40/5.53; 0.5 s
// 4.80/7.03, 4.11/5.92, 3.42/5.73; 0.6 s 4.95/7.03, 4.40/6.10,
// 3.25/6.06: 0.4 s kept. (The oracle `gps_floor` prefers 0.5-0.6 s on a
// perfect path; the fit's own lag is the likely difference, not measured.)
pub const BICYCLE_LEAN_LEAD: f64 = 0.4;

/// The bicycle presets' [`Params::smoothed_fix_lead`], s: the lead added
/// on a ride whose fixes look smoothed by the receiver (a bike
/// computer's position filter, [`crate::fix_smoothing`]), at the heaviest
/// smoothing; lighter smoothing gets its share
/// ([`crate::fix_smoothing::lead_share`]).
// Tuned: `ONLY_BC=1 cargo run --release -p leanest-eval --example
// gps_receiver_lag -- 20 0 0.5 0.9 1.3` (tune seeds 1000-1019, bicycle
// families, the 19 bike-computer 1 Hz draws; OCP roll RMSE, deg, median /
// worst, one flat lead): positions only (9 draws) 8.16 / 10.70, 6.24 /
// 8.20, 5.63 / 7.24, 5.98 / 9.31 at an added 0, 0.5, 0.9, 1.3 s; with
// Doppler (10) 3.55 / 5.21, 3.39 / 6.87, 5.42 / 9.34, 7.28 / 11.82, so
// the Doppler rides get none (the pipeline skips them). The 23 phone
// draws all read raw and are unchanged. With the share by `q`, 1.2 s
// (the best flat lead of the heavily smoothed draws): positions-only
// median / worst 5.69 / 6.13 (flat 0.9 s: 5.63 / 7.24). The whole tune
// bench (`leanest bench gps --split tune --draws 20`, OCP RMSE at the
// stamp, 1 Hz median / p95), none / flat 0.9 s / 1.2 s shared: descent
// 5.21 / 9.22, 5.10 / 7.93, 5.10 / 7.93; criterium 4.55 / 10.70, 4.55 /
// 6.35, 4.55 / 5.92; mountain 3.35 / 9.10, 3.35 / 6.63, 3.35 / 6.13; no
// 10 Hz draw moves.
pub const BICYCLE_SMOOTHED_FIX_LEAD: f64 = 1.2;

/// The bicycle presets' [`Params::speed_departure`], m/s: twice the speed
/// cost's 1 m/s scale (`crate::ocp::departure`). Tuned: `gps_peak` example
/// on the tune split (`--draws 20`, 1 Hz bicycle draws), OCP RMSE median /
/// p95 at 0 -> 1.5 -> 2 -> 3 m/s: descent 5.10/7.93 -> 4.97/7.05 ->
/// 4.94/7.63 -> 4.86/7.85, criterium 4.34/5.92 -> 4.56/5.82 -> 4.32/5.89
/// -> 4.34/5.92, mountain 3.35/6.13 -> 3.37/6.03 -> 3.36/6.04 ->
/// 3.35/6.01: 2 lowers every p95 without raising a median by more than
/// 0.01 (1.5 raises the criterium's by 0.22). Re-swept on the merged
/// tree with the speed-scaled position fit (session 29, same example,
/// `GPSPEAK_DEPARTURE`), 1.5 -> 2 -> 3 m/s: descent 4.71/6.51 ->
/// 4.72/7.13 -> 4.75/7.65, criterium 4.26/5.78 -> 4.15/5.82 ->
/// 4.17/5.90, mountain 3.40/5.50 -> 3.40/5.53 -> 3.39/5.37: 2 kept (1.5
/// lowers two p95 but raises the criterium median by 0.11). Motorcycles
/// keep 0 (not measured there).
pub const BICYCLE_SPEED_DEPARTURE: f64 = 2.0;

/// The road bike of Zignoli 2025: every parameter the paper's
/// ([`Params::default`]) but the lean lead ([`BICYCLE_LEAN_LEAD`]),
/// thin-disc tyres (a 25 mm tyre's 12.5 mm
/// cross-section adds 0.47 deg at 40 deg of lean, a tenth of the
/// method's error) and a 2 m/s walking pace.
pub fn road_bike() -> Params {
    Params {
        lean_lead: BICYCLE_LEAN_LEAD,
        smoothed_fix_lead: BICYCLE_SMOOTHED_FIX_LEAD,
        speed_departure: BICYCLE_SPEED_DEPARTURE,
        ..Params::default()
    }
}

/// A mountain bike: 76 kg rider and a 13 kg full-suspension bike; the
/// paper's roll inertia ratio `Ix = 0.9 m h^2`; a 1.15 m wheelbase (29er
/// trail geometry); upright posture CdA 0.5 m^2 (`kv = 0.5 rho CdA` =
/// 0.31 kg/m); knobbly tyres on dirt Crr 0.012; a 2.4" tyre's 30 mm
/// cross-section radius; riders climb technical trails at 1.5 m/s.
pub fn mtb() -> Params {
    Params {
        mass: 89.0,
        roll_inertia: 80.0,
        wheelbase: 1.15,
        drag: 0.31,
        rolling_resistance: 0.012,
        tyre_radius: 0.03,
        segments: SegmentSettings {
            min_speed: 1.5,
            ..SegmentSettings::default()
        },
        ..road_bike()
    }
}

/// A city bike: 76 kg rider and an 18 kg steel bike, sitting upright
/// (CoG 1.05 m, CdA 0.6 m^2, `kv` 0.37 kg/m), Crr 0.006 on 35 mm tyres
/// (cross-section radius 20 mm), a commuter's 600 W sprint, 1.1 m
/// wheelbase, and the grip of a rider who does not race corners: 0.8 g.
pub fn city_bike() -> Params {
    Params {
        mass: 94.0,
        cog_height: 1.05,
        roll_inertia: 93.0,
        wheelbase: 1.1,
        drag: 0.37,
        rolling_resistance: 0.006,
        power_max: 600.0,
        acc_lat_max: 0.8 * 9.81,
        tyre_radius: 0.02,
        ..road_bike()
    }
}

/// A sport motorcycle with its rider.
///
/// * Mass 270 kg: a 190 kg litre-class bike wet and an 80 kg rider.
/// * CoG height 0.60 m and roll inertia about the contact line 130 kg m^2:
///   Cossalter, *Motorcycle Dynamics* (2006), gives 0.55-0.65 m for the
///   combined centre of mass of sport bikes and about 35 kg m^2 about it,
///   plus `m h^2` = 97 kg m^2 to the ground.
/// * Wheelbase 1.40 m (sport bikes 1.38-1.43 m).
/// * Engine 100 kW at the wheel; brakes limited by grip (250 kW, 1.2 g
///   with `acc_long_max`); the power-rate scale grows with the engine, in
///   the paper's proportion (50 W/s for 1200 W), to 5000 W/s.
/// * Tucked CdA 0.35 m^2 (`kv` = 0.21 kg/m), Crr 0.015 of road tyres.
/// * Lateral limit 1.75 g: lean up to 60 deg, the most a sport tyre gives.
/// * No "no-pedalling" rule: a rider holds the throttle at full lean, so
///   the cap is moved to 80 deg, beyond the lateral limit.
/// * Tyre cross-section radius 0.08 m: half the width of the 190/55 rear
///   (95 mm) and the 120/70 front (60 mm), averaged; with the 0.6 m CoG
///   the machine would lean 6.2 deg beyond the balance at 45 deg with
///   the rider leaning with it.
/// * The rider's posture is unknown: body offsets into a corner run from
///   none (leaning with the machine) to 0.3 m (hanging off on a track,
///   [`motorcycle_track`]); the preset takes the middle, 0.15 m, which
///   moves the combined centre of mass `80 / 270 * 0.15` = 0.045 m
///   ([`Params::hang_off`]). At 45 deg the machine then leans 1.3 deg
///   more than the balance (tyre +6.2, rider -4.9); `--hang-off 0` is the
///   rider who leans with the machine (+6.2).
/// * Standing below 3 m/s, where riders put a foot down.
pub fn motorcycle() -> Params {
    Params {
        mass: 270.0,
        cog_height: 0.6,
        roll_inertia: 130.0,
        wheelbase: 1.4,
        rolling_resistance: 0.015,
        drag: 0.21,
        power_max: 100_000.0,
        brake_power_max: 250_000.0,
        power_rate_max: 5000.0,
        acc_long_max: 1.2 * 9.81,
        acc_lat_max: 1.75 * 9.81,
        no_pedal_roll: 80f64.to_radians(),
        tyre_radius: 0.08,
        hang_off: 0.045,
        segments: SegmentSettings {
            min_speed: 3.0,
            ..SegmentSettings::default()
        },
        ..Params::default()
    }
}

/// [`motorcycle`] ridden on a track: the rider hangs off, the body's
/// centre about 0.3 m inside the machine's plane in corners (knee on the
/// kerb), which moves the combined centre of mass by `80 / 270 * 0.3` =
/// 0.09 m ([`Params::hang_off`]). The machine then leans 9.8 deg less than
/// it would with the rider leaning with it: 3.7 deg less than the balance
/// at 45 deg, where the tyre alone adds 6.2 deg.
pub fn motorcycle_track() -> Params {
    let mut p = motorcycle();
    p.hang_off = 0.09;
    p
}

/// The preset called `name`, if there is one.
pub fn preset(name: &str) -> Option<Params> {
    match name {
        "road-bike" => Some(road_bike()),
        "mtb" => Some(mtb()),
        "city-bike" => Some(city_bike()),
        "motorcycle" => Some(motorcycle()),
        "motorcycle-track" => Some(motorcycle_track()),
        _ => None,
    }
}

/// `base` with the keys of the TOML text `text` over it (nested tables
/// merged key by key). Unknown keys are errors, as in
/// [`Params::from_toml`].
pub fn with_overrides(base: &Params, text: &str) -> Result<Params, OcpError> {
    let over: toml::Table = toml::from_str(text)?;
    merged(base, over)
}

fn merged(base: &Params, over: toml::Table) -> Result<Params, OcpError> {
    let mut table = toml::Table::try_from(base)?;
    merge(&mut table, over);
    let p = Params::deserialize(toml::Value::Table(table))?;
    p.validate()?;
    Ok(p)
}

fn merge(into: &mut toml::Table, from: toml::Table) {
    for (k, v) in from {
        match (into.get_mut(&k), v) {
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) => merge(a, b),
            (_, v) => {
                into.insert(k, v);
            }
        }
    }
}

/// A vehicle file's parameters ([module docs](self)): `base` picks the
/// preset (the road bike without it), every other key overrides it.
pub fn from_file_text(text: &str) -> Result<Params, OcpError> {
    let mut over: toml::Table = toml::from_str(text)?;
    let base = match over.remove("base") {
        None => road_bike(),
        Some(toml::Value::String(name)) => preset(&name).ok_or_else(|| {
            OcpError::Params(ParamError::UnknownPreset {
                name: name.clone(),
                expected: VEHICLES,
            })
        })?,
        Some(other) => {
            return Err(OcpError::Params(ParamError::PresetNotName {
                got: other.to_string(),
            }))
        }
    };
    merged(&base, over)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid_and_named() {
        for name in VEHICLES {
            let p = preset(name).expect(name);
            p.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        let road = preset("road-bike").map(|p| Params {
            lean_lead: 0.0,
            smoothed_fix_lead: 0.0,
            speed_departure: 0.0,
            ..p
        });
        assert_eq!(road, Some(Params::default()));
        for name in ["road-bike", "mtb", "city-bike"] {
            assert_eq!(
                preset(name).map(|p| p.lean_lead),
                Some(BICYCLE_LEAN_LEAD),
                "{name}"
            );
            assert_eq!(
                preset(name).map(|p| p.smoothed_fix_lead),
                Some(BICYCLE_SMOOTHED_FIX_LEAD),
                "{name}"
            );
            assert_eq!(
                preset(name).map(|p| p.speed_departure),
                Some(BICYCLE_SPEED_DEPARTURE),
                "{name}"
            );
        }
        for name in ["motorcycle", "motorcycle-track"] {
            assert_eq!(preset(name).map(|p| p.lean_lead), Some(0.0), "{name}");
            assert_eq!(
                preset(name).map(|p| p.smoothed_fix_lead),
                Some(0.0),
                "{name}"
            );
            assert_eq!(preset(name).map(|p| p.speed_departure), Some(0.0), "{name}");
        }
        assert!(preset("tricycle").is_none());
    }

    #[test]
    fn the_motorcycle_leans_to_60_degrees() {
        let p = motorcycle();
        let lean = (p.acc_lat_max / p.gravity).atan().to_degrees();
        assert!((lean - 60.3).abs() < 0.1, "{lean}");
        // docs/methods.md section 1.6 with the rider leaning with the machine:
        // dphi = asin(ct sin(phi0) / (h - ct)), 0.08 sin 45 / 0.52 =
        // 0.1088, asin = 6.24 deg.
        let phi0 = 45f64.to_radians();
        let with = Params { hang_off: 0.0, ..p };
        let extra = (with.machine_lean(phi0) - phi0).to_degrees();
        assert!((extra - 6.245).abs() < 0.01, "{extra}");
        // The preset's 0.045 m: psi = atan(0.045 / 0.52) = 4.946 deg,
        // rho = 0.52194, asin(0.08 sin 45 / rho) = 6.222 deg.
        let extra = (p.machine_lean(phi0) - phi0).to_degrees();
        assert!((extra - (6.222 - 4.946)).abs() < 0.01, "{extra}");
        // The machine leans into the turn on either side.
        assert!((p.machine_lean(-phi0) + p.machine_lean(phi0)).abs() < 1e-12);
        // Hanging off 0.09 m at 45 deg: psi = atan(0.09 / 0.52) = 9.82 deg
        // (tanh(9) = 1), rho = 0.5277, asin(0.08 sin 45 / 0.5277) = 6.15.
        let t = motorcycle_track();
        let extra = (t.machine_lean(phi0) - phi0).to_degrees();
        assert!((extra - (6.155 - 9.819)).abs() < 0.01, "{extra}");
        assert!((t.machine_lean(-phi0) + t.machine_lean(phi0)).abs() < 1e-12);
        // Upright is upright, and the machine's lean keeps the balance's
        // sign and grows with it, through the ramp of the hang-off (up to
        // 20 deg) and beyond: it never leans out of a turn.
        for p in [motorcycle(), motorcycle_track()] {
            assert_eq!(p.machine_lean(0.0), 0.0);
            let mut last = 0.0;
            for i in 1..=600 {
                let phi0 = (i as f64 * 0.1).to_radians();
                let m = p.machine_lean(phi0);
                assert!(m > last, "{phi0}: {m} after {last}");
                assert_eq!(p.machine_lean(-phi0), -m);
                last = m;
            }
        }
    }

    #[test]
    fn a_file_overrides_its_base() {
        let p =
            from_file_text("base = \"motorcycle\"\nmass = 300.0\n[segments]\nmin_speed = 4.0\n")
                .unwrap();
        assert_eq!(p.mass, 300.0);
        assert_eq!(p.segments.min_speed, 4.0);
        assert_eq!(p.cog_height, motorcycle().cog_height);
        assert_eq!(
            p.segments.gap_intervals,
            motorcycle().segments.gap_intervals
        );
        let bike = from_file_text("mass = 90.0").unwrap();
        assert_eq!(bike.power_max, road_bike().power_max);
        let e = from_file_text("base = \"unicycle\"")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unicycle") && e.contains("motorcycle"), "{e}");
        let e = from_file_text("masss = 1.0").unwrap_err().to_string();
        assert!(e.contains("masss"), "{e}");
        let e = from_file_text("tyre_radius = 0.5").unwrap_err().to_string();
        assert!(e.contains("tyre_radius"), "{e}");
    }
}
