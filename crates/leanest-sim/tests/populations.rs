//! Populations (issue 20): draws are deterministic, respect their documented
//! ranges, are kinematically consistent in every family, and the tune and
//! test seeds never overlap.

use leanest_core::kinematics::{attitude_rates, body_to_world, wrap_pi, Attitude, Body};
use leanest_core::G;
use leanest_sim::population::{
    family, Draw, GnssGrade, ImuGrade, MachineClass, Split, FAMILIES, RIDER, TEST_SEEDS,
    TUNE_SEEDS, UNEVENNESS_BAND, UNEVENNESS_GD,
};
use leanest_sim::ride::SimulatedRide;
use leanest_sim::road::Road;
use leanest_sim::scenario::{find, Kind, SCENARIOS};
use proptest::prelude::*;

fn col<'a>(r: &'a SimulatedRide, name: &str) -> &'a [f64] {
    r.column(name).unwrap_or_else(|| panic!("column {name}"))
}

fn bits(r: &SimulatedRide) -> Vec<u64> {
    r.columns.iter().flatten().map(|v| v.to_bits()).collect()
}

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

/// Largest slope the unevenness can add: 16 cosines, each contributing at
/// most twice its amplitude `sqrt(2 (2 pi n0)^2 Gd dn)` (see the module docs).
fn unevenness_slope_bound() -> f64 {
    let g = (std::f64::consts::TAU * 0.1).powi(2) * UNEVENNESS_GD.hi;
    let dn = (UNEVENNESS_BAND.hi - UNEVENNESS_BAND.lo) / 16.0;
    32.0 * (2.0 * g * dn).sqrt()
}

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

// ---------------------------------------------------------------- kinematics

