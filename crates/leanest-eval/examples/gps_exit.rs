//! Hairpin exits among the GPS-only worst peaks (issue 20): where the
//! steady and OCP rolls still lean after the rider is upright, split the
//! steady error into the part a perfect fit read at the same lead would
//! leave (`e_lead`: the lead against the fix latency and the rider's own
//! lead) and the fit's (`e_fit`: the fitted curvature at the read station
//! against the truth's there), the fit's further split by the fixes' own
//! three-point curvature at that station (`e_fix`: what the fixes carry,
//! receiver smoothing and noise; `e_spread` = `e_fit - e_fix`: the fit's
//! smoothing past the fixes).
//!
//! ```text
//! cargo run --release -p leanest-eval --example gps_exit -- \
//!     [--draws 20] [--worst 3] [--context 3] [--print 12]
//! ```
//!
//! Only tune seeds are ridden; the truth (latency, rider lead, curvature)
//! is read here only to score and classify.

use leanest_core::series::interp_clamped;
use leanest_eval::bench::split::gps::{fixes_of, one_hz, tune_draws, vehicle_preset, RATE_HZ};
use leanest_pipeline::gps::{estimate, GpsMethod, GpsOptions};
use leanest_sim::population::Draw;
use leanest_track::ocp::pipeline::SOURCE_STANDING;
use leanest_track::vehicle::preset;

type Res<T> = Result<T, Box<dyn std::error::Error + Send + Sync>>;

const G: f64 = 9.80665;

/// One draw's scores: family, RMSE and peak |error| of OCP and steady, rad.
struct Score {
    family: &'static str,
    rmse: [f64; 2],
    peak: [f64; 2],
}

/// One peak event: its class, the errors' split and the printed lines.
struct Event {
    draw: String,
    class: &'static str,
    err_steady: f64,
    err_ocp: f64,
    e_lead: f64,
    e_fix: f64,
    e_spread: f64,
    lines: Vec<String>,
}

/// The Menger curvature of three points (signed, left positive). The
/// library has its own (`clothoid::interpolate::three_point`), private.
fn three_point(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    let d = |p: [f64; 2], q: [f64; 2]| (q[0] - p[0]).hypot(q[1] - p[1]);
    let den = d(a, b) * d(b, c) * d(a, c);
    if den > 1e-9 {
        2.0 * cross / den
    } else {
        0.0
    }
}

