//! The floor of the GPS-only roll on 1 Hz bicycle draws (issue 20): what
//! the steady balance and the OCP score on the TRUE path and speed, and
//! what each of the truth's own terms costs them.
//!
//! ```text
//! cargo run --release -p leanest-eval --example gps_floor -- \
//!     [--draws 20] [--families bicycle-descent,..] [--per-draw] [--lead-scan]
//! ```
//!
//! `--lead-scan` prints only `bal.5` read at each of a few fixed leads
//! (one lead for the whole population, as a preset would give).
//!
//! Only tune seeds are ridden. The truth is read here as an oracle, never
//! by an estimator the bench scores. Each fix (a log row with a position)
//! is stamped `t_i`; it describes the instant `t_i - latency`, where the
//! true distance `s_i`, speed `v_i`, curvature `k_i` and slope are read.
//! Both methods see only those 1 Hz samples, linear in distance between
//! them (the OCP through `ocp::Track::sample`, as `gps_decompose`'s `T`):
//!
//! - steady: `phi_m(s) = atan(v(s)^2 k(s) / g)`;
//! - OCP: the tracker's roll solved on that track.
//!
//! Either is read at fix `i` as the pipeline reads it,
//! `machine_lean(rider_lean(d -> phi_m(s_i + v_i d), lead, smoothing))`,
//! and scored (RMSE, deg) against the truth at `t_i`. Columns, per method:
//!
//! - `a`: the preset's lead and smoothing (steady: the plain balance at
//!   the preset's `lean_smoothing`, 0 for bicycles, where the pipeline's
//!   steady takes the pendulum kernel instead; the OCP: none, as the
//!   pipeline);
//! - `b`: the rider's drawn lead plus the receiver's latency, and the
//!   rider's drawn smoothing, told;
//! - from `b`, one truth term swapped out at a time: `cog`: scored against
//!   `roll_cog_ref` (the rider's body lean share out); `tyre`: the drawn
//!   tyre's crown radius and CoG height told to `machine_lean` (the
//!   simulator's tyre correction cannot be taken out of the truth without
//!   changing its speed plan, which bounds the lean by it); `sway`: the
//!   draw re-ridden without pedalling sway; `smooth`: re-ridden with no
//!   rider smoothing and read with none;
//! - `all`: all four at once: what is left is the 1 Hz sampling of the
//!   path and the 3D balance terms (bank, slope, vertical acceleration)
//!   the steady balance leaves out, plus, for the OCP, its own dynamics.
//!
//! The OCP's anatomy and the reconstruction between fixes:
//!
//! - `ocp:v`: the balance of the tracker's own speed on the true curvature,
//!   `ocp:ay`: of its own lateral acceleration, each read as `b`
//!   (steady:b -> ocp:v -> ocp:ay -> ocp:b separates its speed, its path
//!   and its roll dynamics);
//! - `ocp:b-vc`, `ocp:a-vc`: the tracker's roll taken back to the measured
//!   speed, `tan(phi) (v / v_ocp)^2` (at one path the balance's tangent
//!   goes with the speed squared), read as `b` and `a`;
//! - `st:cont`: steady on the continuous true path (every log row), as `b`;
//! - `st:b-cu`, `st:a-cu`, `ocp:b-cu`, `ocp:a-cu`: both methods with the
//!   fixes' samples cubic between them ([`interp`]) instead of linear.
//!
//! And floors no estimator from 1 Hz fixes can beat, each against
//! `roll_ref` at the stamps:
//!
//! - `lp.5`, `lp.25`: `roll_ref` through an ideal zero-phase low-pass at
//!   0.5 Hz (a 1 Hz sampler's Nyquist frequency) and at 0.25 Hz
//!   (Blackman-windowed sinc, 12 s long): the lean's own content above
//!   what a 1 Hz path can carry;
//! - `bal`: the re-ridden truth with all four terms out (the led balance of
//!   the continuous true path, tyre included) against `roll_ref`: what
//!   the rider's smoothing, sway and body lean cost a method that knew the
//!   path exactly and at every instant;
//! - `bal.5`: `bal` low-passed at 0.5 Hz first: that, from a path known
//!   only to a 1 Hz sampler's bandwidth;
//! - `bal.5a`: `bal.5` led by the preset's lead instead of the rider's
//!   lead plus the latency: that, with the lead not told.
//!
//! Per group (family x receiver x Doppler) the median and p95 (nearest
//! rank) of each column, then each term's cost (`b` minus the swapped
//! column's) at the median and the p95.

