//! `leanest.toml`: flags over the file over defaults, every key checked
//! against the command line's definition, errors naming file, table, key.
//!
//! The rules are tested on a small clap command through the library, and
//! end to end on the `leanest` binary (`eigen --json`, whose speed grid
//! shows which value won).

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command as Process;

use clap::{Arg, ArgAction, ArgMatches, Command};
use leanest_cli::config::{Config, ConfigError, Skipped};

/// A command shaped like leanest's: a global switch, nested subcommands,
/// a typed option with a default, a switch, a repeatable option, a
/// positional, options that conflict with others or require them.
fn cli() -> Command {
    Command::new("tool")
        .arg(Arg::new("config").long("config").global(true))
        .arg(
            Arg::new("quiet")
                .long("quiet")
                .global(true)
                .action(ArgAction::SetTrue),
        )
        .subcommand(
            Command::new("estimate")
                .subcommand(
                    Command::new("imu")
                        .arg(
                            Arg::new("fc")
                                .long("fc")
                                .value_parser(clap::value_parser!(f64))
                                .default_value("0.15"),
                        )
                        .arg(
                            Arg::new("method")
                                .long("method")
                                .value_parser(["speed", "gyro", "blend"])
                                .default_value("speed"),
                        )
                        .arg(Arg::new("map").long("map").action(ArgAction::Append))
                        .arg(Arg::new("mapping").long("mapping"))
                        .arg(Arg::new("lean_lead").long("lean-lead").alias("balance-lag"))
                        .arg(
                            Arg::new("preset")
                                .long("preset")
                                .conflicts_with_all(["map", "mapping"]),
                        )
                        .arg(
                            Arg::new("dry_run")
                                .long("dry-run")
                                .action(ArgAction::SetTrue),
                        )
                        .arg(Arg::new("log").required(true)),
                )
                .subcommand(
                    Command::new("gps")
                        .arg(Arg::new("reference").long("reference"))
                        .arg(
                            Arg::new("max_lag")
                                .long("max-lag")
                                .value_parser(clap::value_parser!(f64))
                                .default_value("2")
                                .requires("reference"),
                        )
                        .arg(Arg::new("tyre").long("tyre").requires("cog"))
                        .arg(Arg::new("cog").long("cog").requires("tyre"))
                        .arg(Arg::new("ride").required(true)),
                ),
        )
        .subcommand(
            Command::new("bench").subcommand(
                Command::new("imu").arg(
                    Arg::new("seeds")
                        .long("seeds")
                        .value_parser(clap::value_parser!(u32))
                        .default_value("3"),
                ),
            ),
        )
}

fn argv(args: &[&str]) -> Vec<OsString> {
    std::iter::once("tool")
        .chain(args.iter().copied())
        .map(OsString::from)
        .collect()
}

/// Parse `args` with `toml` underneath; the leaf subcommand's matches.
fn run(toml: &str, args: &[&str]) -> Result<ArgMatches, ConfigError> {
    let config = Config::parse(toml, "test.toml")?;
    let cmd = cli();
    let argv = argv(args);
    let first = cmd.clone().try_get_matches_from(&argv).expect("valid argv");
    let spliced = config.apply(&cmd, &first, &argv)?;
    let mut m = cmd
        .try_get_matches_from(spliced)
        .expect("spliced argv parses");
    while let Some((_, sub)) = m.subcommand() {
        m = sub.clone();
    }
    Ok(m)
}

fn fc(m: &ArgMatches) -> f64 {
    m.get_one::<f64>("fc").copied().expect("fc")
}