fn run(d: &Draw, worst: usize, context: usize) -> Res<(Score, Vec<Event>)> {
    let ride = d.simulate(RATE_HZ, &mut |_| ())?;
    let col = |n: &str| ride.column(n).ok_or_else(|| format!("no column {n}"));
    let (t, roll, kref, vref) = (
        col("t")?,
        col("roll_ref")?,
        col("curvature_ref")?,
        col("speed_ref")?,
    );
    let fixes = fixes_of(&ride, d.family)?;
    let params = preset(vehicle_preset(d.machine.class)).ok_or("no preset")?;
    // Experiments: fit settings from the environment (diagnostic only).
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    let mut base = GpsOptions::default();
    if let leanest_track::clothoid::FitMethod::Smooth(c) = &mut base.fit {
        if let Some(h) = env("GPSEXIT_KNOT") {
            c.knot_spacing = h;
        }
        if let Some(x) = env("GPSEXIT_EDGE") {
            c.edge_threshold = x;
        }
        if let Some(x) = env("GPSEXIT_LAMBDA") {
            c.lambda = x;
        }
    }
    if let Some(h) = env("GPSEXIT_CKNOT") {
        base.course_fit.knot_spacing = h;
    }
    let opts = |method| GpsOptions {
        method,
        params,
        ..base
    };
    let o = estimate(&fixes, &opts(GpsMethod::Ocp))?;
    let s = estimate(&fixes, &opts(GpsMethod::Steady))?;
    // The lead the pipeline read with: the preset's plus the receiver's.
    // Parsed from the warning's wording: a note on stderr when it changes.
    let lead = s
        .warnings
        .iter()
        .find_map(|w| {
            let i = w.find(" s in all")?;
            w[..i].rsplit(' ').next()?.parse::<f64>().ok()
        })
        .unwrap_or_else(|| {
            eprintln!(
                "note: {} {}: no \" s in all\" lead in the warnings, reading with the preset's {} s",
                d.family, d.seed, params.lean_lead
            );
            params.lean_lead
        });
    let lat = d.config.sensors.gnss.latency;
    let rider_lead = d.config.rider.lean_lead;
    let alpha = d.config.sensors.gnss.smoothing_alpha;
    let doppler = d.config.sensors.gnss.doppler;
    let t0 = fixes.time_origin;
    let n = o.t.len();
    if n == 0 || o.lat.len() < n || o.lon.len() < n {
        return Err(format!("{} {}: empty estimate", d.family, d.seed).into());
    }
    let truth: Vec<f64> =
        o.t.iter()
            .map(|x| interp_clamped(t, roll, x + t0))
            .collect();
    // Local metres of the fixes for the three-point curvature.
    let (la0, lo0) = (o.lat[0].to_radians(), o.lon[0].to_radians());
    let xy: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let (la, lo) = (o.lat[i].to_radians(), o.lon[i].to_radians());
            [6.371e6 * (lo - lo0) * la0.cos(), 6.371e6 * (la - la0)]
        })
        .collect();
    let k3: Vec<f64> = (0..n)
        .map(|i| {
            if i == 0 || i + 1 >= n {
                0.0
            } else {
                three_point(xy[i - 1], xy[i], xy[i + 1])
            }
        })
        .collect();
    // The fit's sign convention against the truth's (curvature_ref).
    let sign = {
        let dot: f64 = (0..n)
            .map(|i| o.curvature[i] * interp_clamped(t, kref, o.t[i] + t0 - lat))
            .sum();
        if dot < 0.0 {
            -1.0
        } else {
            1.0
        }
    };
    let lean = |v: f64, k: f64| (v * v * k / G).atan();
    let fit_read = |i: usize| interp_clamped(&o.s, &o.curvature, o.s[i] + s.speed[i] * lead);
    // The truth where the read lands: the fix describes t - latency.
    let true_read = |i: usize| {
        let x = o.t[i] + t0 - lat + lead;
        (interp_clamped(t, vref, x), interp_clamped(t, kref, x))
    };
    // The three-point curvature in the fit's sign.
    let k3_sign = if (0..n).map(|i| k3[i] * o.curvature[i]).sum::<f64>() < 0.0 {
        -1.0
    } else {
        1.0
    };
    let k3: Vec<f64> = k3.iter().map(|x| x * k3_sign).collect();
    let k3_read = |i: usize| interp_clamped(&o.s, &k3, o.s[i] + s.speed[i] * lead);
    let e_s: Vec<f64> = (0..n).map(|i| s.roll[i] - truth[i]).collect();
    let e_o: Vec<f64> = (0..n).map(|i| o.roll[i] - truth[i]).collect();
    // The draw's worst fixes by the larger of both errors, `worst` of them
    // at least 10 fixes apart.
    let mut order: Vec<usize> = (0..n).filter(|&i| o.source[i] != SOURCE_STANDING).collect();
    order.sort_by(|&a, &b| {
        e_s[b]
            .abs()
            .max(e_o[b].abs())
            .total_cmp(&e_s[a].abs().max(e_o[a].abs()))
    });
    let mut picked: Vec<usize> = Vec::new();
    for i in order {
        if picked.len() >= worst {
            break;
        }
        if picked.iter().all(|&p| p.abs_diff(i) >= 10) {
            picked.push(i);
        }
    }
    let draw = format!(
        "{} {} {} {} lat {:.2} rider {:.2} alpha {:.2} lead {:.2}",
        d.family,
        d.seed,
        d.gnss.name(),
        if doppler { "doppler" } else { "positions" },
        lat,
        rider_lead,
        alpha,
        lead
    );
    let mut out = Vec::new();
    for i in picked {
        let (vr, kr) = true_read(i);
        let phi_read = lean(vr, sign * kr);
        let phi_k3 = lean(s.speed[i], k3_read(i));
        let e_lead = phi_read - truth[i];
        let e_fit = s.roll[i] - phi_read;
        let e_fix = phi_k3 - phi_read;
        let lo = i.saturating_sub(3);
        let hi = (i + 3).min(n - 1);
        let flips = truth[lo] * truth[hi] < 0.0 && truth[lo].abs().min(truth[hi].abs()) > 0.05;
        // Exit: the truth upright(er) than 2 fixes before and the
        // estimate still leaning the turn's way.
        let before = truth[i.saturating_sub(2)];
        let err = if e_s[i].abs() > e_o[i].abs() {
            e_s[i]
        } else {
            e_o[i]
        };
        let exit = truth[i].abs() + 0.09 < before.abs() && err * before > 0.0;
        let class = if flips {
            "s-bend"
        } else if exit && s.speed[i] < 4.0 {
            "exit-slow"
        } else if exit {
            "exit"
        } else {
            "other"
        };
        let mut lines = vec![format!(
            "  {:>6} {:>5} {:>6} {:>6} {:>6} {:>6} {:>8} {:>8} {:>8} {:>8} {:>8}",
            "t", "v", "truth", "stdy", "ocp", "rdtru", "k_fit", "k_fitrd", "k3", "k3rd", "k_trurd"
        )];
        for j in i.saturating_sub(context)..=(i + context).min(n - 1) {
            let (vj, kj) = true_read(j);
            lines.push(format!(
                "  {:>6.1} {:>5.2} {:>6.1} {:>6.1} {:>6.1} {:>6.1} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>8.4}{}",
                o.t[j],
                s.speed[j],
                truth[j].to_degrees(),
                s.roll[j].to_degrees(),
                o.roll[j].to_degrees(),
                lean(vj, sign * kj).to_degrees(),
                o.curvature[j],
                fit_read(j),
                k3[j],
                k3_read(j),
                sign * kj,
                if j == i { " <" } else { "" }
            ));
        }
        out.push(Event {
            draw: draw.clone(),
            class,
            err_steady: e_s[i],
            err_ocp: e_o[i],
            e_lead,
            e_fix,
            e_spread: e_fit - e_fix,
            lines,
        });
    }
    let rmse = |e: &[f64]| (e.iter().map(|x| x * x).sum::<f64>() / e.len().max(1) as f64).sqrt();
    let peak = |e: &[f64]| e.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let score = Score {
        family: d.family,
        rmse: [rmse(&e_o), rmse(&e_s)],
        peak: [peak(&e_o), peak(&e_s)],
    };
    Ok((score, out))
}