// The module is shared with gps_decompose and gps_population; this
// example uses only its scoring half and the mesh.
#[path = "gps_common/floor.rs"]
mod floor;
#[allow(dead_code)]
mod gps_common;

use floor::{bare, col, fix_stamps, lead_scan, lowpass_rmse, reride, SCAN_LEADS};
use gps_common::{class, group_names, groups, mesh_for, monotone, par_map, rmse_deg, stat, Res};
use leanest_core::series::interp_clamped;
use leanest_core::G;
use leanest_eval::bench::split::gps::{one_hz, tune_draws, vehicle_preset, RATE_HZ};
use leanest_sim::population::Draw;
use leanest_sim::ride::SimulatedRide;
use leanest_track::ocp::window::solve_windowed;
use leanest_track::ocp::{rider_lean, Params, Track};
use leanest_track::vehicle::preset;

/// Per-method columns.
const METHOD_COLS: [&str; 7] = ["a", "b", "cog", "tyre", "sway", "smooth", "all"];
/// The OCP's anatomy, read as `b`: the balance of its own speed on the
/// true curvature, and of its own lateral acceleration (steady:b ->
/// ocp:v -> ocp:ay -> ocp:b separates its speed, its path and its roll
/// dynamics).
/// Then the tracker's roll taken back to the measured speed
/// (`tan(phi) (v / v_ocp)^2`) read as `b` and as `a`, and steady on the
/// continuous true path (every log row) read as `b`; then steady and the
/// OCP with the fixes' samples cubic between them (`interp`), each read
/// as `b` and as `a` (`a` without steady's preset smoothing).
const ANATOMY_COLS: [&str; 9] = [
    "ocp:v", "ocp:ay", "ocp:b-vc", "ocp:a-vc", "st:cont", "st:b-cu", "st:a-cu", "ocp:b-cu",
    "ocp:a-cu",
];
/// Estimator-free floors.
const FLOOR_COLS: [&str; 5] = ["lp.5", "lp.25", "bal", "bal.5", "bal.5a"];

/// One draw's columns: steady's, the OCP's, then the floors.
struct Row {
    draw: Draw,
    cols: Vec<f64>,
}

/// A method's lean along distance, `phi_m(s)`, rad.
trait Model: Sync {
    fn at(&self, s: f64) -> f64;
}

/// `y(x)` between samples: linear, or a cubic Hermite with the slopes of
/// the neighbours' chord (Catmull-Rom on an uneven grid; exact for a
/// quadratic on an even one, so its error falls as h^3 against linear's
/// h^2), clamped at the ends.
fn interp(x: &[f64], y: &[f64], at: f64, cubic: bool) -> f64 {
    let n = x.len();
    if !cubic || n < 3 || at <= x[0] || at >= x[n - 1] {
        return interp_clamped(x, y, at);
    }
    let i = x.partition_point(|&v| v <= at).clamp(1, n - 1) - 1;
    let slope = |j: usize| {
        let (a, b) = (j.saturating_sub(1), (j + 1).min(n - 1));
        (y[b] - y[a]) / (x[b] - x[a])
    };
    let h = x[i + 1] - x[i];
    let u = (at - x[i]) / h;
    let (u2, u3) = (u * u, u * u * u);
    (2.0 * u3 - 3.0 * u2 + 1.0) * y[i]
        + (u3 - 2.0 * u2 + u) * h * slope(i)
        + (-2.0 * u3 + 3.0 * u2) * y[i + 1]
        + (u3 - u2) * h * slope(i + 1)
}

/// The steady balance of the 1 Hz samples, linear (or cubic) between them.
struct Steady<'a> {
    s: &'a [f64],
    k: &'a [f64],
    v: &'a [f64],
    cubic: bool,
}

impl Model for Steady<'_> {
    fn at(&self, s: f64) -> f64 {
        let k = interp(self.s, self.k, s, self.cubic);
        let v = interp(self.s, self.v, s, self.cubic);
        (v * v * k / G).atan()
    }
}