#[test]
fn precedence_flag_over_file_over_default() {
    let file = "[estimate.imu]\nfc = 0.2\nmethod = \"blend\"\n";
    // Default: no file entry, no flag.
    let m = run("", &["estimate", "imu", "ride.csv"]).expect("ok");
    assert_eq!(fc(&m), 0.15);
    // File over default.
    let m = run(file, &["estimate", "imu", "ride.csv"]).expect("ok");
    assert_eq!(fc(&m), 0.2);
    assert_eq!(
        m.get_one::<String>("method").map(String::as_str),
        Some("blend")
    );
    // Flag over file, in either position relative to the positional.
    let flags: [&[&str]; 2] = [
        &["estimate", "imu", "--fc", "0.3", "ride.csv"],
        &["estimate", "imu", "ride.csv", "--fc=0.3"],
    ];
    for args in flags {
        let m = run(file, args).expect("ok");
        assert_eq!(fc(&m), 0.3);
        // The other key still comes from the file.
        assert_eq!(
            m.get_one::<String>("method").map(String::as_str),
            Some("blend")
        );
        assert_eq!(
            m.get_one::<String>("log").map(String::as_str),
            Some("ride.csv")
        );
    }
}

/// An option's old name, kept as a hidden alias, is still a valid key, in
/// either spelling: `balance_lag` sets `--lean-lead`.
#[test]
fn an_alias_of_an_option_is_a_key() {
    for key in ["balance_lag", "balance-lag", "lean_lead"] {
        let file = format!("[estimate.imu]\n{key} = \"0.1\"\n");
        let m = run(&file, &["estimate", "imu", "ride.csv"]).expect("ok");
        assert_eq!(
            m.get_one::<String>("lean_lead").map(String::as_str),
            Some("0.1"),
            "{key}"
        );
    }
}

#[test]
fn only_the_selected_commands_table_applies() {
    let file = "[estimate.imu]\nfc = 0.2\n[bench.imu]\nseeds = 5\n";
    let m = run(file, &["bench", "imu"]).expect("ok");
    assert_eq!(m.get_one::<u32>("seeds"), Some(&5));
    let m = run(file, &["estimate", "imu", "x.csv"]).expect("ok");
    assert_eq!(fc(&m), 0.2);
}

#[test]
fn switches_repeats_negative_numbers_and_globals() {
    let file =
        "quiet = true\n[estimate.imu]\ndry_run = true\nfc = -0.5\nmap = [\"a=b\", \"c=d\"]\n";
    let m = run(file, &["estimate", "imu", "x.csv"]).expect("ok");
    assert!(m.get_flag("dry_run"));
    assert!(m.get_flag("quiet"));
    // A value starting with '-' stays a value.
    assert_eq!(fc(&m), -0.5);
    let maps: Vec<&str> = m
        .get_many::<String>("map")
        .expect("map")
        .map(String::as_str)
        .collect();
    assert_eq!(maps, ["a=b", "c=d"]);
    // `false` leaves a switch at its default.
    let m = run(
        "[estimate.imu]\ndry_run = false\n",
        &["estimate", "imu", "x"],
    )
    .expect("ok");
    assert!(!m.get_flag("dry_run"));
    // A flag on the command line overrides a repeated option wholesale.
    let m = run(file, &["estimate", "imu", "x", "--map", "e=f"]).expect("ok");
    let maps: Vec<&str> = m
        .get_many::<String>("map")
        .expect("map")
        .map(String::as_str)
        .collect();
    assert_eq!(maps, ["e=f"]);
}

#[test]
fn deeper_table_wins_for_a_global() {
    let file = "quiet = false\n[estimate.imu]\nquiet = true\n";
    let m = run(file, &["estimate", "imu", "x"]).expect("ok");
    assert!(m.get_flag("quiet"));
}

#[test]
fn unknown_key_names_file_table_key_and_lists_valid_keys() {
    let e = run("[estimate.imu]\nfcc = 0.2\n", &["estimate", "imu", "x"]).expect_err("typo");
    let text = e.to_string();
    assert!(matches!(e, ConfigError::UnknownKey { .. }), "{text}");
    for part in [
        "test.toml",
        "[estimate.imu]",
        "`fcc`",
        "fc",
        "method",
        "dry-run",
    ] {
        assert!(text.contains(part), "{part:?} missing from: {text}");
    }
    // The meta options and help are not keys.
    assert!(!text.contains("config") && !text.contains("help"), "{text}");
    // A typo in a table of another command is still caught.
    let e = run("[bench.imu]\nseed = 5\n", &["estimate", "imu", "x"]).expect_err("typo");
    assert!(e.to_string().contains("[bench.imu]"), "{e}");
    // An unknown command table lists the commands.
    let e = run("[estimat.imu]\nfc = 1\n", &["estimate", "imu", "x"]).expect_err("typo");
    let text = e.to_string();
    assert!(
        text.contains("top level") && text.contains("[estimate]"),
        "{text}"
    );
    // Positionals are not settable.
    let e = run("[estimate.imu]\nlog = \"x.csv\"\n", &["bench", "imu"]).expect_err("positional");
    assert!(matches!(e, ConfigError::UnknownKey { .. }), "{e}");
}

