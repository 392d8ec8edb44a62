//! The report in a real browser: headless Chromium loads it without console
//! errors, the screenshot shows the charts drawn, and, driven over the
//! DevTools protocol with real mouse events, a drag zooms every plot, the
//! cursor moves the dot on the map, and a corner's number jumps the plots;
//! a compare report of two estimates draws both, named in its legend.
//!
//! Needs `/usr/bin/chromium` (Debian's `chromium` package; `.ci/run` installs
//! it). Without it the test is skipped locally and fails under CI (`CI` set).

use leanest_eval::report::{choose, render, render_all, AlignMode, Overlay, ReportInput};
use leanest_io::log::Log;
use leanest_sim::config::SimConfig;
use leanest_sim::ride::simulate;
use leanest_sim::scenario::find;
use std::path::{Path, PathBuf};
use std::process::Command;

mod cdp;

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

fn browser_or_skip() -> Option<PathBuf> {
    let b = chromium();
    if b.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must install chromium (see .ci/run)"
        );
        eprintln!("skipped: no chromium on this machine");
    }
    b
}

/// A report of a simulated country ride in a fresh folder; its `file://` URL.
fn country_report(tag: &str) -> (PathBuf, String) {
    let dir = std::env::temp_dir().join(format!("leanest-browser-{tag}-{}", std::process::id()));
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
    (dir, url)
}