/// The attitude that RK4 integration of the error-free body rates reaches,
/// against the true attitude: the worst difference, rad. RK4 with step
/// `2h` uses samples `k, k+1, k+2` as its stage points; the simulator's rates
/// are central differences of the attitude on the fine grid, whose errors
/// telescope (see tests/physics.rs), so only RK4's `O(h^4)` remains.
fn attitude_error(r: &SimulatedRide) -> f64 {
    let (t, wx, wy, wz) = (
        col(r, "t"),
        col(r, "gyro_x_ref"),
        col(r, "gyro_y_ref"),
        col(r, "gyro_z_ref"),
    );
    let (roll, pitch, yaw) = (col(r, "roll_ref"), col(r, "pitch_ref"), col(r, "yaw_ref"));
    let w = |k: usize| Body {
        x: wx[k],
        y: wy[k],
        z: wz[k],
    };
    let f = |a: [f64; 3], w: Body| {
        let r = attitude_rates(
            Attitude {
                roll: a[0],
                pitch: a[1],
                yaw: a[2],
            },
            w,
        );
        [r.roll, r.pitch, r.yaw]
    };
    let add =
        |a: [f64; 3], d: [f64; 3], h: f64| [a[0] + h * d[0], a[1] + h * d[1], a[2] + h * d[2]];
    let mut a = [roll[0], pitch[0], yaw[0]];
    let (mut worst, mut k) = (0.0f64, 0);
    while k + 2 < t.len() {
        let h = t[k + 2] - t[k];
        let k1 = f(a, w(k));
        let k2 = f(add(a, k1, h / 2.0), w(k + 1));
        let k3 = f(add(a, k2, h / 2.0), w(k + 1));
        let k4 = f(add(a, k3, h), w(k + 2));
        for i in 0..3 {
            a[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        k += 2;
        let err = [a[0] - roll[k], a[1] - pitch[k], wrap_pi(a[2] - yaw[k])];
        worst = err.iter().fold(worst, |m, e| m.max(e.abs()));
    }
    worst
}

/// Where the road's tangent has a kink in its second derivative, and how
/// big: `(s, J)` with `J` the jump of `|d''|`, from the curvature knots (the
/// jump of `kappa'` between clothoid segments), the slope's smoothstep knots
/// (`sigma'' = +-6 delta / L^2` at a segment's ends) and both ends of the
/// unevenness' fade-in (`w''` steps by `6 / fade^2` times the sum).
fn tangent_kinks(road: &Road) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let rate = |w: &[(f64, f64)]| {
        if w[1].0 > w[0].0 {
            (w[1].1 - w[0].1) / (w[1].0 - w[0].0)
        } else {
            0.0
        }
    };
    let k = road.curvature_profile().knots();
    for i in 0..k.len() {
        let left = if i >= 1 { rate(&k[i - 1..=i]) } else { 0.0 };
        let right = if i + 1 < k.len() {
            rate(&k[i..=i + 1])
        } else {
            0.0
        };
        out.push((k[i].0, (right - left).abs()));
    }
    let sk = road.slope_profile().knots();
    let curv = |w: &[(f64, f64)]| {
        let l = w[1].0 - w[0].0;
        if l > 0.0 {
            6.0 * (w[1].1 - w[0].1).abs() / (l * l)
        } else {
            0.0
        }
    };
    for i in 0..sk.len() {
        let left = if i >= 1 { curv(&sk[i - 1..=i]) } else { 0.0 };
        let right = if i + 1 < sk.len() {
            curv(&sk[i..=i + 1])
        } else {
            0.0
        };
        out.push((sk[i].0, left + right));
    }
    if let Some(u) = road.unevenness() {
        let sum: f64 = u.waves.iter().map(|w| 2.0 * w.1).sum();
        let j = 6.0 / (u.fade * u.fade) * sum;
        out.push((u.start, j));
        out.push((u.start + u.fade, j));
    }
    out
}

/// Error-free accelerometers against the central second difference of the
/// mounting point's position `p + R r`, both as world-frame accelerations.
///
/// The second difference is a triangle-weighted mean of the true
/// acceleration over `[t - h, t + h]`:
/// `D2 p(t) = int (1 - |tau|/h) p''(t + tau) dtau / h`. So it lies within the
/// range that `p''` takes on the stencil. Where `p''` is monotone between
/// samples that range is spanned by the three samples, and the curvature of
/// `p''` between samples adds at most `h^2/8 |p''''|`: about 1.3e-4 m/s^2 for
/// a 2 Hz, 0.6 degree roll oscillation at a 1 m lever arm at 500 Hz, hence a
/// slack of 1e-3 m/s^2.
///
/// The road's positions come from Simpson's rule on a 1 m grid plus one
/// partial Simpson step from the last grid point, exact for cubics. In a
/// grid cell that holds a kink of jump `J` in the tangent's second
/// derivative, the partial step errs by up to `J (1 m)^3 / 324` (a truncated
/// parabola, worst with the kink a third of the way into the step), which the
/// second difference turns into up to `4 J / 324 / h^2`: samples whose
/// stencil lies within a metre of such a kink get that slack too.
///
/// Known discretisations of the simulator get their own slack, or samples
/// are left out:
///
/// - the rider's roll oscillation fades in with `min(v / 5, 1)`
///   (motion.rs): where the speed crosses 5 m/s the roll rate steps by up to
///   `amp |a| / 5`, an impulse in the mounting point's acceleration of area
///   `|r| amp |a| / 5`, which the second difference spreads as at most
///   `1/h` of it and the simulator's central-difference angular
///   acceleration as `1/(2h)`: slack `1.5 |r| amp |a| / (5 h)`;
/// - coming to rest, the drive (drive.rs) ends the last step at zero speed
///   with whatever deceleration that takes, then reports zero: the samples
///   whose stencil holds the onset of a standstill are left out;
/// - the first and last two samples, where the simulator's rates and angular
///   accelerations are one-sided differences.
///
/// Returns the worst excess over the bound and the fraction of samples
/// within 1e-3 m/s^2 of the sample itself.
fn accelerometer_excess(r: &SimulatedRide, road: &Road, lever: [f64; 3], amp: f64) -> (f64, f64) {
    let (v, al) = (col(r, "speed_ref"), col(r, "acc_long_ref"));
    let (wx, wy, wz) = (
        col(r, "gyro_x_ref"),
        col(r, "gyro_y_ref"),
        col(r, "gyro_z_ref"),
    );
    let arm = lever.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (t, pn, pe, pd) = (
        col(r, "t"),
        col(r, "pos_n_ref"),
        col(r, "pos_e_ref"),
        col(r, "pos_d_ref"),
    );
    let dist = col(r, "distance_ref");
    let (roll, pitch, yaw) = (col(r, "roll_ref"), col(r, "pitch_ref"), col(r, "yaw_ref"));
    let (ax, ay, az) = (
        col(r, "acc_x_ref"),
        col(r, "acc_y_ref"),
        col(r, "acc_z_ref"),
    );
    let kinks = tangent_kinks(road);
    let att = |k: usize| Attitude {
        roll: roll[k],
        pitch: pitch[k],
        yaw: yaw[k],
    };
    let mount = |k: usize| {
        let m = body_to_world(att(k), Body::from_array(lever));
        [pn[k] + m.n, pe[k] + m.e, pd[k] + m.d]
    };
    // The accelerometer's specific force back in the world, plus gravity.
    let acc = |k: usize| {
        let a = body_to_world(
            att(k),
            Body {
                x: ax[k],
                y: ay[k],
                z: az[k],
            },
        );
        [a.n, a.e, a.d + G]
    };
    let (mut worst, mut good) = (0.0f64, 0usize);
    for k in 2..t.len() - 2 {
        let h = t[k + 1] - t[k];
        let (s_lo, s_hi) = (dist[k - 1] - 1.0, dist[k + 1] + 1.0);
        let j: f64 = kinks
            .iter()
            .filter(|&&(s, _)| s >= s_lo && s <= s_hi)
            .map(|&(_, j)| j)
            .sum();
        let mut slack = 1e-3 + 4.0 * j / 324.0 / (h * h);
        // The simulator's angular acceleration is a central difference of
        // the body rates, off by `h^2/6 |w'''|` (w''' from five samples).
        let w3 = [wx, wy, wz]
            .iter()
            .map(|w| {
                (w[k + 2] - 2.0 * w[k + 1] + 2.0 * w[k - 1] - w[k - 2]).abs() / (2.0 * h * h * h)
            })
            .fold(0.0, f64::max);
        slack += arm * h * h / 6.0 * w3;
        // Crossing a grid point, the partial Simpson step's error
        // `-u^5 d''''/2880` (`u` metres into the cell) restarts from zero:
        // its rate jumps by `5 v |d''''| / 2880`, which the second
        // difference turns into `5 v |d''''| / (2880 h)` (`d''''` from a
        // five-point fourth difference at 0.5 m).
        if dist[k - 1].floor() != dist[k + 1].floor() {
            let s = dist[k];
            let q = 0.5;
            let d4 = [0usize, 1, 2]
                .iter()
                .map(|&i| {
                    let c = |x: f64| {
                        let d = road.tangent(x);
                        [d.n, d.e, d.d][i]
                    };
                    (c(s + 2.0 * q) - 4.0 * c(s + q) + 6.0 * c(s) - 4.0 * c(s - q) + c(s - 2.0 * q))
                        .abs()
                        / q.powi(4)
                })
                .fold(0.0, f64::max);
            slack += 5.0 * v[k] * d4 / (2880.0 * h);
        }
        let win = &v[k - 2..=k + 2];
        let (vlo, vhi) = (
            win.iter().copied().fold(f64::INFINITY, f64::min),
            win.iter().copied().fold(0.0, f64::max),
        );
        if vlo <= 5.0 && vhi >= 5.0 {
            let a = al[k - 2..=k + 2].iter().fold(0.0f64, |m, x| m.max(x.abs()));
            slack += 1.5 * arm * amp * a / (5.0 * h);
        }
        if (k - 2..=k + 2).any(|i| v[i] == 0.0) && (k - 2..=k + 2).any(|i| v[i] > 0.0) {
            continue;
        }
        let (p0, p1, p2) = (mount(k - 1), mount(k), mount(k + 1));
        let (a0, a1, a2) = (acc(k - 1), acc(k), acc(k + 1));
        let mut near = true;
        for i in 0..3 {
            let d2 = (p0[i] - 2.0 * p1[i] + p2[i]) / (h * h);
            let spread = (a0[i] - a1[i]).abs().max((a2[i] - a1[i]).abs());
            let err = (d2 - a1[i]).abs();
            worst = worst.max(err - spread - slack);
            near &= err < 1e-3;
        }
        good += near as usize;
    }
    (worst, good as f64 / (t.len() - 4) as f64)
}

#[test]
fn every_family_is_kinematically_consistent() {
    for f in FAMILIES {
        let d = f.draw(TUNE_SEEDS.start);
        let r = d
            .simulate(500.0, &mut |_| {})
            .unwrap_or_else(|e| panic!("{}: {e}", f.name));
        let att = attitude_error(&r).to_degrees();
        let (excess, near) = accelerometer_excess(
            &r,
            &d.course.road,
            d.config.sensors.mount.imu_lever_arm,
            d.config.rider.roll_oscillation_deg.to_radians(),
        );
        println!(
            "{:20} attitude {:.5} deg, accel excess {:.2e} m/s^2, {:.4} within 1e-3",
            f.name, att, excess, near
        );
        assert!(att < 0.05, "{}: attitude error {att:.4} deg", f.name);
        assert!(
            excess <= 0.0,
            "{}: accelerometer off by {excess:.3e} m/s^2 beyond the stencil bound",
            f.name
        );
        // roll_cog_ref is the machine's roll plus the body-lean share.
        let (roll, cog) = (col(&r, "roll_ref"), col(&r, "roll_cog_ref"));
        let beta = d.config.rider.body_lean_deg.to_radians() * d.config.rider.body_lean_share;
        assert!(roll
            .iter()
            .zip(cog)
            .all(|(a, b)| (b - a).abs() <= beta.abs() + 1e-12));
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

// ---------------------------------------------------------------- cars

#[test]
fn car_families_draw_deterministically_within_their_ranges_and_drive() {
    use leanest_sim::car::CAR_SCENARIOS;
    use leanest_sim::population::{
        car_family, CAR_FAMILIES, CAR_PAYLOAD, CAR_PRESETS, CAR_TORQUE_BIAS,
    };
    assert_eq!(CAR_FAMILIES.len(), CAR_SCENARIOS.len());
    for sc in CAR_SCENARIOS {
        let f = car_family(sc.name).unwrap_or_else(|| panic!("{}", sc.name));
        for seed in Split::Tune.seeds(30) {
            let (a, b) = (f.draw(seed), f.draw(seed));
            assert_eq!(a.config, b.config);
            assert_eq!(a.course.speed_targets, b.course.speed_targets);
            let base = leanest_sim::car::CarParams::preset(a.preset).unwrap();
            assert!(CAR_PRESETS.contains(&a.preset));
            assert!(CAR_PAYLOAD.contains(a.payload));
            assert!((a.config.vehicle.mass - base.mass - a.payload).abs() < 1e-9);
            assert!(a.config.vehicle.check().is_ok());
            let s = &a.config.sensors;
            assert!(s.check(1e-3).is_ok());
            let g = a.grade.ranges();
            assert!(
                g.accel_bias.contains(s.accel.bias_max) && g.gyro_bias.contains(s.gyro.bias_max)
            );
            assert!(g.accel_noise.contains(s.accel.noise) && g.gyro_noise.contains(s.gyro.noise));
            assert!(CAR_TORQUE_BIAS.contains(s.torque.bias_max));
            let road = &a.course.road;
            let v0 = a.course.speed_targets[0].1;
            let mut x = 0.0;
            while x <= 10.0 * v0 {
                assert_eq!(
                    (road.curvature(x), road.slope(x), road.bank(x)),
                    (0.0, 0.0, 0.0)
                );
                x += 0.5;
            }
            let mut x = 0.0;
            while x <= road.length() {
                assert!(road.bank(x).abs() <= 8f64.to_radians() + 1e-12);
                assert!(road.slope(x).abs() <= 0.12f64.atan() + unevenness_slope_bound());
                x += 1.0;
            }
        }
        // Every family drives to the end; same seed, same samples.
        let d = f.draw(TEST_SEEDS.start);
        let ride = |d: &leanest_sim::population::CarDraw| {
            d.simulate(20.0, &mut |_| {})
                .unwrap_or_else(|e| panic!("{}: {e}", sc.name))
        };
        let (r1, r2) = (ride(&d), ride(&f.draw(TEST_SEEDS.start)));
        assert_eq!(r1.scenario, sc.name);
        assert_eq!(bits(&r1), bits(&r2));
        let dist = col(&r1, "distance_ref");
        assert!(dist[dist.len() - 1] >= d.course.road.length() - 1.0);
    }
}
