//! Diagnostic of the two-wheeler blend over population draws (issue 20,
//! part 3): speed, blend and the AHRS baselines on tune draws of every
//! motorcycle family, RMSE and peak error per draw, median and worst per
//! family.
//!
//! ```text
//! cargo run --release -p leanest-eval --example blend_population -- \
//!     [--seeds 10] [--families motorcycle-mountain,motorcycle-track] \
//!     [--warping ideal|fitted] [--per-draw] [--dump FAMILY:SEED:FILE.csv] \
//!     [--grade-time SECONDS] [--tilt-share W] [--rate-scale RAD_S] [--offset-std S]
//!     [--roll-share-std S]
//!     [--blend-speed-only] [--blend-only]
//!     [--gyro-delay SECONDS] [--gyro-delay-truth]
//! ```
//!
//! `--grade-time` sets the blend's pitch term (`EstimatorOptions::
//! grade_time`; default `estimate imu`'s, 0: off), `--tilt-share` the share of its level offset taken as the
//! accelerometer's tilt (`grade_tilt_share`), `--rate-scale` the roll rate
//! gating its gyro part (`grade_rate_scale`), `--offset-std` the prior
//! sigma of its offset state around the level value (`grade_offset_std`),
//! `--roll-share-std` the prior sigma of the roll gyro's share of the pitch
//! rate (`roll_share_std`);
//! `--blend-speed-only` scores only the blend and the speed
//! method (the AHRS baselines do not depend on it), `--blend-only` the
//! blend alone. `--gyro-delay` sets the blend's gyro filter delay
//! (`EstimatorOptions::gyro_delay`); `--gyro-delay-truth` tells it each
//! draw's true delay instead (the simulated Butterworth's `sqrt(2)/(2 pi
//! fc)`): a diagnostic that reads truth, never a setting. `--per-draw`
//! also prints each draw's true delay `d` (diagnostic) and the blend's
//! effective lag `L = -cov(e, phi')/var(phi')`, the least-squares slope of
//! its error `e` on the true roll rate (ms; a pure lag `L` makes
//! `e ~ -L phi'`; `n/a` when the true roll rate is constant).
//!
//! Only tune seeds (`Split::Tune`, 1000..2000) are ridden: this tool is for
//! deciding things, and decisions are made on the tune half. `--warping
//! fitted` uses the polynomial fitted on the default `motorcycle-circles`
//! ride (seed 1001), as `bench imu` does; `ideal` (the default) is what a
//! user gets without a steering-pad identification. `--dump` writes one
//! draw's truth and every method's output columns for a closer look.

use std::io::Write;

use leanest_core::roll::{lowpass_delay, WarpingFunction};
use leanest_eval::bench::imu::fit_on_ride;
use leanest_eval::bench::real::percentile;
use leanest_eval::evaluate::Metrics;
use leanest_pipeline::imu_pipeline::warping_fit::FitOptions;
use leanest_pipeline::imu_pipeline::{EstimatorOptions, ImuMethod, Pipeline, OUTPUT_COLUMNS};
use leanest_sim::config::SimConfig;
use leanest_sim::population::{family, Split, FAMILIES};
use leanest_sim::ride::{simulate, SimulatedRide};
use leanest_sim::scenario::find;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// The methods scored, in table order.
const METHODS: [ImuMethod; 5] = [
    ImuMethod::Blend,
    ImuMethod::Speed,
    ImuMethod::Fusion,
    ImuMethod::Madgwick,
    ImuMethod::Mahony,
];
/// Rows before this many seconds are not scored (the opening straight, as
/// `bench imu`).
const WARMUP_S: f64 = 10.0;
const RATE_HZ: f64 = 100.0;

struct Args {
    seeds: usize,
    families: Vec<String>,
    warping: String,
    per_draw: bool,
    dump: Option<(String, u64, String)>,
    grade_time: f64,
    tilt_share: f64,
    rate_scale: f64,
    offset_std: f64,
    roll_share_std: f64,
    methods: usize,
    gyro_delay: f64,
    delay_truth: bool,
}