#[test]
fn a_drag_zooms_every_plot_the_cursor_moves_on_the_map_and_a_corner_jumps_the_plots() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let (dir, url) = country_report("cdp");
    let mut b = cdp::Browser::launch(&browser, &dir.join("profile-cdp"), &url, (1200, 3000));
    // Wait for the script to have built the charts.
    let ready = (0..100).any(|_| {
        let n = b.eval("window.leanest ? window.leanest.charts().length : 0");
        if n.as_u64().unwrap_or(0) > 0 {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
        false
    });
    assert!(ready, "the charts were not built");
    let scales = |b: &mut cdp::Browser| -> Vec<(f64, f64)> {
        let v = b.eval(
            "JSON.stringify(window.leanest.charts().map(c => [c.scales.x.min, c.scales.x.max]))",
        );
        serde_json::from_str(v.as_str().unwrap()).unwrap()
    };
    // From navigation to the plots drawn: printed, not asserted, as it
    // measures the machine's load as much as the report (2-core, shared).
    let built = b.eval("+document.body.getAttribute('data-built-ms')");
    println!("plots drawn {built} ms after navigation");
    let full = scales(&mut b);
    assert!(
        full.len() >= 3,
        "speed, acceleration and roll plots at least: {full:?}"
    );
    // The roll plot's drawing area, in viewport pixels.
    let rect = |b: &mut cdp::Browser, sel: &str| -> (f64, f64, f64, f64) {
        let v = b.eval(&format!(
            "(() => {{ const e = document.querySelector('{sel}'); e.scrollIntoView({{block: 'center'}}); \
             const r = e.getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; }})()"
        ));
        let a: Vec<f64> = serde_json::from_value(v).unwrap();
        (a[0], a[1], a[2], a[3])
    };
    let (l, t, w, h) = rect(&mut b, "#panel-roll .u-over");
    let y = t + 0.5 * h;
    b.mouse("mouseMoved", l + 0.3 * w, y, false);
    b.mouse("mousePressed", l + 0.3 * w, y, true);
    b.mouse("mouseMoved", l + 0.4 * w, y, true);
    b.mouse("mouseMoved", l + 0.5 * w, y, true);
    b.mouse("mouseReleased", l + 0.5 * w, y, false);
    let zoomed = scales(&mut b);
    let span = |s: &(f64, f64)| s.1 - s.0;
    for (z, f) in zoomed.iter().zip(&full) {
        // A drag over a fifth of the width shows a fifth of the range, on every plot.
        let ratio = span(z) / span(f);
        assert!((ratio - 0.2).abs() < 0.03, "zoomed {z:?} of {f:?}");
        assert!(
            (z.0 - zoomed[0].0).abs() < 1e-6 && (z.1 - zoomed[0].1).abs() < 1e-6,
            "linked: {zoomed:?}"
        );
    }
    // Hover the plot: the map's dot goes to that row's place.
    let dot = |b: &mut cdp::Browser| -> (f64, f64) {
        let v = b.eval("[+document.getElementById('map-cursor').getAttribute('cx'), +document.getElementById('map-cursor').getAttribute('cy')]");
        let a: Vec<f64> = serde_json::from_value(v).unwrap();
        (a[0], a[1])
    };
    let (l, t, w, h) = rect(&mut b, "#panel-roll .u-over");
    b.mouse("mouseMoved", l + 0.25 * w, t + 0.5 * h, false);
    let first = dot(&mut b);
    b.mouse("mouseMoved", l + 0.75 * w, t + 0.5 * h, false);
    let second = dot(&mut b);
    let expect = b.eval("(() => { const c = window.leanest.charts()[0]; const d = JSON.parse(document.getElementById('leanest-data').textContent); return [d.mx[c.cursor.idx], d.my[c.cursor.idx]]; })()");
    let expect: Vec<f64> = serde_json::from_value(expect).unwrap();
    assert!(
        first.0 > 0.0 && first.1 > 0.0,
        "the dot is on the map: {first:?}"
    );
    assert!(
        (first.0 - second.0).hypot(first.1 - second.1) > 1.0,
        "the dot moved with the cursor: {first:?} -> {second:?}"
    );
    assert!(
        (second.0 - expect[0]).abs() < 0.05 && (second.1 - expect[1]).abs() < 0.05,
        "the dot is at the cursor's row: {second:?} vs {expect:?}"
    );
    // Click corner 3's number on the map: every plot shows that corner.
    let (l, t, w, h) = rect(&mut b, ".corner-mark[data-corner=\"3\"]");
    let (cx, cy) = (l + 0.5 * w, t + 0.5 * h);
    b.mouse("mouseMoved", cx, cy, false);
    b.mouse("mousePressed", cx, cy, true);
    b.mouse("mouseReleased", cx, cy, false);
    let corner = b.eval("(() => { const e = document.querySelector(\".corner-mark[data-corner='3']\"); return [+e.dataset.t0, +e.dataset.t1]; })()");
    let corner: Vec<f64> = serde_json::from_value(corner).unwrap();
    let jumped = scales(&mut b);
    for s in &jumped {
        assert!(
            s.0 < corner[0] && s.1 > corner[1] && span(s) < 3.0 * (corner[1] - corner[0]) + 2.0,
            "the plots show corner 3 ({corner:?}): {s:?}"
        );
    }
    let errors = b.errors();
    assert!(errors.is_empty(), "console errors: {errors:#?}");
    drop(b);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_report_loads_in_chromium_without_console_errors_and_draws_its_charts() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let (dir, url) = country_report("dom");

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
        dom.matches("<svg").count() >= 3,
        "the browser DOM holds the map, g-g and histogram"
    );
    assert!(dom.matches("<path").count() >= 10);
    assert!(
        dom.matches("class=\"uplot").count() >= 3,
        "the script built the plots"
    );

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

/// The simulated country ride as an "estimate" whose roll is `gain` times
/// the true roll.
fn scaled_estimate(name: &str, gain: f64) -> Log {
    let sc = find("motorcycle-country").unwrap();
    let ride = simulate(sc, &SimConfig::for_scenario(sc), 1, 50.0, &mut |_| {}).unwrap();
    let (mut names, mut columns) = (ride.names, ride.columns);
    let r = names.iter().position(|n| n == "roll_ref").unwrap();
    columns.push(columns[r].iter().map(|v| gain * v).collect());
    names.push("roll".into());
    Log::from_columns(name, names, columns).unwrap()
}

