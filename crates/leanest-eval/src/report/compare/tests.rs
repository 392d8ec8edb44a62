//! Tests of the compare report.

use super::*;

/// A ride of `n` rows at 10 Hz on clock `t_log = t0 + t`: two corners
/// (right then left) of a 0.5 rad sine lean, speed dipping in each.
fn ride(name: &str, t0: f64, n: usize, lean_gain: f64) -> Log {
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
    let t_log: Vec<f64> = t.iter().map(|x| x + t0).collect();
    let roll: Vec<f64> = t_log
        .iter()
        .map(|x| lean_gain * 0.5 * (std::f64::consts::TAU * x / 20.0).sin())
        .collect();
    let speed: Vec<f64> = roll.iter().map(|r| 20.0 - 10.0 * r.abs()).collect();
    let acc_lat: Vec<f64> = roll.iter().map(|r| G * r.tan()).collect();
    Log::from_columns(
        name,
        ["t", "t_log", "roll", "speed", "acc_lat"]
            .map(String::from)
            .to_vec(),
        vec![t, t_log, roll, speed, acc_lat],
    )
    .unwrap()
}

/// `a` with `b` overlaid, aligned by time, and `truth` if given.
fn time_pair<'a>(a: &'a Log, b: &'a Log, truth: Option<&'a Log>) -> ReportInput<'a> {
    ReportInput {
        est: Some(a),
        truth,
        compare: vec![Overlay {
            label: "b".into(),
            log: b,
            align: choose(a, b, AlignMode::Time).unwrap(),
        }],
        ..Default::default()
    }
}

/// The columns `(from, to)` of `log`, renamed, with its `t` and `t_log`.
fn keep(log: &Log, name: &str, cols: &[(&str, &str)]) -> Log {
    let mut names = vec!["t".to_string(), "t_log".to_string()];
    let mut data = vec![log.t().to_vec(), log.time_axis().to_vec()];
    for (from, to) in cols {
        names.push(to.to_string());
        data.push(log.column(from).unwrap().to_vec());
    }
    Log::from_columns(name, names, data).unwrap()
}

#[test]
fn overlap_is_the_common_span_on_each_logs_clock() {
    let a = ride("a", 100.0, 201, 1.0); // 100..120 s
    let b = ride("b", 110.0, 201, 1.0); // 110..130 s
    let c = ride("c", 200.0, 11, 1.0);
    let (lo, hi) = overlap(&a, &b).unwrap();
    assert!((lo - 110.0).abs() < 1e-9 && (hi - 120.0).abs() < 1e-9);
    assert_eq!(overlap(&a, &c), None);
}

#[test]
fn alignment_reads_the_other_at_the_same_instant() {
    // b starts 3.05 s later on the shared clock (its rows fall between
    // a's): its roll at a's row i is the same function at a's time.
    let a = ride("a", 100.0, 401, 1.0);
    let b = ride("b", 103.05, 301, 1.0);
    let how = choose(&a, &b, AlignMode::Auto).unwrap();
    assert!(matches!(how, Alignment::Time { .. }));
    let r = aligned(&a, &b, &how, "roll").unwrap();
    let ta = a.time_axis();
    for (i, (&ti, &v)) in ta.iter().zip(&r).enumerate() {
        if !(103.05..=103.05 + 30.0).contains(&ti) {
            assert!(v.is_nan(), "row {i} at {ti} is outside b");
        } else {
            // Linear interpolation of a sine over 0.1 s: error below
            // h^2/8 * max|f''| = 0.01/8 * 0.5 (2 pi/20)^2.
            let exact = 0.5 * (std::f64::consts::TAU * ti / 20.0).sin();
            let bound = 0.01 / 8.0 * 0.5 * (std::f64::consts::TAU / 20.0).powi(2) + 1e-12;
            assert!((v - exact).abs() <= bound, "row {i}: {v} vs {exact}");
        }
    }
}