fn parse() -> Res<Args> {
    let mut a = Args {
        seeds: 10,
        families: FAMILIES
            .iter()
            .filter(|f| f.name.starts_with("motorcycle-"))
            .map(|f| f.name.to_string())
            .collect(),
        warping: "ideal".into(),
        per_draw: false,
        dump: None,
        grade_time: EstimatorOptions::default().grade_time,
        tilt_share: EstimatorOptions::default().grade_tilt_share,
        rate_scale: EstimatorOptions::default().grade_rate_scale,
        offset_std: EstimatorOptions::default().grade_offset_std,
        roll_share_std: EstimatorOptions::default().roll_share_std,
        methods: METHODS.len(),
        gyro_delay: EstimatorOptions::default().gyro_delay,
        delay_truth: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut val = || it.next().ok_or_else(|| format!("{k} needs a value"));
        match k.as_str() {
            "--seeds" => a.seeds = val()?.parse()?,
            "--families" => a.families = val()?.split(',').map(str::to_string).collect(),
            "--warping" => a.warping = val()?,
            "--per-draw" => a.per_draw = true,
            "--grade-time" => a.grade_time = val()?.parse()?,
            "--tilt-share" => a.tilt_share = val()?.parse()?,
            "--rate-scale" => a.rate_scale = val()?.parse()?,
            "--offset-std" => a.offset_std = val()?.parse()?,
            "--roll-share-std" => a.roll_share_std = val()?.parse()?,
            "--blend-speed-only" => a.methods = 2,
            "--blend-only" => a.methods = 1,
            "--gyro-delay" => a.gyro_delay = val()?.parse()?,
            "--gyro-delay-truth" => a.delay_truth = true,
            "--dump" => {
                let v = val()?;
                let p: Vec<&str> = v.splitn(3, ':').collect();
                if p.len() != 3 {
                    return Err("--dump FAMILY:SEED:FILE".into());
                }
                a.dump = Some((p[0].into(), p[1].parse()?, p[2].into()));
            }
            _ => return Err(format!("unknown argument '{k}'").into()),
        }
    }
    Ok(a)
}

/// Every output row of `opts` over `ride`.
fn run(ride: &SimulatedRide, opts: EstimatorOptions) -> Res<Vec<[f64; 12]>> {
    let mut p = Pipeline::new(opts, &ride.names, &ride.scenario)?;
    let mut out = Vec::with_capacity(ride.len());
    let mut row = vec![0.0; ride.names.len()];
    let mut sink = |r: &[f64; 12]| -> Result<(), leanest_pipeline::imu_pipeline::ImuError> {
        out.push(*r);
        Ok(())
    };
    for i in 0..ride.len() {
        for (c, col) in row.iter_mut().zip(&ride.columns) {
            *c = col[i];
        }
        p.push(row[0], &row, &mut sink)?;
    }
    p.finish(&mut sink)?;
    Ok(out)
}

/// `(rmse, peak)` in degrees of `est` against `roll_ref` after the warm-up,
/// and the effective lag `L = -cov(e, phi')/var(phi')`, s (module docs;
/// `phi'` the central difference of `roll_ref`), `None` when `var(phi')`
/// is 0 (no roll rate to regress on).
fn score(ride: &SimulatedRide, est: &[[f64; 12]]) -> Res<(f64, f64, Option<f64>)> {
    let t = ride.column("t").ok_or("no t")?;
    let truth = ride.column("roll_ref").ok_or("no roll_ref")?;
    let (mut err, mut tr, mut rate) = (Vec::new(), Vec::new(), Vec::new());
    let mut j = 0;
    for e in est {
        while j < t.len() && t[j] < e[0] {
            j += 1;
        }
        if j >= t.len() || t[j] != e[0] || e[0] < t[0] + WARMUP_S {
            continue;
        }
        if j == 0 || j + 1 >= t.len() {
            continue;
        }
        err.push(e[1] - truth[j]);
        tr.push(truth[j]);
        rate.push((truth[j + 1] - truth[j - 1]) / (t[j + 1] - t[j - 1]));
    }
    let m = Metrics::from_errors(&err, &tr)?.scaled(180.0 / std::f64::consts::PI);
    let n = err.len().max(1) as f64;
    let (me, mr) = (err.iter().sum::<f64>() / n, rate.iter().sum::<f64>() / n);
    let (mut cov, mut var) = (0.0, 0.0);
    for (e, r) in err.iter().zip(&rate) {
        cov += (e - me) * (r - mr);
        var += (r - mr) * (r - mr);
    }
    Ok((m.rmse, m.peak, (var > 0.0).then(|| -cov / var)))
}

fn warping(kind: &str) -> Res<WarpingFunction> {
    match kind {
        "ideal" => Ok(WarpingFunction::Ideal),
        "fitted" => {
            let sc = find("motorcycle-circles").ok_or("no circles scenario")?;
            let ride = simulate(sc, &SimConfig::for_scenario(sc), 1001, RATE_HZ, &mut |_| ())?;
            Ok(fit_on_ride(&ride, FitOptions::default())?.warping())
        }
        _ => Err(format!("--warping {kind}: ideal or fitted").into()),
    }
}