#[test]
fn wrong_types_and_refused_values_are_reported() {
    let cases = [
        (
            "[estimate.imu]\ndry_run = \"yes\"\n",
            "dry_run",
            "true or false",
        ),
        ("[estimate.imu]\nfc = { a = 1 }\n", "fc", "found table"),
        ("[estimate.imu]\nfc = [0.1, 0.2]\n", "fc", "a single value"),
        ("[estimate]\nimu = 3\n", "imu", "a table"),
    ];
    for (file, key, expect) in cases {
        let e = run(file, &["bench", "imu"]).expect_err(file);
        let text = e.to_string();
        assert!(matches!(e, ConfigError::WrongType { .. }), "{text}");
        assert!(text.contains(key) && text.contains(expect), "{text}");
    }
    let e = run("[estimate.imu]\nfc = \"fast\"\n", &["bench", "imu"]).expect_err("not f64");
    let text = e.to_string();
    assert!(matches!(e, ConfigError::BadValue { .. }), "{text}");
    assert!(
        text.contains("[estimate.imu] fc = \"fast\"") && text.contains("--fc"),
        "{text}"
    );
    let e = run("[estimate.imu]\nmethod = \"magic\"\n", &["bench", "imu"]).expect_err("value");
    assert!(e.to_string().contains("magic"), "{e}");
    let e = run("[bench.imu]\nseeds = -1\n", &["bench", "imu"]).expect_err("u32");
    assert!(matches!(e, ConfigError::BadValue { .. }), "{e}");
    let e = Config::parse("[bench.imu\n", "bad.toml").expect_err("toml");
    assert!(matches!(e, ConfigError::Toml { .. }) && e.to_string().contains("bad.toml"));
}

// ---- end to end on the binary ----