/// A lean tabled along distance as its tangent: the tracker's roll, or a
/// balance of its states.
struct Lean {
    s: Vec<f64>,
    tan_roll: Vec<f64>,
}

impl Model for Lean {
    fn at(&self, s: f64) -> f64 {
        interp_clamped(&self.s, &self.tan_roll, s).atan()
    }
}

/// The tracker solved on the 1 Hz samples: its roll, the balance of its
/// own speed on the true curvature `v_ocp^2 k / g`, and the balance of
/// its own lateral acceleration `v_ocp^2 delta / (L g)`.
fn solve_ocp(
    s: &[f64],
    k: &[f64],
    slope: &[f64],
    v: &[f64],
    p: &Params,
    cubic: bool,
) -> Res<[Lean; 4]> {
    let s0 = s[0];
    let len = s[s.len() - 1] - s0;
    let track = Track::sample(len, mesh_for(v), |x| {
        let x = x + s0;
        (
            interp(s, k, x, cubic).clamp(-0.9, 0.9),
            interp_clamped(s, slope, x).clamp(-0.45, 0.45),
            interp(s, v, x, cubic).max(0.5),
        )
    })?;
    let sol = solve_windowed(&track, p, &mut |_, _| {})?.solution;
    let st: Vec<f64> = sol.s.iter().map(|x| x + s0).collect();
    let speed_balance = st
        .iter()
        .zip(&sol.speed)
        .map(|(&x, &vo)| vo * vo * interp(s, k, x, cubic) / G)
        .collect();
    let ay_balance = sol.acc_lat.iter().map(|a| a / G).collect();
    // At one path the lean's tangent goes with the speed squared: the
    // tracker's roll taken back to the measured speed.
    let speed_corrected = st
        .iter()
        .zip(&sol.speed)
        .zip(&sol.roll)
        .map(|((&x, &vo), &r)| r * (interp(s, v, x, cubic) / vo.max(0.5)).powi(2))
        .collect();
    let lean = |tan_roll| Lean {
        s: st.clone(),
        tan_roll,
    };
    Ok([
        lean(sol.roll),
        lean(speed_balance),
        lean(ay_balance),
        lean(speed_corrected),
    ])
}

/// `m` read at every fix (station `s`, speed `v`) with `lead`, `smoothing`
/// and `p`'s machine lean.
fn read(m: &dyn Model, s: &[f64], v: &[f64], lead: f64, smoothing: f64, p: &Params) -> Vec<f64> {
    s.iter()
        .zip(v)
        .map(|(&si, &vi)| p.machine_lean(rider_lean(|d| m.at(si + vi * d), lead, smoothing)))
        .collect()
}

