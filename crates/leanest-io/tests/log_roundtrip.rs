//! Canonical log I/O: write -> read is bit-exact, NaN is an empty cell, the
//! streaming reader and writer agree with the in-memory log, and no input
//! bytes make the reader panic.

use leanest_io::log::{format_value, ColumnMapping, Log, LogError, LogReader, LogWriter, Row};
use proptest::prelude::*;

fn read_str(text: &str) -> Result<Log, LogError> {
    Log::from_reader(text.as_bytes(), "mem.csv", &ColumnMapping::identity())
}

fn write_string(log: &Log) -> String {
    let mut out = Vec::new();
    log.write_to(&mut out).expect("writes");
    String::from_utf8(out).expect("utf8")
}

#[test]
fn empty_cells_are_missing_samples_and_extra_columns_survive() {
    let log =
        read_str("t,gyro_x,lat,roll_hf\n0,0.5,,1\n0.01,0.25,45.5,\n0.03,,,2\n").expect("valid");
    assert_eq!(log.names(), ["t", "gyro_x", "lat", "roll_hf"]);
    assert_eq!(log.t(), [0.0, 0.01, 0.03]);
    let lat = log.column("lat").expect("lat");
    assert!(lat[0].is_nan() && lat[2].is_nan());
    assert_eq!(lat[1], 45.5);
    assert!(log.has("roll_hf") && !log.has("roll"));
    assert_eq!(log.len(), 3);
    assert!((log.duration() - 0.03).abs() < 1e-15);
    // Whitespace around cells and header names is not part of the value.
    let spaced = read_str(" t , gyro_x \n 0 , 1.5 \n").expect("valid");
    assert_eq!(spaced.column("gyro_x"), Some(&[1.5][..]));
}

#[test]
fn write_then_read_is_bit_exact_for_awkward_values() {
    let t = vec![-1e-300, 0.0, 1e-7, 0.1, 1.0 / 3.0, 1e15, 1e17, f64::MAX];
    let x = vec![
        -0.0,
        f64::NAN,
        f64::MIN_POSITIVE,
        5e-324,
        -2.5e-5,
        std::f64::consts::PI,
        f64::NAN,
        -f64::MAX,
    ];
    let mut log = Log::new("mem", t).expect("increasing");
    log.push_column("roll", x).expect("same length");
    let text = write_string(&log);
    let back = read_str(&text).expect("reads back");
    for (a, b) in log.columns().iter().zip(back.columns()) {
        for (u, v) in a.iter().zip(b) {
            assert_eq!(u.to_bits(), v.to_bits(), "{u} vs {v} in\n{text}");
        }
    }
    // NaN was written as an empty cell, not as text.
    assert!(!text.contains("NaN"), "{text}");
}

#[test]
fn streaming_reader_reuses_the_row_and_knows_positions() {
    let text = "t,a,b\r\n0,1,2\r\n\r\n1,3,\r\n";
    let mut r = LogReader::new(text.as_bytes(), "mem", &ColumnMapping::identity()).expect("hdr");
    assert_eq!(r.index_of("b"), Some(2));
    assert_eq!(r.index_of("c"), None);
    let mut row = Row::new();
    assert!(r.next_row(&mut row).expect("row 1"));
    assert_eq!((row.row, row.line, row.t(), row.get(2)), (1, 2, 0.0, 2.0));
    assert!(r.next_row(&mut row).expect("row 2"));
    // The blank line 3 is skipped; line numbers stay the file's.
    assert_eq!((row.row, row.line, row.get(1)), (2, 4, 3.0));
    assert!(row.get(2).is_nan());
    assert!(!r.next_row(&mut row).expect("end"));
}