fn dump(path: &str, ride: &SimulatedRide, outs: &[(ImuMethod, Vec<[f64; 12]>)]) -> Res<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut head: Vec<String> = ride.names.clone();
    for (m, _) in outs {
        head.extend(
            OUTPUT_COLUMNS
                .iter()
                .skip(1)
                .map(|c| format!("{}_{c}", m.name())),
        );
    }
    writeln!(f, "{}", head.join(","))?;
    let t = ride.column("t").ok_or("no t")?;
    // Every method's rows are a subsequence of the ride's: walk them along.
    let mut idx = vec![0usize; outs.len()];
    for i in 0..ride.len() {
        let mut row: Vec<String> = ride.columns.iter().map(|c| c[i].to_string()).collect();
        for ((_, o), k) in outs.iter().zip(idx.iter_mut()) {
            while *k < o.len() && o[*k][0] < t[i] {
                *k += 1;
            }
            let hit = o.get(*k).filter(|r| r[0] == t[i]);
            row.extend((1..12).map(|c| hit.map_or(f64::NAN, |r| r[c]).to_string()));
        }
        writeln!(f, "{}", row.join(","))?;
    }
    Ok(())
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() -> Res<()> {
    let a = parse()?;
    let w = warping(&a.warping)?;
    let opts = |m: ImuMethod| EstimatorOptions {
        method: m,
        warping: w,
        grade_time: a.grade_time,
        grade_tilt_share: a.tilt_share,
        grade_rate_scale: a.rate_scale,
        grade_offset_std: a.offset_std,
        roll_share_std: a.roll_share_std,
        gyro_delay: a.gyro_delay,
        ..EstimatorOptions::default()
    };
    if let Some((fam, seed, path)) = &a.dump {
        if Split::of(*seed) != Some(Split::Tune) {
            return Err(format!("seed {seed} is not a tune seed (1000..2000)").into());
        }
        let ride = family(fam)
            .ok_or("no such family")?
            .draw(*seed)
            .simulate(RATE_HZ, &mut |_| {})?;
        let mut outs = Vec::new();
        for m in METHODS.into_iter().chain([ImuMethod::Gyro]) {
            outs.push((m, run(&ride, opts(m))?));
        }
        dump(path, &ride, &outs)?;
        eprintln!("wrote {path}");
        return Ok(());
    }
    println!(
        "tune seeds {:?}, warping {}, grade_time {} s, tilt share {}, gyro delay {}, warm-up {WARMUP_S} s; RMSE / peak error, deg",
        Split::Tune.seeds(a.seeds).first()..Split::Tune.seeds(a.seeds).last(),
        a.warping,
        a.grade_time,
        a.tilt_share,
        if a.delay_truth {
            "each draw's true one (diagnostic)".to_string()
        } else {
            format!("{} s", a.gyro_delay)
        }
    );
    for name in &a.families {
        let fam = family(name).ok_or_else(|| format!("no family '{name}'"))?;
        // scores[method][draw] = (rmse, peak)
        let mut scores: Vec<Vec<(f64, f64)>> = vec![Vec::new(); METHODS.len()];
        let mut blend_worse = 0;
        if a.per_draw {
            println!("{name}: seed imu method=RMSE/peak");
        }
        for seed in Split::Tune.seeds(a.seeds) {
            let draw = fam.draw(seed);
            let ride = draw.simulate(RATE_HZ, &mut |_| {})?;
            // The true delay: printed, and passed only with --gyro-delay-truth.
            let d = lowpass_delay(draw.config.sensors.gyro.bandwidth, 2);
            let mut line = format!("  {seed} {:<10} d={:4.1}ms", draw.imu.name(), d * 1e3);
            for (k, m) in METHODS.iter().enumerate().take(a.methods) {
                let mut o = opts(*m);
                if a.delay_truth {
                    o.gyro_delay = d;
                }
                let s = score(&ride, &run(&ride, o)?)?;
                let lag =
                    s.2.map_or("n/a".to_string(), |l| format!("{:.1}ms", l * 1e3));
                line += &format!(" {}={:.2}/{:.1} L={lag}", m.name(), s.0, s.1);
                scores[k].push((s.0, s.1));
            }
            if a.methods > 1 && scores[0].last().map(|b| b.0) > scores[1].last().map(|s| s.0) {
                blend_worse += 1;
            }
            if a.per_draw {
                println!("{line}");
            }
        }
        // The count compares blend with speed: only when speed ran too.
        if a.methods > 1 {
            println!(
                "{name} ({} draws; blend RMSE worse than speed on {blend_worse})",
                a.seeds
            );
        } else {
            println!("{name} ({} draws)", a.seeds);
        }
        println!(
            "  {:<9} {:>15} {:>15} {:>15}",
            "method", "median", "p95", "worst"
        );
        for (k, m) in METHODS.iter().enumerate().take(a.methods) {
            let mut r: Vec<f64> = scores[k].iter().map(|s| s.0).collect();
            let mut p: Vec<f64> = scores[k].iter().map(|s| s.1).collect();
            let (rw, pw) = (
                r.iter().copied().fold(f64::NAN, f64::max),
                p.iter().copied().fold(f64::NAN, f64::max),
            );
            let (r95, p95) = (percentile(r.clone(), 0.95), percentile(p.clone(), 0.95));
            println!(
                "  {:<9} {:>7.2} / {:>5.1} {:>7.2} / {:>5.1} {:>7.2} / {:>5.1}",
                m.name(),
                median(&mut r),
                median(&mut p),
                r95,
                p95,
                rw,
                pw
            );
        }
    }
    Ok(())
}
