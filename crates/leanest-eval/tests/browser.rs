//! The report in a real browser: headless Chromium loads it without console
//! errors, and the screenshot shows the charts drawn.
//!
//! Needs `/usr/bin/chromium` (Debian's `chromium` package; `.ci/run` installs
//! it). Without it the test is skipped locally and fails under CI (`CI` set).

use leanest_eval::report::{render, ReportInput};
use leanest_io::log::Log;
use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_sim::scenario::find;
use std::path::{Path, PathBuf};
use std::process::Command;

fn chromium() -> Option<PathBuf> {
    ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists())
}

fn headless(browser: &Path, profile: &Path) -> Command {
    let mut c = Command::new(browser);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--enable-logging=stderr",
        "--v=0",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

#[test]
fn the_report_loads_in_chromium_without_console_errors_and_draws_its_charts() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must install chromium (see .ci/run)"
        );
        eprintln!("skipped: no chromium on this machine");
        return;
    };
    let dir = std::env::temp_dir().join(format!("leanest-browser-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sc = find("motorcycle-country").unwrap();
    let ride = simulate(sc, &SimConfig::for_scenario(sc), 1, 50.0, &mut |_| {}).unwrap();
    let log = Log::from_columns("motorcycle-country", ride.names, ride.columns).unwrap();
    let html = render(&ReportInput {
        title: "browser test".into(),
        est: Some(&log),
        mu: (1.0, 1.0),
        ..Default::default()
    });
    let page = dir.join("report.html");
    std::fs::write(&page, html).unwrap();
    let url = format!("file://{}", page.display());

    let dom = headless(&browser, &dir.join("profile-dom"))
        .args(["--dump-dom", &url])
        .output()
        .expect("chromium runs");
    assert!(
        dom.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&dom.stderr)
    );
    let stderr = String::from_utf8_lossy(&dom.stderr);
    let console_errors: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains("CONSOLE") && (l.contains("ERROR") || l.contains("Uncaught")))
        .collect();
    assert!(
        console_errors.is_empty(),
        "console errors: {console_errors:#?}"
    );
    let dom = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom.matches("<svg").count() >= 4,
        "the browser DOM holds the four charts"
    );
    assert!(dom.matches("<path").count() >= 10);

    let shot = dir.join("shot.png");
    let out = headless(&browser, &dir.join("profile-shot"))
        .args([
            "--window-size=900,2400",
            &format!("--screenshot={}", shot.display()),
            &url,
        ])
        .output()
        .expect("chromium runs");
    assert!(
        out.status.success() && shot.exists(),
        "no screenshot: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let px = info.color_type.samples();
    let pixels = &buf[..info.buffer_size()];
    // Blue chart ink (the estimate colour family): strongly blue, not grey.
    let blue = pixels
        .chunks(px)
        .filter(|p| p[2] as i32 - p[0] as i32 > 60)
        .count();
    let total = pixels.len() / px;
    assert!(
        blue as f64 > 0.002 * total as f64,
        "only {blue} of {total} pixels carry chart ink"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