#[test]
fn a_roll_scaled_by_1_1_gives_a_max_lean_ten_percent_larger_per_corner() {
    let a = ride("a", 50.0, 601, 1.0);
    let b = ride("b", 50.0, 601, 1.1);
    let input = time_pair(&a, &b, None);
    let s = series(&input);
    assert_eq!(s.len(), 2);
    let t = a.t();
    // Corners of a 20 s period sine: each half period.
    let mut seen = 0;
    for (start, end) in [(0.5, 9.5), (10.5, 19.5), (20.5, 29.5)] {
        let (x, y) = (
            corner_stats(t, &s[0], start, end),
            corner_stats(t, &s[1], start, end),
        );
        let (lx, ly) = (x.max_lean.unwrap(), y.max_lean.unwrap());
        assert!((ly - lx - 0.1 * lx).abs() < 1e-9 * lx, "{lx} {ly}");
        // acc_lat = g tan(roll): larger, not by 10 %.
        assert!(y.max_acc_lat.unwrap() > 1.1 * x.max_acc_lat.unwrap());
        // speed = 20 - 10 |roll| (m/s): the apex is 10 * 0.1 * |roll|max slower.
        let dv = 3.6 * 10.0 * 0.1 * lx.to_radians();
        assert!((x.apex_speed.unwrap() - y.apex_speed.unwrap() - dv).abs() < 1e-9);
        seen += 1;
    }
    assert_eq!(seen, 3);
}

#[test]
fn a_difference_that_rounds_to_zero_has_no_minus() {
    assert_eq!(signed(-0.001, 2), "+0.00");
    assert_eq!(signed(-0.01, 2), "-0.01");
    assert_eq!(signed(1.25, 1), "+1.2");
}

#[test]
fn estimates_without_speed_take_the_truths_as_the_single_report_does() {
    // Two roll-only estimates (an IMU method's output) of the ride `a`,
    // with `a` as the truth: speed and accelerations come from its
    // `_ref` columns for both, read at the same instants.
    let full = ride("truth", 100.0, 301, 1.0);
    let truth = keep(
        &full,
        "truth",
        &[("speed", "speed_ref"), ("acc_lat", "acc_lat_ref")],
    );
    let speed = full.column("speed").unwrap();
    let roll_only =
        |name: &str, t0: f64| keep(&ride(name, t0, 201, 1.0), name, &[("roll", "roll")]);
    // Input 2 starts 5 s after input 1 on the shared clock.
    let (a, b) = (roll_only("a", 100.0), roll_only("b", 105.0));
    let mut input = time_pair(&a, &b, Some(&truth));
    let s = series(&input);
    let (v1, v2) = (s[0].speed.as_ref().unwrap(), s[1].speed.as_ref().unwrap());
    // The truth's rows are input 1's (same clock, 0.1 s apart).
    assert!(v1.iter().zip(speed).all(|(x, y)| (x - y).abs() < 1e-9));
    for (i, &ti) in a.time_axis().iter().enumerate() {
        if ti < 105.0 {
            assert!(v2[i].is_nan(), "row {i}: input 2 has not started");
        } else {
            // On the same instant, the truth (rows coincide up to rounding).
            assert!((v2[i] - v1[i]).abs() < 1e-9, "row {i}");
        }
    }
    assert!(s
        .iter()
        .all(|x| x.acc_lat.is_some() && x.acc_long.is_none()));
    assert!(s[1].roll.is_some());
    // Aligned by distance input 2 is another ride: input 1's truth is
    // not its own, so it gets none.
    if let Some(o) = input.compare.first_mut() {
        o.align = Alignment::Distance {
            map: DistanceMap {
                at: vec![None; a.len()],
                positions: "test",
                median_residual: 0.0,
                closed: false,
                passes: 1,
            },
            why: String::new(),
        };
    }
    let s = series(&input);
    assert!(s[0].speed.is_some() && s[1].speed.is_none() && s[1].acc_lat.is_none());
}

#[test]
fn a_single_input_has_no_compare_series() {
    let a = ride("a", 0.0, 11, 1.0);
    let input = ReportInput {
        est: Some(&a),
        ..Default::default()
    };
    assert!(series(&input).is_empty());
    assert!(header_rows(&input).is_empty());
}
