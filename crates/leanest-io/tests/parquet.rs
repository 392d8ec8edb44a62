//! Parquet logs: written by `LogWriter`/`Log::write_path` when the path ends
//! in `.parquet`, read back bit-exact by the parquet crate's own reader and
//! by `LogReader`, with units, version, source and parameters in the footer.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use leanest_io::log::{
    ColumnMapping, Log, LogError, LogFormat, LogReader, LogWriter, Metadata, Row,
    PARQUET_ROW_GROUP_ROWS,
};
use parquet::basic::{Repetition, Type as PhysicalType};
use parquet::column::reader::ColumnReader;
use parquet::data_type::{FloatType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::record::RowAccessor;
use parquet::schema::types::Type;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("leanest-parquet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// A log whose values exercise the bits: subnormals, -0.0, huge and tiny
/// magnitudes, a value with no short decimal form, and "no sample" gaps.
fn sample_log() -> Log {
    let t = vec![0.0, 0.01, 0.02, 0.03, 0.04];
    let roll = vec![-0.0, f64::MIN_POSITIVE / 3.0, f64::NAN, 0.1 + 0.2, -1.0e300];
    let speed = vec![f64::NAN, 12.5, 1.0 / 3.0, f64::NAN, 7.0e-310];
    Log::from_columns(
        "ride.csv",
        vec!["t".into(), "roll".into(), "speed".into()],
        vec![t, roll, speed],
    )
    .expect("valid log")
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Every value of column `j` of the file, nulls as NaN, via the parquet
/// crate's own row API (independent of leanest's reader).
fn parquet_column(path: &Path, j: usize) -> Vec<f64> {
    let reader = SerializedFileReader::try_from(path).expect("parquet file");
    reader
        .get_row_iter(None)
        .expect("rows")
        .map(|row| {
            let row = row.expect("row");
            // A null cell is not a double.
            row.get_double(j).unwrap_or(f64::NAN)
        })
        .collect()
}

fn kv(path: &Path) -> Vec<(String, Option<String>)> {
    let reader = SerializedFileReader::try_from(path).expect("parquet file");
    reader
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .map(|v| v.iter().map(|k| (k.key.clone(), k.value.clone())).collect())
        .unwrap_or_default()
}

fn get<'a>(kv: &'a [(String, Option<String>)], key: &str) -> Option<&'a str> {
    kv.iter()
        .find(|(k, _)| k == key)
        .and_then(|(_, v)| v.as_deref())
}

#[test]
fn format_follows_extension() {
    assert_eq!(LogFormat::of_path("a/est.parquet"), LogFormat::Parquet);
    assert_eq!(LogFormat::of_path("EST.PARQUET"), LogFormat::Parquet);
    assert_eq!(LogFormat::of_path("est.csv"), LogFormat::Csv);
    assert_eq!(LogFormat::of_path("parquet"), LogFormat::Csv);
    assert_eq!(LogFormat::of_path("est.parquet.csv"), LogFormat::Csv);
}

#[test]
fn write_path_is_bit_exact_with_nulls_and_metadata() {
    let log = sample_log();
    let path = tmp("exact.parquet");
    let meta = Metadata::new()
        .method("blend")
        .param("fc", 0.2)
        .with("custom", "yes");
    log.write_path_with(&path, &meta).expect("writes");

    let reader = SerializedFileReader::try_from(path.as_path()).expect("parquet");
    let schema = reader.metadata().file_metadata().schema_descr_ptr();
    let names: Vec<_> = schema
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    assert_eq!(names, ["t", "roll", "speed"]);
    for c in schema.columns() {
        assert_eq!(c.physical_type(), PhysicalType::DOUBLE);
    }
    // t can never be missing; the others hold nulls for "no sample".
    assert_eq!(schema.column(0).max_def_level(), 0);
    assert_eq!(schema.column(1).max_def_level(), 1);

    for (j, col) in log.columns().iter().enumerate() {
        assert_eq!(bits(&parquet_column(&path, j)), bits(col), "column {j}");
    }
    // Nulls, not NaN values, where the log has no sample.
    let group = reader.get_row_group(0).expect("group");
    let stats = group.metadata().column(1).statistics().expect("stats");
    assert_eq!(stats.null_count_opt(), Some(1));

    let kv = kv(&path);
    assert_eq!(get(&kv, "leanest.version"), Some(env!("CARGO_PKG_VERSION")));
    assert_eq!(get(&kv, "leanest.unit.t"), Some("s"));
    assert_eq!(get(&kv, "leanest.unit.roll"), Some("rad"));
    assert_eq!(get(&kv, "leanest.unit.speed"), Some("m/s"));
    assert_eq!(get(&kv, "leanest.source"), Some("ride.csv"));
    assert_eq!(get(&kv, "leanest.method"), Some("blend"));
    assert_eq!(get(&kv, "leanest.param.fc"), Some("0.2"));
    assert_eq!(get(&kv, "custom"), Some("yes"));
}

#[test]
fn log_read_path_reads_parquet_back() {
    let log = sample_log();
    let path = tmp("back.parquet");
    log.write_path(&path).expect("writes");
    let back = Log::read_path(&path, &ColumnMapping::identity()).expect("reads");
    assert_eq!(back.names(), log.names());
    for (a, b) in back.columns().iter().zip(log.columns()) {
        assert_eq!(bits(a), bits(b));
    }
}

#[test]
fn streaming_writes_bounded_row_groups() {
    let path = tmp("groups.parquet");
    let n = 2_500u32;
    {
        let mut w = LogWriter::create(&path, &["t", "roll"])
            .expect("create")
            .with_metadata("leanest.method", "test");
        assert_eq!(w.format(), LogFormat::Parquet);
        w.set_row_group_rows(1_000);
        for i in 0..n {
            let t = f64::from(i) * 0.01;
            w.write_row(&[t, (t * 3.0).sin()]).expect("row");
        }
        w.flush().expect("footer");
        // The footer ends the file.
        let e = w.write_row(&[1e6, 0.0]).expect_err("after flush");
        assert!(matches!(e, LogError::Parquet { .. }), "{e}");
    }
    let reader = SerializedFileReader::try_from(path.as_path()).expect("parquet");
    let sizes: Vec<i64> = reader
        .metadata()
        .row_groups()
        .iter()
        .map(|g| g.num_rows())
        .collect();
    assert_eq!(sizes, [1_000, 1_000, 500]);
    assert_eq!(get(&kv(&path), "leanest.method"), Some("test"));

    // LogReader streams across row-group boundaries in order.
    let mut r = LogReader::open(&path, &ColumnMapping::identity()).expect("open");
    let mut row = Row::new();
    let mut i = 0u32;
    while r.next_row(&mut row).expect("row") {
        let t = f64::from(i) * 0.01;
        assert_eq!(row.t().to_bits(), t.to_bits());
        assert_eq!(row.values[1].to_bits(), (t * 3.0).sin().to_bits());
        assert_eq!(row.line, u64::from(i) + 2);
        i += 1;
    }
    assert_eq!(i, n);
}

#[test]
fn default_row_group_size_splits_long_logs() {
    let path = tmp("long.parquet");
    let n = PARQUET_ROW_GROUP_ROWS + 10;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
    let log = Log::from_columns("mem", vec!["t".into()], vec![t]).expect("log");
    log.write_path(&path).expect("writes");
    let reader = SerializedFileReader::try_from(path.as_path()).expect("parquet");
    let sizes: Vec<i64> = reader
        .metadata()
        .row_groups()
        .iter()
        .map(|g| g.num_rows())
        .collect();
    assert_eq!(sizes, [PARQUET_ROW_GROUP_ROWS as i64, 10]);
}

#[test]
fn dropping_without_flush_still_leaves_a_readable_file() {
    let path = tmp("dropped.parquet");
    {
        let mut w = LogWriter::create(&path, &["t", "roll"]).expect("create");
        w.write_row(&[0.0, 1.0]).expect("row");
        w.write_row(&[0.5, f64::NAN]).expect("row");
    }
    let log = Log::read_path(&path, &ColumnMapping::identity()).expect("reads");
    assert_eq!(log.t(), [0.0, 0.5]);
    assert_eq!(log.column("roll").map(|c| c[0]), Some(1.0));
    assert!(log.column("roll").is_some_and(|c| c[1].is_nan()));
}

#[test]
fn writer_keeps_the_csv_rules() {
    let path = tmp("rules.parquet");
    let e = LogWriter::create(&path, &["roll", "t"])
        .err()
        .expect("t must be first");
    assert!(matches!(e, LogError::MissingTime { .. }), "{e}");
    let mut w = LogWriter::create(&path, &["t", "roll"]).expect("create");
    w.write_row(&[1.0, 0.0]).expect("row");
    let e = w.write_row(&[1.0, 0.0]).expect_err("same time");
    assert!(matches!(e, LogError::TimeNotIncreasing { .. }), "{e}");
    let e = w.write_row(&[2.0, f64::INFINITY]).expect_err("inf");
    assert!(matches!(e, LogError::NonFinite { .. }), "{e}");
}

#[test]
fn a_csv_named_parquet_is_a_clear_error() {
    let path = tmp("fake.parquet");
    std::fs::write(&path, "t,roll\n0,1\n").expect("write");
    let e = Log::read_path(&path, &ColumnMapping::identity()).expect_err("not parquet");
    let text = e.to_string();
    assert!(matches!(e, LogError::Parquet { .. }), "{text}");
    assert!(text.contains("fake.parquet"), "{text}");
}

/// A foreign Parquet file (integer milliseconds, float degrees, a text
/// column dropped first) goes through a column mapping like a CSV would.
#[test]
fn foreign_parquet_through_a_mapping() {
    let path = tmp("foreign.parquet");
    let fields = vec![
        Arc::new(
            Type::primitive_type_builder("time_ms", PhysicalType::INT64)
                .with_repetition(Repetition::REQUIRED)
                .build()
                .expect("field"),
        ),
        Arc::new(
            Type::primitive_type_builder("roll_deg", PhysicalType::FLOAT)
                .with_repetition(Repetition::OPTIONAL)
                .build()
                .expect("field"),
        ),
    ];
    let schema = Type::group_type_builder("phone")
        .with_fields(fields)
        .build()
        .expect("schema");
    {
        let f = std::fs::File::create(&path).expect("create");
        let props = Arc::new(WriterProperties::builder().build());
        let mut w = SerializedFileWriter::new(f, Arc::new(schema), props).expect("writer");
        let mut g = w.next_row_group().expect("group");
        let mut c = g.next_column().expect("col").expect("time");
        c.typed::<Int64Type>()
            .write_batch(&[0, 10, 20], None, None)
            .expect("t");
        c.close().expect("close");
        let mut c = g.next_column().expect("col").expect("roll");
        // Rows 1 and 3 hold 90 and -45 degrees, row 2 is null.
        c.typed::<FloatType>()
            .write_batch(&[90.0, -45.0], Some(&[1, 0, 1]), None)
            .expect("roll");
        c.close().expect("close");
        g.close().expect("group");
        w.close().expect("footer");
    }
    let m = ColumnMapping::identity()
        .with_flags(&["t=time_ms:ms", "roll=roll_deg:deg"])
        .expect("mapping");
    let log = Log::read_path(&path, &m).expect("reads");
    assert_eq!(log.names(), ["t", "roll"]);
    assert_eq!(log.t(), [0.0, 0.01, 0.02]);
    let roll = log.column("roll").expect("roll");
    let pi = std::f64::consts::PI;
    // 90 and -45 are exact in f32; the conversion is one multiplication.
    assert!((roll[0] - pi / 2.0).abs() <= 4.0 * f64::EPSILON);
    assert!(roll[1].is_nan());
    assert!((roll[2] + pi / 4.0).abs() <= 4.0 * f64::EPSILON);
    // Keep the reader honest: an INT64 column is read as a column reader of
    // that type, not silently reinterpreted.
    let reader = SerializedFileReader::try_from(path.as_path()).expect("parquet");
    let g = reader.get_row_group(0).expect("group");
    assert!(matches!(
        g.get_column_reader(0).expect("col"),
        ColumnReader::Int64ColumnReader(_)
    ));
}