#[test]
fn a_compare_report_of_two_estimates_draws_both_named_in_its_legend() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("leanest-browser-compare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (scaled_estimate("a", 1.0), scaled_estimate("b", 1.1));
    let html = render(&ReportInput {
        title: "browser test: compare".into(),
        est: Some(&a),
        label: Some("method A".into()),
        compare: vec![Overlay {
            label: "method B".into(),
            log: &b,
            align: choose(&a, &b, AlignMode::Auto).unwrap(),
        }],
        mu: (1.0, 1.0),
        ..Default::default()
    });
    let page = dir.join("compare.html");
    std::fs::write(&page, html).unwrap();
    let url = format!("file://{}", page.display());
    let mut b = cdp::Browser::launch(&browser, &dir.join("profile"), &url, (1200, 3000));
    let ready = (0..100).any(|_| {
        let n = b.eval("window.leanest ? window.leanest.charts().length : 0");
        if n.as_u64().unwrap_or(0) > 0 {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
        false
    });
    assert!(ready, "the charts were not built");
    let legend = b.eval(
        "JSON.stringify([...document.querySelectorAll('#compare-legend .entry')].map(e => e.textContent))",
    );
    let legend: Vec<String> = serde_json::from_str(legend.as_str().unwrap()).unwrap();
    assert_eq!(legend, ["method A", "method B"]);
    // The series of each panel by its id, without the x axis.
    let series = b.eval(
        "JSON.stringify(Object.fromEntries(window.leanest.charts().map(c => \
         [c.root.parentNode.id, c.series.slice(1).map(s => s.label)])))",
    );
    let series: std::collections::BTreeMap<String, Vec<String>> =
        serde_json::from_str(series.as_str().unwrap()).unwrap();
    let both = vec!["method A".to_string(), "method B".to_string()];
    assert_eq!(series["panel-speed"], both, "{series:?}");
    assert_eq!(
        series["panel-roll"][..2],
        both[..],
        "then the reference: {series:?}"
    );
    assert_eq!(series["panel-roll-error"], both, "{series:?}");
    let errors = b.errors();
    assert!(errors.is_empty(), "console errors: {errors:#?}");
    drop(b);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_report_of_a_multi_report_page_has_its_own_linked_plots() {
    let Some(browser) = browser_or_skip() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("leanest-browser-multi-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (scaled_estimate("a", 1.0), scaled_estimate("b", 1.1));
    let part = |log| ReportInput {
        title: "part".into(),
        est: Some(log),
        mu: (1.0, 1.0),
        ..Default::default()
    };
    let page = dir.join("multi.html");
    std::fs::write(&page, render_all("two reports", &[part(&a), part(&b)])).unwrap();
    let url = format!("file://{}", page.display());
    let mut br = cdp::Browser::launch(&browser, &dir.join("profile"), &url, (1200, 3000));
    let ready = (0..100).any(|_| {
        let n = br.eval("window.leanestAll ? window.leanestAll.length : 0");
        if n.as_u64().unwrap_or(0) == 2 {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
        false
    });
    assert!(ready, "not both reports were built");
    let spans = |br: &mut cdp::Browser| -> Vec<Vec<f64>> {
        let v = br.eval(
            "JSON.stringify(window.leanestAll.map(p => p.charts().map(c => c.scales.x.max - c.scales.x.min)))",
        );
        serde_json::from_str(v.as_str().unwrap()).unwrap()
    };
    let full = spans(&mut br);
    assert!(full.iter().all(|p| p.len() >= 3), "{full:?}");
    // A corner row of the second report jumps its plots, not the first's.
    br.eval("document.querySelector('#corners-2 tr.jump').click(), 0");
    let after = spans(&mut br);
    assert_eq!(after[0], full[0], "the first report did not move");
    assert!(
        after[1].iter().zip(&full[1]).all(|(z, f)| z < &(0.5 * f)),
        "the second report's plots show the corner: {after:?} of {full:?}"
    );
    let errors = br.errors();
    assert!(errors.is_empty(), "console errors: {errors:#?}");
    drop(br);
    let _ = std::fs::remove_dir_all(&dir);
}
