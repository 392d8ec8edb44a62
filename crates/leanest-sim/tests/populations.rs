//! Populations (issue 20): draws are deterministic, respect their documented
//! ranges, and the tune and test seeds never overlap. Kinematic consistency
//! is in populations_kinematics.rs, the car families in populations_car.rs.

mod populations_common;

use leanest_sim::population::{
    family, Draw, GnssGrade, ImuGrade, MachineClass, Split, FAMILIES, RIDER, TEST_SEEDS,
    TUNE_SEEDS, UNEVENNESS_GD,
};
use leanest_sim::ride::SimulatedRide;
use leanest_sim::scenario::{find, Kind, SCENARIOS};
use populations_common::{bits, col, unevenness_slope_bound};
use proptest::prelude::*;

// ---------------------------------------------------------------- split

#[test]
fn tune_and_test_seeds_do_not_overlap() {
    let (a, b) = (Split::Tune.range(), Split::Test.range());
    assert!(!a.is_empty() && !b.is_empty());
    assert!(
        a.end <= b.start || b.end <= a.start,
        "tune {a:?} and test {b:?} overlap"
    );
    assert_eq!(a, TUNE_SEEDS);
    assert_eq!(b, TEST_SEEDS);
    // Every listed seed belongs to its own half and to no other.
    for split in Split::ALL {
        let seeds = split.seeds(usize::MAX);
        assert_eq!(seeds.len() as u64, split.range().end - split.range().start);
        assert!(seeds.iter().all(|&s| Split::of(s) == Some(split)));
        assert_eq!(split.seeds(20).len(), 20);
        assert_eq!(Split::from_name(split.name()), Some(split));
    }
    assert_eq!(Split::of(0), None);
    assert_eq!(Split::of(u64::MAX), None);
    // The old fixed benches use seeds 1..=10 and 1001: outside the test half.
    assert!((1..=10)
        .chain([1001])
        .all(|s| Split::of(s) != Some(Split::Test)));
}

// ---------------------------------------------------------------- names

#[test]
fn new_scenarios_are_found_by_name_and_every_family_has_its_scenario() {
    for name in ["motorcycle-mountain", "bicycle-mountain"] {
        let sc = find(name).unwrap_or_else(|| panic!("{name}"));
        assert_eq!(sc.name, name);
        assert!(family(name).is_some(), "{name} family");
    }
    assert_eq!(FAMILIES.len(), SCENARIOS.len());
    for sc in SCENARIOS {
        let f = family(sc.name).unwrap_or_else(|| panic!("family {}", sc.name));
        assert_eq!(f.scenario().name, sc.name);
        let bicycles = f
            .machines
            .iter()
            .all(|m| matches!(m, MachineClass::RoadBike | MachineClass::Mtb));
        assert_eq!(bicycles, sc.kind == Kind::Bicycle, "{}", sc.name);
    }
    assert!(family("no-such-family").is_none());
}

// ---------------------------------------------------------------- determinism

fn same_draw(a: &Draw, b: &Draw) -> bool {
    let road = |d: &Draw| {
        let r = &d.course.road;
        let n = (r.length() / 0.7) as usize;
        (0..=n)
            .flat_map(|i| {
                let s = i as f64 * 0.7;
                let p = r.position(s);
                [r.curvature(s), r.slope(s), r.bank(s), p.n, p.e, p.d]
            })
            .map(f64::to_bits)
            .collect::<Vec<_>>()
    };
    a.config == b.config
        && a.machine == b.machine
        && a.imu == b.imu
        && a.gnss == b.gnss
        && a.pace.to_bits() == b.pace.to_bits()
        && a.course.speed_targets == b.course.speed_targets
        && a.course.stops == b.course.stops
        && road(a) == road(b)
}

#[test]
fn each_draw_is_deterministic_from_its_seed() {
    for f in FAMILIES {
        for seed in [TUNE_SEEDS.start, TEST_SEEDS.start + 7, 42] {
            assert!(same_draw(&f.draw(seed), &f.draw(seed)), "{} {seed}", f.name);
        }
        assert!(
            !same_draw(&f.draw(TUNE_SEEDS.start), &f.draw(TUNE_SEEDS.start + 1)),
            "{}: two seeds, one draw",
            f.name
        );
    }
    // Two families, one seed: independent draws.
    let (a, b) = (
        family("bicycle-descent").unwrap().draw(1000),
        family("bicycle-mountain").unwrap().draw(1000),
    );
    assert_ne!(a.config.rider, b.config.rider);
}