fn score(d: &Draw) -> Res<Row> {
    let p = preset(vehicle_preset(d.machine.class)).ok_or("no preset")?;
    let base = d.simulate(RATE_HZ, &mut |_| ())?;
    let t = col(&base, "t")?;
    let ts = fix_stamps(d, &base)?;
    let latency = d.config.sensors.gnss.latency;
    let at = |c: &[f64], dt: f64| gps_common::at(t, c, &ts, dt);
    let truth_of = |r: &SimulatedRide, n: &str| -> Res<Vec<f64>> { Ok(at(col(r, n)?, 0.0)) };

    // The truths, each with terms swapped out.
    let rider = &d.config.rider;
    let no_sway = reride(d, &base, |x| x.config.rider.roll_oscillation_deg = 0.0)?;
    let no_smooth = reride(d, &base, |x| x.config.rider.lean_smoothing = 0.0)?;
    let bare = bare(d, &base)?;
    let truth = truth_of(&base, "roll_ref")?;
    let truth_cog = truth_of(&base, "roll_cog_ref")?;
    let truth_sway = truth_of(&no_sway, "roll_ref")?;
    let truth_smooth = truth_of(&no_smooth, "roll_ref")?;
    let truth_bare = truth_of(&bare, "roll_ref")?;

    // The true path at the described instants.
    let s = monotone(&at(col(&base, "distance_ref")?, -latency));
    let k = at(col(&base, "curvature_ref")?, -latency);
    let v = at(col(&base, "speed_ref")?, -latency);
    let slope = at(col(&base, "slope_ref")?, -latency);
    let steady = Steady {
        s: &s,
        k: &k,
        v: &v,
        cubic: false,
    };
    let [ocp, ocp_speed, ocp_ay, ocp_vc] = solve_ocp(&s, &k, &slope, &v, &p, false)?;

    let lead = rider.lean_lead + latency;
    let sm = rider.lean_smoothing;
    let told = Params {
        tyre_radius: d.config.vehicle.tyre_radius,
        cog_height: d.config.vehicle.cog_height,
        ..p
    };
    let mut cols = Vec::new();
    for (m, preset_smoothing) in [
        (&steady as &dyn Model, p.lean_smoothing),
        (&ocp as &dyn Model, 0.0),
    ] {
        let b = read(m, &s, &v, lead, sm, &p);
        let unsmoothed = read(m, &s, &v, lead, 0.0, &p);
        cols.extend([
            rmse_deg(&read(m, &s, &v, p.lean_lead, preset_smoothing, &p), &truth),
            rmse_deg(&b, &truth),
            rmse_deg(&b, &truth_cog),
            rmse_deg(&read(m, &s, &v, lead, sm, &told), &truth),
            rmse_deg(&b, &truth_sway),
            rmse_deg(&unsmoothed, &truth_smooth),
            rmse_deg(&read(m, &s, &v, lead, 0.0, &told), &truth_bare),
        ]);
    }
    for m in [&ocp_speed as &dyn Model, &ocp_ay, &ocp_vc] {
        cols.push(rmse_deg(&read(m, &s, &v, lead, sm, &p), &truth));
    }
    cols.push(rmse_deg(
        &read(&ocp_vc, &s, &v, p.lean_lead, 0.0, &p),
        &truth,
    ));
    // Steady on the continuous true path (every log row, not the fixes).
    let (sd, kd, vd) = (
        monotone(col(&base, "distance_ref")?),
        col(&base, "curvature_ref")?,
        col(&base, "speed_ref")?,
    );
    let continuous = Steady {
        s: &sd,
        k: kd,
        v: vd,
        cubic: false,
    };
    cols.push(rmse_deg(&read(&continuous, &s, &v, lead, sm, &p), &truth));
    // Both on the fixes' samples, cubic between them.
    let steady_cubic = Steady {
        cubic: true,
        ..steady
    };
    let [ocp_cubic, ..] = solve_ocp(&s, &k, &slope, &v, &p, true)?;
    for m in [&steady_cubic as &dyn Model, &ocp_cubic] {
        cols.push(rmse_deg(&read(m, &s, &v, lead, sm, &p), &truth));
        cols.push(rmse_deg(&read(m, &s, &v, p.lean_lead, 0.0, &p), &truth));
    }
    let roll = col(&base, "roll_ref")?;
    let bare_roll = col(&bare, "roll_ref")?;
    let mut skipped = 0;
    let mut lp = |x: &[f64], ts: &[f64], fc: f64| lowpass_rmse(t, x, ts, fc, &truth, &mut skipped);
    cols.extend([
        lp(roll, &ts, 0.5),
        lp(roll, &ts, 0.25),
        rmse_deg(&truth_bare, &truth),
        lp(bare_roll, &ts, 0.5),
    ]);
    // `bal.5` with the preset's lead in place of the rider's: the bare
    // truth is led by the rider's lead; shift it back by that and on by
    // the preset's (the latency is in the stamps).
    let shift = p.lean_lead - rider.lean_lead - latency;
    let ts_a: Vec<f64> = ts.iter().map(|x| x + shift).collect();
    cols.push(lp(bare_roll, &ts_a, 0.5));
    if skipped > 0 {
        eprintln!(
            "note: {} {}: {skipped} low-pass stamps past the log skipped",
            d.family, d.seed
        );
    }
    Ok(Row {
        draw: d.clone(),
        cols,
    })
}

