//! A CSV log carries the same metadata as a Parquet one, in a sidecar.

use leanest_io::log::{read_metadata, sidecar_path, Log, Metadata};

#[test]
fn csv_sidecar_and_parquet_footer_hold_the_same_entries() {
    let dir = std::env::temp_dir().join(format!("leanest-sidecar-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut log = Log::new("ride.fit", vec![0.0, 0.1, 0.2]).unwrap();
    log.push_column("roll", vec![0.0, 0.1, f64::NAN]).unwrap();
    log.push_column("my_thing", vec![1.0, 2.0, 3.0]).unwrap();
    let meta = Metadata::new().method("ocp").param("fc_hz", 0.15);
    let (csv, pq) = (dir.join("est.csv"), dir.join("est.parquet"));
    log.write_path_with(&csv, &meta).unwrap();
    log.write_path_with(&pq, &meta).unwrap();
    assert!(sidecar_path(&csv).exists());
    let from_csv = read_metadata(&csv).unwrap().expect("a sidecar");
    let from_pq = read_metadata(&pq).unwrap().expect("a footer");
    assert_eq!(from_csv, from_pq);
    assert_eq!(from_csv.get("leanest.method"), Some("ocp"));
    assert_eq!(from_csv.get("leanest.param.fc_hz"), Some("0.15"));
    assert_eq!(from_csv.get("leanest.source"), Some("ride.fit"));
    assert_eq!(from_csv.get("leanest.unit.roll"), Some("rad"));
    assert_eq!(from_csv.get("leanest.unit.my_thing"), None);
    // The CSV itself is untouched by it: it reads back as it was.
    let back = Log::read_path(&csv, &leanest_io::log::ColumnMapping::identity()).unwrap();
    assert_eq!(back.names(), log.names());
    // No sidecar: no metadata, not an error; a broken one names itself.
    std::fs::remove_file(sidecar_path(&csv)).unwrap();
    assert_eq!(read_metadata(&csv).unwrap(), None);
    std::fs::write(sidecar_path(&csv), "{\"a\": [1]}").unwrap();
    let e = read_metadata(&csv).unwrap_err().to_string();
    assert!(e.contains("est.csv.json"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