#[test]
fn same_seed_gives_identical_simulated_samples() {
    for name in ["motorcycle-slalom", "bicycle-criterium"] {
        let f = family(name).unwrap();
        let ride = |seed| {
            f.draw(seed)
                .simulate(20.0, &mut |_| {})
                .unwrap_or_else(|e| panic!("{name}: {e}"))
        };
        let (a, b, c) = (ride(2001), ride(2001), ride(2002));
        assert_eq!(a.scenario, name);
        assert_eq!(a.seed, 2001);
        assert_eq!(bits(&a), bits(&b), "{name}");
        assert_ne!(col(&a, "gyro_x"), col(&c, "gyro_x"), "{name}");
    }
}

// ---------------------------------------------------------------- ranges

fn check_ranges(d: &Draw) -> Result<(), TestCaseError> {
    let (cfg, m, sc) = (&d.config, &d.machine, d.scenario);
    let mr = m.class.ranges();
    let r = &cfg.rider;
    let name = d.family;
    prop_assert!(
        RIDER.lean_lead.contains(r.lean_lead),
        "{name} lead {}",
        r.lean_lead
    );
    prop_assert!(RIDER.lean_smoothing.contains(r.lean_smoothing));
    prop_assert!(RIDER.speed_gain.contains(r.speed_gain));
    prop_assert!(RIDER.accel_lag.contains(r.accel_lag));
    prop_assert!(RIDER.pace.contains(d.pace));
    prop_assert!(mr.body_lean_deg.contains(r.body_lean_deg));
    prop_assert!(r.body_lean_deg.abs() <= 15.0);
    let share = m.rider_mass * m.rider_cog_height / ((m.mass + m.rider_mass) * m.cog_height);
    prop_assert!((r.body_lean_share - share).abs() < 1e-12);
    prop_assert!(r.body_lean_share > 0.0 && r.body_lean_share < 1.0);
    if sc.kind == Kind::Bicycle {
        prop_assert_eq!(r.roll_oscillation_fmin, r.roll_oscillation_fmax);
        prop_assert!(RIDER.cadence_rpm.contains(60.0 * r.roll_oscillation_fmin));
        prop_assert!(RIDER.pedalling_sway_deg.contains(r.roll_oscillation_deg));
    } else {
        prop_assert!(RIDER.roll_oscillation_deg.contains(r.roll_oscillation_deg));
    }
    // Machine.
    prop_assert!(d.scenario.name == name);
    prop_assert!(mr.mass.contains(m.mass));
    prop_assert!(RIDER.mass.contains(m.rider_mass));
    prop_assert!(mr.cog_height.contains(m.machine_cog_height));
    prop_assert!(mr.rider_cog_height.contains(m.rider_cog_height));
    prop_assert!(m.cog_height > m.machine_cog_height && m.cog_height < m.rider_cog_height);
    prop_assert!(mr.tyre_radius.contains(m.tyre_radius));
    prop_assert!((0.0125..=0.095).contains(&m.tyre_radius));
    prop_assert!(mr.wheel_radius.contains(m.wheel_radius));
    let total = m.mass + m.rider_mass;
    let (kx, ky) = (
        (m.roll_inertia / total).sqrt(),
        (m.pitch_inertia / total).sqrt(),
    );
    prop_assert!(mr.roll_gyration.contains(kx * (1.0 - 1e-12)) || mr.roll_gyration.contains(kx));
    prop_assert!(mr.pitch_gyration.contains(ky * (1.0 - 1e-12)) || mr.pitch_gyration.contains(ky));
    let v = &cfg.vehicle;
    prop_assert_eq!(v.cog_height, m.cog_height);
    prop_assert_eq!(v.tyre_radius, m.tyre_radius);
    let lean_cap = sc.lean_max_deg.min(m.lean_clearance_deg);
    prop_assert!(v.lean_max_deg <= lean_cap && v.lean_max_deg >= RIDER.lean_use.lo * lean_cap);
    prop_assert!(v.brake_max <= mr.brake_max.hi.min(sc.brake_max));
    prop_assert!(v.brake_max >= RIDER.brake_use.lo * mr.brake_max.lo.min(sc.brake_max));
    prop_assert!(mr.accel_max.contains(v.accel_max));
    prop_assert!(mr.pitch_per_g_deg.contains(v.pitch_per_g_deg));
    prop_assert!(mr.pitch_freq_hz.contains(v.pitch_freq_hz));
    prop_assert!(RIDER.trail_braking.contains(v.trail_braking));
    // Sensors.
    let s = &cfg.sensors;
    prop_assert!(
        s.validate(1.0 / 500.0).is_ok(),
        "{:?}",
        s.validate(1.0 / 500.0)
    );
    prop_assert_eq!(s.encoder.ct, m.tyre_radius);
    prop_assert_eq!(s.encoder.radius, m.wheel_radius);
    let deg = std::f64::consts::PI / 180.0;
    prop_assert!(s.gyro.turn_on_bias_max <= 3.0 * deg + 1e-15);
    match d.imu {
        ImuGrade::Phone => {
            prop_assert!(s.gyro.turn_on_bias_max >= 0.5 * deg - 1e-15);
            prop_assert!((1.0 * deg..=3.0 * deg).contains(&s.gyro.misalignment_sigma));
        }
        ImuGrade::Automotive => {
            prop_assert!((10.0..=25.0).contains(&s.gyro.bandwidth));
        }
        ImuGrade::Tactical => {
            prop_assert!(s.gyro.turn_on_bias_max <= 0.1 * deg + 1e-15);
        }
    }
    let g = d.gnss.ranges();
    prop_assert_eq!(s.gnss.rate, d.gnss.rate());
    prop_assert!(g.latency.contains(s.gnss.latency));
    prop_assert!(g.horizontal_sigma.contains(s.gnss.horizontal_sigma));
    prop_assert!(g.speed_sigma.contains(s.gnss.speed_sigma));
    prop_assert!(g.smoothing_alpha.contains(s.gnss.smoothing_alpha));
    if d.gnss != GnssGrade::BikeComputer1Hz {
        prop_assert_eq!(s.gnss.smoothing_alpha, 1.0);
    }
    // Road.
    prop_assert!(UNEVENNESS_GD.contains(d.unevenness_gd));
    let road = &d.course.road;
    let v0 = d.course.speed_targets[0].1;
    let mut s_ = 0.0;
    while s_ <= 10.0 * v0 {
        prop_assert_eq!(road.curvature(s_), 0.0);
        prop_assert_eq!(road.slope(s_), 0.0);
        prop_assert_eq!(road.bank(s_), 0.0);
        s_ += 0.5;
    }
    let slope_max = 0.10f64.atan() + unevenness_slope_bound();
    let (mut kmax, mut kbig) = (0.0f64, 0.0f64);
    let mut s_ = 0.0;
    while s_ <= road.length() {
        prop_assert!(road.bank(s_).abs() <= 8.0 * deg + 1e-12, "{name} bank");
        prop_assert!(
            road.slope(s_).abs() <= slope_max,
            "{name} slope {}",
            road.slope(s_)
        );
        let k = road.curvature(s_).abs();
        kmax = kmax.max(k);
        if (1.0 / 400.0..=1.0 / 200.0).contains(&k) {
            kbig = kbig.max(k);
        }
        s_ += 1.0;
    }
    match name {
        "motorcycle-mountain" => {
            prop_assert!(
                (1.0 / 40.0..=1.0 / 12.0 + 1e-12).contains(&kmax),
                "{name} hairpins"
            );
        }
        "bicycle-mountain" => prop_assert!((1.0 / 30.0..=1.0 / 9.0 + 1e-12).contains(&kmax)),
        "motorcycle-track" => prop_assert!(kbig > 0.0, "track without a 200-400 m sweeper"),
        "motorcycle-city" => {
            prop_assert!(!d.course.stops.is_empty());
            prop_assert!(d
                .course
                .stops
                .iter()
                .all(|&(_, w)| (2.0..=30.0).contains(&w)));
        }
        _ => {}
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn draws_respect_their_documented_ranges(f in 0..FAMILIES.len(), seed in any::<u64>()) {
        check_ranges(&FAMILIES[f].draw(seed))?;
    }
}

#[test]
fn both_doppler_settings_and_every_grade_occur() {
    let draws: Vec<Draw> = FAMILIES
        .iter()
        .flat_map(|f| Split::Tune.seeds(40).into_iter().map(|s| f.draw(s)))
        .collect();
    assert!(draws.iter().any(|d| d.config.sensors.gnss.doppler));
    assert!(draws.iter().any(|d| !d.config.sensors.gnss.doppler));
    for grade in [
        GnssGrade::BikeComputer1Hz,
        GnssGrade::Phone1Hz,
        GnssGrade::Logger10Hz,
        GnssGrade::Logger25Hz,
    ] {
        assert!(draws.iter().any(|d| d.gnss == grade), "{}", grade.name());
    }
    for imu in [ImuGrade::Phone, ImuGrade::Automotive, ImuGrade::Tactical] {
        assert!(draws.iter().any(|d| d.imu == imu), "{}", imu.name());
    }
    for class in [
        MachineClass::RoadBike,
        MachineClass::Mtb,
        MachineClass::SportMotorcycle,
        MachineClass::Tourer,
        MachineClass::Scooter,
    ] {
        assert!(
            draws.iter().any(|d| d.machine.class == class),
            "{}",
            class.name()
        );
    }
}
// ---------------------------------------------------------------- new models

/// A bike computer's alpha-beta smoothing cuts white position noise and
/// follows a constant-velocity straight without lag; without Doppler the
/// speed and course are empty.
#[test]
fn gnss_smoothing_and_doppler_switch() {
    use leanest_sim::config::SimConfig;
    use leanest_sim::ride::simulate_course;
    use leanest_sim::road::RoadBuilder;
    let course = RoadBuilder::new(30.0, 15.0).straight(3000.0).build();
    let base = SimConfig::for_scenario(find("bicycle-criterium").unwrap());
    let run = |alpha: f64, doppler: bool| {
        let mut cfg = base.clone();
        cfg.sensors.gnss.horizontal_sigma = 0.0;
        cfg.sensors.gnss.horizontal_white = 2.0;
        cfg.sensors.gnss.latency = 0.0;
        cfg.sensors.gnss.smoothing_alpha = alpha;
        cfg.sensors.gnss.doppler = doppler;
        simulate_course("straight", &course, &cfg, 11, 10.0, &mut |_| {}).unwrap()
    };
    // Errors in metres after the tracker has settled (20 s).
    let errors = |r: &SimulatedRide| {
        let (t, lat, lon) = (col(r, "t"), col(r, "lat"), col(r, "lon"));
        let (lat0, lon0) = (col(r, "lat_ref"), col(r, "lon_ref"));
        let m = 6.371e6f64.to_radians();
        let c = lat0[0].to_radians().cos();
        (0..t.len())
            .filter(|&k| t[k] > 20.0 && lat[k].is_finite())
            .map(|k| ((lat[k] - lat0[k]) * m, (lon[k] - lon0[k]) * m * c))
            .collect::<Vec<_>>()
    };
    let rms = |e: &[(f64, f64)]| {
        (e.iter().map(|p| p.0 * p.0 + p.1 * p.1).sum::<f64>() / e.len() as f64).sqrt()
    };
    let mean = |e: &[(f64, f64)]| {
        let n = e.len() as f64;
        (e.iter().map(|p| p.0).sum::<f64>() / n).hypot(e.iter().map(|p| p.1).sum::<f64>() / n)
    };
    let (raw, smooth) = (errors(&run(1.0, true)), errors(&run(0.3, true)));
    assert!(raw.len() > 150 && raw.len() == smooth.len());
    // White noise of 2 m per axis: raw RMS ~2.8 m; an alpha-beta tracker
    // with alpha = 0.3 passes well under half the variance.
    assert!(
        rms(&smooth) < 0.75 * rms(&raw),
        "{} vs {}",
        rms(&smooth),
        rms(&raw)
    );
    // No lag on a straight at constant speed: the mean error is noise only
    // (sigma of the mean ~ 2.8 m / sqrt(n) ~ 0.2 m).
    assert!(mean(&smooth) < 0.6, "mean error {}", mean(&smooth));
    let off = run(1.0, false);
    let (lat, gs, course_) = (
        col(&off, "lat"),
        col(&off, "gnss_speed"),
        col(&off, "course"),
    );
    assert!(lat.iter().filter(|x| x.is_finite()).count() > 150);
    assert!(gs.iter().all(|x| x.is_nan()) && course_.iter().all(|x| x.is_nan()));
}

/// A rider who trail-brakes less brakes earlier: on the friction diamond
/// the planned speed is nowhere above the ellipse's, and lower on the
/// corner entry.
#[test]
fn less_trail_braking_brakes_earlier() {
    use leanest_sim::plan::plan;
    use leanest_sim::road::RoadBuilder;
    use leanest_sim::vehicle::VehicleConfig;
    let course = RoadBuilder::new(0.0, 40.0)
        .straight(600.0)
        .turn(60.0, 90.0, 60.0)
        .straight(300.0)
        .build();
    let speeds = |t: f64| {
        let v = VehicleConfig {
            trail_braking: t,
            ..VehicleConfig::motorcycle()
        };
        let legs = plan(&course, &v);
        (0..1900)
            .map(|i| legs[0].at(i as f64 * 0.5).0)
            .collect::<Vec<_>>()
    };
    let (ellipse, diamond) = (speeds(1.0), speeds(0.0));
    assert!(ellipse.iter().zip(&diamond).all(|(e, d)| d <= &(e + 1e-9)));
    // On the clothoid entry (600-660 m) the diamond rider is slower.
    let entry = 1200..1320;
    assert!(entry.clone().any(|i| diamond[i] < ellipse[i] - 0.1));
}