#[test]
fn streaming_writer_matches_log_writer_and_refuses_bad_rows() {
    let mut out = Vec::new();
    {
        let mut w = LogWriter::new(&mut out, &["t", "roll"]).expect("header");
        w.write_row(&[0.0, 0.5]).expect("row");
        w.write_row(&[0.5, f64::NAN]).expect("row");
        assert!(matches!(
            w.write_row(&[0.5, 1.0]),
            Err(LogError::TimeNotIncreasing { row: 3, .. })
        ));
        assert!(matches!(
            w.write_row(&[1.0, f64::INFINITY]),
            Err(LogError::NonFinite { .. })
        ));
        assert!(matches!(
            w.write_row(&[1.0]),
            Err(LogError::LengthMismatch { .. })
        ));
        w.flush().expect("flush");
    }
    assert_eq!(
        String::from_utf8(out).expect("utf8"),
        "t,roll\n0,0.5\n0.5,\n"
    );
    assert!(matches!(
        LogWriter::new(Vec::new(), &["roll", "t"]),
        Err(LogError::MissingTime { .. })
    ));
}

#[test]
fn push_column_checks_length_name_and_values() {
    let mut log = Log::new("mem", vec![0.0, 1.0]).expect("valid");
    assert!(matches!(
        log.push_column("a", vec![1.0]),
        Err(LogError::LengthMismatch {
            expected: 2,
            found: 1,
            ..
        })
    ));
    log.push_column("a", vec![1.0, f64::NAN])
        .expect("NaN is no sample");
    assert!(matches!(
        log.push_column("a", vec![1.0, 2.0]),
        Err(LogError::DuplicateColumn { .. })
    ));
    assert!(matches!(
        log.push_column("b", vec![1.0, f64::NEG_INFINITY]),
        Err(LogError::NonFinite { row: 2, .. })
    ));
    assert!(matches!(
        Log::new("mem", vec![0.0, 0.0]),
        Err(LogError::TimeNotIncreasing { row: 2, .. })
    ));
    assert!(Log::from_columns("mem", vec!["t".into(), "a".into()], vec![vec![0.0]]).is_err());
}

#[test]
fn summary_counts_rates_and_ranges() {
    // gyro at 10 Hz over 1 s (11 samples), a fix at t = 0, 0.5, 1 (2 Hz).
    let mut text = String::from("t,gyro_x,lat\n");
    for i in 0..=10 {
        let lat = if i % 5 == 0 {
            format!("{}", 45 + i)
        } else {
            String::new()
        };
        text.push_str(&format!("{},{},{}\n", i as f64 / 10.0, i as f64 - 3.0, lat));
    }
    let s = read_str(&text).expect("valid").summary();
    assert_eq!(s.rows, 11);
    let g = &s.columns[1];
    assert_eq!((g.samples, g.min, g.max), (11, Some(-3.0), Some(7.0)));
    assert!((g.mean_rate.expect("rate") - 10.0).abs() < 1e-9);
    let lat = &s.columns[2];
    assert_eq!(lat.samples, 3);
    assert!((lat.mean_rate.expect("rate") - 2.0).abs() < 1e-9);
    assert_eq!(g.unit, "rad/s");
    let shown = s.to_string();
    assert!(
        shown.contains("gyro_x") && shown.contains("11 rows"),
        "{shown}"
    );
}

proptest! {
    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = Log::from_reader(&bytes[..], "fuzz", &ColumnMapping::identity());
    }

    #[test]
    fn arbitrary_csv_like_text_never_panics(text in "[t0-9a-z,.\\-eE \n\"]{0,300}") {
        let _ = read_str(&text);
        let m = ColumnMapping::identity().with_flags(&["t=a:ms", "gyro_x=b:deg/s:-1:2"]).expect("valid");
        let _ = Log::from_reader(text.as_bytes(), "fuzz", &m);
    }

    #[test]
    fn any_finite_value_round_trips_bit_exact(bits in any::<u64>()) {
        let v = f64::from_bits(bits);
        prop_assume!(v.is_finite());
        let mut s = String::new();
        format_value(&mut s, v);
        let back: f64 = s.parse().expect("parses");
        prop_assert_eq!(back.to_bits(), v.to_bits());
        let log = Log::from_columns("p", vec!["t".into(), "x".into()], vec![vec![0.0], vec![v]])
            .expect("valid");
        let again = read_str(&write_string(&log)).expect("reads back");
        prop_assert_eq!(again.columns()[1][0].to_bits(), bits);
    }
}