fn main() -> Res<()> {
    let mut draws = 20;
    let mut per_draw = false;
    let mut scan = false;
    let mut fams = gps_common::bicycle_families();
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut val = || it.next().ok_or_else(|| format!("{k} needs a value"));
        match k.as_str() {
            "--draws" => draws = val()?.parse()?,
            "--families" => fams = val()?.split(',').map(String::from).collect(),
            "--per-draw" => per_draw = true,
            "--lead-scan" => scan = true,
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let jobs = tune_draws(&fams, draws, one_hz)?;
    let mut rows = Vec::new();
    let scan_row = |d: &Draw| -> Res<Row> {
        Ok(Row {
            draw: d.clone(),
            cols: lead_scan(d)?,
        })
    };
    let job: &(dyn Fn(&Draw) -> Res<Row> + Sync) = if scan { &scan_row } else { &score };
    for (d, r) in jobs.iter().zip(par_map(&jobs, job)) {
        match r {
            Ok(r) => rows.push(r),
            Err(e) => eprintln!("{} {}: {e}", d.family, d.seed),
        }
    }
    let names: Vec<String> = if scan {
        SCAN_LEADS.iter().map(|l| format!("bal.5@{l:.1}")).collect()
    } else {
        ["steady", "ocp"]
            .iter()
            .flat_map(|m| METHOD_COLS.iter().map(move |c| format!("{m}:{c}")))
            .chain(ANATOMY_COLS.iter().map(|c| c.to_string()))
            .chain(FLOOR_COLS.iter().map(|c| c.to_string()))
            .collect()
    };
    let cells = |v: &[f64]| -> String {
        v.iter()
            .map(|x| format!("{x:6.2}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    if per_draw {
        let head: Vec<String> = names.iter().map(|c| format!("{c:>6}")).collect();
        println!("{:44} | {}", "draw", head.join(" "));
        for r in &rows {
            let c = &r.draw.config;
            let who = format!(
                "{} {} {} lead {:.2} sm {:.2}",
                r.draw.family,
                r.draw.seed,
                class(&r.draw),
                c.rider.lean_lead,
                c.rider.lean_smoothing
            );
            println!("{who:44} | {}", cells(&r.cols));
        }
    }
    // The whole, each family, each receiver class (the family x class
    // cells hold 3-5 draws).
    let mut groups_all = vec!["all 1 Hz".to_string()];
    groups_all.extend(
        group_names(rows.iter().map(|r| &r.draw))
            .into_iter()
            .filter(|g| g.starts_with("all ") || !g.contains(' ')),
    );
    let select = |g: &str| -> Vec<&Row> {
        rows.iter()
            .filter(|r| g == "all 1 Hz" || groups(&r.draw).iter().any(|x| x == g))
            .collect()
    };
    let q = |sel: &[&Row], c: usize, p: f64| stat(sel.iter().map(|r| r.cols[c]).collect(), p);
    println!("\nmedian / p95, deg");
    for (c, name) in names.iter().enumerate() {
        print!("{name:>12}");
        for g in &groups_all {
            let sel = select(g);
            print!(" {:5.2}/{:5.2}", q(&sel, c, 0.5), q(&sel, c, 0.95));
        }
        println!();
    }
    println!("groups: {}", groups_all.join(" | "));
    for g in &groups_all {
        println!("  {g}: n={}", select(g).len());
    }
    // A column NaN for a draw (every stamp skipped) counts fewer draws.
    for (c, name) in names.iter().enumerate() {
        for g in &groups_all {
            let sel = select(g);
            let n = sel.iter().filter(|r| r.cols[c].is_finite()).count();
            if n != sel.len() {
                println!("  {name} in {g}: n={n} of {}", sel.len());
            }
        }
    }
    if scan {
        return Ok(());
    }
    // Each term's cost: `b` minus the column with the term out, per method.
    let per = METHOD_COLS.len();
    println!("\ncost of each term (b minus b with it out), median / p95 of the differences, deg");
    for (mi, m) in ["steady", "ocp"].iter().enumerate() {
        for (ci, c) in METHOD_COLS.iter().enumerate().skip(2) {
            print!("{:>12}", format!("{m}:{c}"));
            for g in &groups_all {
                let sel = select(g);
                let diff: Vec<f64> = sel
                    .iter()
                    .map(|r| r.cols[mi * per + 1] - r.cols[mi * per + ci])
                    .collect();
                print!(" {:5.2}/{:5.2}", stat(diff.clone(), 0.5), stat(diff, 0.95));
            }
            println!();
        }
    }
    Ok(())
}