fn main() -> Res<()> {
    let (mut draws, mut worst, mut context, mut print) = (20, 3, 3, 12);
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut val = || it.next().ok_or_else(|| format!("{k} needs a value"));
        match k.as_str() {
            "--draws" => draws = val()?.parse()?,
            "--worst" => worst = val()?.parse()?,
            "--context" => context = val()?.parse()?,
            "--print" => print = val()?.parse()?,
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let jobs = tune_draws(
        &["bicycle-descent", "bicycle-criterium", "bicycle-mountain"],
        draws,
        one_hz,
    )?;
    let threads = std::env::var("GPSEXIT_THREADS")
        .ok()
        .and_then(|x| x.parse().ok())
        .unwrap_or(2usize)
        .max(1);
    let mut events: Vec<Event> = Vec::new();
    let mut scores: Vec<Score> = Vec::new();
    for chunk in jobs.chunks(threads) {
        let got: Vec<Res<(Score, Vec<Event>)>> = std::thread::scope(|sc| {
            let hs: Vec<_> = chunk
                .iter()
                .map(|d| sc.spawn(move || run(d, worst, context)))
                .collect();
            hs.into_iter()
                .map(|h| h.join().unwrap_or_else(|_| Err("panic".into())))
                .collect()
        });
        for g in got {
            match g {
                Ok((sc, e)) => {
                    scores.push(sc);
                    events.extend(e);
                }
                Err(e) => eprintln!("draw failed: {e}"),
            }
        }
    }
    events.sort_by(|a, b| {
        (b.err_steady.abs().max(b.err_ocp.abs()))
            .total_cmp(&a.err_steady.abs().max(a.err_ocp.abs()))
    });
    let deg = f64::to_degrees;
    println!("class | draw | err steady / ocp | e_lead e_fix e_spread (steady = sum), deg");
    for e in &events {
        println!(
            "{:<9} {:<80} {:>6.1} {:>6.1} | {:>6.1} {:>6.1} {:>6.1}",
            e.class,
            e.draw,
            deg(e.err_steady),
            deg(e.err_ocp),
            deg(e.e_lead),
            deg(e.e_fix),
            deg(e.e_spread)
        );
    }
    for class in ["exit", "exit-slow", "s-bend", "other"] {
        for rx in ["positions", "doppler"] {
            let v: Vec<&Event> = events
                .iter()
                .filter(|e| e.class == class && e.draw.contains(rx))
                .collect();
            if v.is_empty() {
                continue;
            }
            // Mean of each part signed by the event's steady error, so a
            // part that adds to the error counts positive.
            let m = |f: fn(&Event) -> f64| {
                deg(v.iter().map(|e| f(e) * e.err_steady.signum()).sum::<f64>() / v.len() as f64)
            };
            println!(
                "CAUSE {class:<9} {rx:<9} n {:>3}: |steady| {:>5.1} |ocp| {:>5.1}; lead {:>5.1} fix {:>5.1} spread {:>5.1} (deg, signed to the steady error)",
                v.len(),
                m(|e| e.err_steady),
                deg(v.iter().map(|e| e.err_ocp.abs()).sum::<f64>() / v.len() as f64),
                m(|e| e.e_lead),
                m(|e| e.e_fix),
                m(|e| e.e_spread)
            );
        }
    }
    for fam in ["bicycle-descent", "bicycle-criterium", "bicycle-mountain"] {
        let q = |f: &dyn Fn(&Score) -> f64| {
            let mut v: Vec<f64> = scores.iter().filter(|x| x.family == fam).map(f).collect();
            v.sort_by(f64::total_cmp);
            let at = |p: f64| {
                v.get(((p * v.len() as f64).ceil() as usize).clamp(1, v.len().max(1)) - 1)
                    .copied()
                    .map_or(f64::NAN, f64::to_degrees)
            };
            (at(0.5), at(0.95))
        };
        let (ro, rs) = (q(&|x| x.rmse[0]), q(&|x| x.rmse[1]));
        let (po, ps) = (q(&|x| x.peak[0]), q(&|x| x.peak[1]));
        println!(
            "SUMMARY {fam}: rmse ocp {:.2}/{:.2} steady {:.2}/{:.2}; peak ocp {:.1}/{:.1} steady {:.1}/{:.1} (median/p95, 1 Hz tune)",
            ro.0, ro.1, rs.0, rs.1, po.0, po.1, ps.0, ps.1
        );
    }
    for e in events.iter().take(print) {
        println!(
            "\n{} {}: steady {:.1} ocp {:.1}",
            e.class,
            e.draw,
            deg(e.err_steady),
            deg(e.err_ocp)
        );
        for l in &e.lines {
            println!("{l}");
        }
    }
    Ok(())
}