fn tempdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("leanest-config-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// Run `leanest ARGS` in `dir` with HOME and XDG_CONFIG_HOME inside `dir`,
/// so no file of the machine's user is read.
fn leanest(dir: &Path, args: &[&str]) -> std::process::Output {
    Process::new(env!("CARGO_BIN_EXE_leanest"))
        .args(args)
        .current_dir(dir)
        .env("HOME", dir.join("home"))
        .env("XDG_CONFIG_HOME", dir.join("xdg"))
        .output()
        .expect("runs")
}

/// Speeds of `eigen --json`'s rows.
fn speeds(out: &std::process::Output) -> Vec<f64> {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    v["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| r["speed"].as_f64().expect("speed"))
        .collect()
}

#[test]
fn binary_no_file_local_file_xdg_file_and_flags() {
    let dir = tempdir("bin");
    let local = dir.join("leanest.toml");
    let xdg = dir.join("xdg").join("leanest");
    std::fs::create_dir_all(&xdg).expect("xdg dir");
    let _ = std::fs::remove_file(&local);
    let _ = std::fs::remove_file(xdg.join("config.toml"));

    // No file: clap's default grid 0:10:0.5, 21 speeds.
    let none = speeds(&leanest(&dir, &["eigen", "--json"]));
    assert_eq!(none.len(), 21);

    // The XDG file is read when there is no local one.
    std::fs::write(xdg.join("config.toml"), "[eigen]\nspeeds = \"1:2:1\"\n").expect("w");
    assert_eq!(speeds(&leanest(&dir, &["eigen", "--json"])), [1.0, 2.0]);

    // A local file wins over the XDG one; a flag over both.
    std::fs::write(&local, "[eigen]\nspeeds = \"3:5:1\"\njson = true\n").expect("w");
    assert_eq!(speeds(&leanest(&dir, &["eigen"])), [3.0, 4.0, 5.0]);
    let flag = leanest(&dir, &["eigen", "--speeds", "7:7:1"]);
    assert_eq!(speeds(&flag), [7.0]);

    // --config picks another file; --no-config ignores them all.
    let other = dir.join("other.toml");
    std::fs::write(&other, "[eigen]\nspeeds = \"6:6:1\"\n").expect("w");
    let o = leanest(
        &dir,
        &["--config", other.to_str().expect("utf8"), "eigen", "--json"],
    );
    assert_eq!(speeds(&o), [6.0]);
    let o = leanest(&dir, &["eigen", "--no-config", "--json"]);
    assert_eq!(speeds(&o), none);

    // A bad file: exit code 2 and a message naming file, table and key.
    std::fs::write(&local, "[eigen]\nspeedz = \"3:5:1\"\n").expect("w");
    let o = leanest(&dir, &["eigen", "--json"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("leanest.toml") && err.contains("[eigen]") && err.contains("speedz"),
        "{err}"
    );
    assert!(err.contains("speeds"), "valid keys listed: {err}");
    // A missing --config file is an error, not silently ignored.
    let o = leanest(&dir, &["--config", "nope.toml", "eigen"]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- keys clap would refuse beside the command line ----

/// `args` with `toml` underneath through `apply_noting`: the leaf matches
/// and the keys left out.
fn run_noting(toml: &str, args: &[&str]) -> (ArgMatches, Vec<Skipped>) {
    let config = Config::parse(toml, "test.toml").expect("toml");
    let cmd = cli();
    let argv = argv(args);
    let first = cmd.clone().try_get_matches_from(&argv).expect("valid argv");
    let (spliced, skipped) = config
        .apply_noting(&cmd, &first, &argv)
        .expect("valid file");
    let mut m = cmd
        .try_get_matches_from(spliced)
        .unwrap_or_else(|e| panic!("spliced argv parses: {e}"));
    while let Some((_, sub)) = m.subcommand() {
        m = sub.clone();
    }
    (m, skipped)
}

fn text<'a>(m: &'a ArgMatches, id: &str) -> Option<&'a str> {
    m.get_one::<String>(id).map(String::as_str)
}

#[test]
fn a_key_conflicting_with_a_flag_is_skipped_with_a_note() {
    let file = "[estimate.imu]\nmapping = \"cols.toml\"\nfc = 0.2\n";
    // Without --preset the key applies.
    let (m, skipped) = run_noting(file, &["estimate", "imu", "x.csv"]);
    assert_eq!(text(&m, "mapping"), Some("cols.toml"));
    assert!(skipped.is_empty(), "{skipped:?}");
    // With it, the flag wins: the key is left out, the others still apply.
    let (m, skipped) = run_noting(file, &["estimate", "imu", "--preset", "sensorlog", "x.csv"]);
    assert_eq!(text(&m, "preset"), Some("sensorlog"));
    assert_eq!(text(&m, "mapping"), None);
    assert_eq!(fc(&m), 0.2);
    assert_eq!(skipped.len(), 1, "{skipped:?}");
    let s = &skipped[0];
    assert_eq!(
        (s.table.as_str(), s.key.as_str()),
        ("estimate.imu", "mapping")
    );
    let note = s.to_string();
    for part in [
        "test.toml",
        "[estimate.imu] mapping",
        "not applied",
        "--preset",
        "--mapping",
    ] {
        assert!(note.contains(part), "{part:?} missing from: {note}");
    }
    // A conflict with a repeatable option given on the command line too.
    let (m, skipped) = run_noting(
        "[estimate.imu]\npreset = \"phyphox\"\n",
        &["estimate", "imu", "--map", "a=b", "x.csv"],
    );
    assert_eq!(text(&m, "preset"), None);
    assert_eq!(skipped.len(), 1, "{skipped:?}");
}

#[test]
fn keys_that_clash_with_each_other_are_still_an_error() {
    // Both from the file: nothing on the command line to prefer, so the
    // final parse refuses it (the binary then names the file).
    let config = Config::parse(
        "[estimate.imu]\nmapping = \"a.toml\"\npreset = \"sensorlog\"\n",
        "test.toml",
    )
    .expect("toml");
    let argv = argv(&["estimate", "imu", "x.csv"]);
    let first = cli().try_get_matches_from(&argv).expect("argv");
    let (spliced, skipped) = config.apply_noting(&cli(), &first, &argv).expect("file");
    assert!(skipped.is_empty());
    let e = cli().try_get_matches_from(spliced).expect_err("conflict");
    assert_eq!(e.kind(), clap::error::ErrorKind::ArgumentConflict);
}

#[test]
fn a_key_needing_an_option_nobody_gives_is_skipped() {
    let lag = |m: &ArgMatches| m.get_one::<f64>("max_lag").copied().expect("max_lag");
    // `max_lag` requires `reference`: alone in the file, it is left out
    // (it would break every `estimate gps` without --reference).
    let (m, skipped) = run_noting(
        "[estimate.gps]\nmax_lag = 3.0\n",
        &["estimate", "gps", "r.fit"],
    );
    assert_eq!(lag(&m), 2.0);
    assert_eq!(skipped.len(), 1, "{skipped:?}");
    let note = skipped[0].to_string();
    assert!(
        note.contains("max_lag") && note.contains("--reference"),
        "{note}"
    );
    // Given on the command line, or by the file itself: applied.
    let (m, skipped) = run_noting(
        "[estimate.gps]\nmax_lag = 3.0\n",
        &["estimate", "gps", "--reference", "imu", "r.fit"],
    );
    assert_eq!(lag(&m), 3.0);
    assert!(skipped.is_empty(), "{skipped:?}");
    let (m, skipped) = run_noting(
        "[estimate.gps]\nmax_lag = 3.0\nreference = \"imu\"\n",
        &["estimate", "gps", "r.fit"],
    );
    assert_eq!((lag(&m), text(&m, "reference")), (3.0, Some("imu")));
    assert!(skipped.is_empty(), "{skipped:?}");
    // Two keys that need each other come in together; one alone does not.
    let (m, skipped) = run_noting(
        "[estimate.gps]\ntyre = \"0.1\"\ncog = \"0.6\"\n",
        &["estimate", "gps", "r"],
    );
    assert_eq!(
        (text(&m, "tyre"), text(&m, "cog")),
        (Some("0.1"), Some("0.6"))
    );
    assert!(skipped.is_empty(), "{skipped:?}");
    let (m, skipped) = run_noting(
        "[estimate.gps]\ntyre = \"0.1\"\n",
        &["estimate", "gps", "r"],
    );
    assert_eq!(text(&m, "tyre"), None);
    assert_eq!(skipped.len(), 1, "{skipped:?}");
}

#[test]
fn binary_notes_a_skipped_key_on_stderr() {
    let dir = tempdir("conflict");
    std::fs::write(
        dir.join("leanest.toml"),
        "[estimate.imu]\nmapping = \"cols.toml\"\n",
    )
    .expect("w");
    let args = [
        "estimate",
        "imu",
        "--preset",
        "sensorlog",
        "missing.csv",
        "-o",
        "out.csv",
    ];
    let o = leanest(&dir, &args);
    let err = String::from_utf8_lossy(&o.stderr);
    // The run goes on (and fails on the missing file: code 1, not clap's 2).
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("note:")
            && err.contains("[estimate.imu] mapping")
            && err.contains("not applied"),
        "{err}"
    );
    assert!(err.contains("missing.csv"), "{err}");
    // --quiet keeps the note back, not the error.
    let mut quiet = vec!["--quiet"];
    quiet.extend(args);
    let o = leanest(&dir, &quiet);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(!err.contains("note:"), "{err}");
    // So does `quiet = true` in the file itself.
    std::fs::write(
        dir.join("leanest.toml"),
        "quiet = true\n[estimate.imu]\nmapping = \"cols.toml\"\n",
    )
    .expect("w");
    let o = leanest(&dir, &args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        !err.contains("note:") && err.contains("missing.csv"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
