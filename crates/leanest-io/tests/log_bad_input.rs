//! Every kind of broken CSV in `tests/data/bad/` gives its own error variant,
//! pointing at the right row, line and column, and naming the file.

use std::path::PathBuf;

use leanest_io::log::{ColumnMapping, Log, LogError};

fn bad(name: &str) -> (String, LogError) {
    let path: PathBuf = [env!("CARGO_MANIFEST_DIR"), "tests", "data", "bad", name]
        .iter()
        .collect();
    let err = Log::read_path(&path, &ColumnMapping::identity())
        .expect_err(&format!("{name} must be rejected"));
    let msg = err.to_string();
    assert!(msg.contains(name), "message does not name the file: {msg}");
    (msg, err)
}

#[test]
fn empty_file_has_no_header() {
    let (_, e) = bad("empty.csv");
    assert!(matches!(e, LogError::Empty { .. }), "{e:?}");
}

#[test]
fn header_without_rows_is_no_samples() {
    let (_, e) = bad("header_only.csv");
    assert!(matches!(e, LogError::NoSamples { .. }), "{e:?}");
}

#[test]
fn missing_time_lists_columns() {
    let (msg, e) = bad("no_t.csv");
    match e {
        LogError::MissingTime { columns, .. } => assert_eq!(columns, ["time", "gyro_x"]),
        other => panic!("{other:?}"),
    }
    assert!(msg.contains("--map t="), "{msg}");
}

#[test]
fn duplicate_column_gives_both_positions() {
    let (_, e) = bad("duplicate.csv");
    match e {
        LogError::DuplicateColumn {
            name,
            first,
            second,
            ..
        } => assert_eq!((name.as_str(), first, second), ("gyro_x", 2, 3)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn blank_header_field() {
    let (_, e) = bad("blank_name.csv");
    assert!(
        matches!(e, LogError::BlankColumnName { position: 1, .. }),
        "{e:?}"
    );
}

#[test]
fn text_in_a_number_cell_shows_the_text() {
    let (msg, e) = bad("text.csv");
    match e {
        LogError::NotANumber {
            row,
            line,
            column,
            text,
            ..
        } => assert_eq!(
            (row, line, column.as_str(), text.as_str()),
            (2, 3, "gyro_x", "abc")
        ),
        other => panic!("{other:?}"),
    }
    assert!(msg.contains("`abc`") && msg.contains("row 2") && msg.contains("line 3"));
}

#[test]
fn nan_written_in_a_cell() {
    let (_, e) = bad("nan.csv");
    match e {
        LogError::NonFinite {
            row, line, column, ..
        } => assert_eq!((row, line, column.as_str()), (3, 4, "gyro_x")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn infinity_written_in_a_cell() {
    let (_, e) = bad("inf.csv");
    match e {
        LogError::NonFinite {
            row,
            line,
            column,
            text,
            ..
        } => assert_eq!(
            (row, line, column.as_str(), text.as_str()),
            (1, 2, "gyro_x", "-inf")
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn empty_time_cell() {
    let (_, e) = bad("empty_t.csv");
    assert!(
        matches!(
            e,
            LogError::EmptyTime {
                row: 2,
                line: 3,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn time_going_backwards_shows_both_times_and_rows() {
    let (msg, e) = bad("time_backwards.csv");
    match e {
        LogError::TimeNotIncreasing {
            row,
            line,
            t,
            prev_row,
            prev_t,
            ..
        } => {
            assert_eq!((row, line, prev_row), (3, 4, 2));
            assert_eq!((t, prev_t), (0.01, 0.02));
        }
        other => panic!("{other:?}"),
    }
    assert!(msg.contains("0.01") && msg.contains("0.02") && msg.contains("row 2"));
}

#[test]
fn repeated_time_is_not_increasing() {
    let (_, e) = bad("time_repeated.csv");
    assert!(
        matches!(
            e,
            LogError::TimeNotIncreasing {
                row: 3,
                prev_row: 2,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn ragged_row() {
    let (_, e) = bad("ragged.csv");
    match e {
        LogError::Ragged {
            row,
            line,
            expected,
            found,
            ..
        } => assert_eq!((row, line, expected, found), (2, 3, 2, 3)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn invalid_utf8_is_a_csv_error_with_its_line() {
    let (_, e) = bad("not_utf8.csv");
    match e {
        LogError::Csv { line, .. } => assert_eq!(line, Some(3)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn missing_file_is_io() {
    let err = Log::read_path("/nonexistent/dir/x.csv", &ColumnMapping::identity())
        .expect_err("no such file");
    assert!(matches!(err, LogError::Io { action: "open", .. }));
    assert!(err.to_string().contains("/nonexistent/dir/x.csv"));
}
