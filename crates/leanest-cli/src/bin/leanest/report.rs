//! `leanest report`: one self-contained HTML file of an estimate, or of
//! several estimates of the same ride overlaid (compare).

use crate::progress::Ui;
use anyhow::{anyhow, Context, Result};
use leanest_eval::report::{choose, render, AlignMode, Alignment, Overlay, ReportInput};
use leanest_io::log::{
    read_metadata, ColumnMapping, Log, Metadata, KEY_METHOD, KEY_SOURCE, KEY_VERSION, PARAM_PREFIX,
};
use leanest_io::ride::read_sa_track_plan;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "One HTML file that opens offline (uPlot inlined, no network): zoomable plots of speed,\n\
elevation, slope, accelerations and roll linked to a map coloured by lean, laps, the g-g\n\
diagram, a lean histogram over cornering time, the numbered corners, and a benchmark table\n\
if given. The header shows the method and parameters from the estimate's metadata (a\n\
Parquet footer or a CSV's EST.csv.json sidecar).\n\n\
Laps: on the start/finish line of --track-plan (a SpeedAngle .sa file; by default the\n\
estimate's source file when it is one), else on a line found across the track.\n\n\
Compare: several estimates of the same ride (methods, or riders on the same track) overlay\n\
in one report, each in its own colour, named by its method (metadata) or file stem. --align\n\
time reads each on its own clock (t_log where written); --align distance reads each at the\n\
places the first one was (its positions projected on the first one's track, for riders or\n\
sessions with different clocks; a ride more than 30 m off that track is refused); the default\n\
auto takes time when the clocks overlap by half the shorter span, else distance, and the\n\
header says which and why. The map and corners are the first one's, and a table gives each\n\
corner's max lean, apex speed and max acc_lat per input with the difference from the first.\n\n\
Example:\n  leanest estimate gps ride.sa -o est.csv\n  leanest report est.csv -o report.html\n\
  leanest estimate gps ride.fit --method steady -o steady.csv\n  leanest report est.csv steady.csv -o compare.html"
)]
pub struct Args {
    /// Estimate (or any canonical log: a simulated ride reports its own
    /// truth); more than one overlays them, compared with the first.
    #[arg(required = true, num_args = 1..)]
    est: Vec<PathBuf>,
    /// Reference log with `*_ref` columns.
    #[arg(long)]
    truth: Option<PathBuf>,
    /// Output HTML file.
    #[arg(short, long, default_value = "report.html")]
    output: PathBuf,
    /// A Markdown benchmark table to include (e.g. from `leanest bench imu --markdown`).
    #[arg(long, value_name = "FILE.md")]
    bench: Option<PathBuf>,
    /// Longitudinal friction coefficient of the ellipse on the g-g diagram.
    #[arg(long, default_value_t = 1.0)]
    mu_x: f64,
    /// Lateral friction coefficient of the ellipse.
    #[arg(long, default_value_t = 1.0)]
    mu_y: f64,
    /// Seconds at the start excluded from the scores.
    #[arg(long, default_value_t = 0.0)]
    warmup: f64,
    /// Title (default: the file name).
    #[arg(long)]
    title: Option<String>,
    /// A SpeedAngle `.sa` file whose `<trackplan>` gives the start/finish
    /// line (default: the estimate's source, when it is an `.sa` file).
    #[arg(long, value_name = "FILE.sa")]
    track_plan: Option<PathBuf>,
    /// Number of the track plan's line to time laps on (default: the line
    /// the logger's timer crossed first, its start/finish).
    #[arg(long, value_name = "N")]
    start_line: Option<u32>,
    /// How compared inputs are lined up with the first: by clock, by
    /// position along its track, or auto (time when the clocks overlap by
    /// half the shorter span, else distance).
    #[arg(long, value_enum, default_value_t = Align::Auto)]
    align: Align,
}

/// `--align`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum Align {
    Auto,
    Time,
    Distance,
}

impl From<Align> for AlignMode {
    fn from(a: Align) -> AlignMode {
        match a {
            Align::Auto => AlignMode::Auto,
            Align::Time => AlignMode::Time,
            Align::Distance => AlignMode::Distance,
        }
    }
}

/// The method, its parameters and the estimate's provenance from its
/// metadata, for the header.
type Pairs = Vec<(String, String)>;

fn header_of(meta: &Metadata) -> (Option<String>, Pairs, Pairs) {
    let mut params = Vec::new();
    for (k, v) in meta.iter() {
        if let Some(name) = k.strip_prefix(PARAM_PREFIX) {
            params.push((name.to_string(), v.to_string()));
        }
    }
    let mut provenance = Vec::new();
    if let Some(src) = meta.get(KEY_SOURCE) {
        provenance.push(("estimated from".into(), src.to_string()));
    }
    if let Some(v) = meta.get(KEY_VERSION) {
        provenance.push(("estimated by".into(), format!("leanest {v}")));
    }
    (meta.get(KEY_METHOD).map(str::to_string), params, provenance)
}

/// The start/finish line of the `.sa` file `plan`: line `id`, else the
/// line of the timer's first crossing, else the plan's first line.
/// A line's two ends, (latitude, longitude) in degrees.
type Ends = ((f64, f64), (f64, f64));

fn start_line_of(plan: &Path, id: Option<u32>) -> Result<Option<Ends>> {
    let p = read_sa_track_plan(plan)
        .with_context(|| format!("reading the track plan of {}", plan.display()))?;
    let want = id.or_else(|| p.crossings.first().map(|c| c.line));
    let line = match want {
        Some(n) => Some(p.lines.iter().find(|l| l.id == n).ok_or_else(|| {
            anyhow!(
                "{}: the track plan has no line {n} (it has {:?})",
                plan.display(),
                p.lines.iter().map(|l| l.id).collect::<Vec<_>>()
            )
        })?),
        None => p.lines.first(),
    };
    Ok(line.map(|l| (l.a, l.b)))
}

/// Legend names of the inputs: each one's method, the file stem where
/// it has none or where two inputs share a method.
fn labels(paths: &[PathBuf], methods: &[Option<String>]) -> Vec<String> {
    let stem = |p: &PathBuf| {
        p.file_stem().map_or_else(
            || p.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        )
    };
    paths
        .iter()
        .zip(methods)
        .map(|(p, m)| match m {
            Some(m) if methods.iter().filter(|o| o.as_ref() == Some(m)).count() == 1 => m.clone(),
            Some(m) => format!("{m} ({})", stem(p)),
            None => stem(p),
        })
        .collect()
}

/// The metadata of `path`, if readable; an unreadable sidecar is said, not
/// fatal (it only labels the report).
fn metadata_of(path: &Path, ui: &Ui) -> Option<Metadata> {
    match read_metadata(path) {
        Ok(m) => m,
        Err(e) => {
            ui.warn(&format!(
                "the metadata of {} is not readable ({e:#}); the header shows no method",
                path.display()
            ));
            None
        }
    }
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    let id = ColumnMapping::identity();
    let first = &args.est[0];
    let est = Log::read_path(first, &id)
        .with_context(|| format!("reading the estimate {}", first.display()))?;
    let others = args.est[1..]
        .iter()
        .map(|p| {
            let log = Log::read_path(p, &id)
                .with_context(|| format!("reading the estimate {}", p.display()))?;
            Ok(log)
        })
        .collect::<Result<Vec<_>>>()?;
    let aligns = others
        .iter()
        .zip(&args.est[1..])
        .map(|(log, p)| {
            choose(&est, log, args.align.into())
                .map_err(|e| anyhow!("comparing {} with {}: {e}", first.display(), p.display()))
        })
        .collect::<Result<Vec<Alignment>>>()?;
    let truth = args
        .truth
        .as_ref()
        .map(|p| Log::read_path(p, &id))
        .transpose()
        .context("reading the truth")?;
    let bench = args
        .bench
        .as_ref()
        .map(|p| std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display())))
        .transpose()?;
    let meta = metadata_of(first, &ui);
    let (method, params, provenance) = meta.as_ref().map(header_of).unwrap_or_default();
    let mut methods = vec![method.clone()];
    for p in &args.est[1..] {
        methods.push(
            metadata_of(p, &ui)
                .as_ref()
                .and_then(|m| m.get(KEY_METHOD).map(str::to_string)),
        );
    }
    let names = labels(&args.est, &methods);
    let is_sa = |p: &Path| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("sa"));
    let source_sa = meta
        .as_ref()
        .and_then(|m| m.get(KEY_SOURCE))
        .map(PathBuf::from)
        .filter(|p| is_sa(p));
    if let Some(p) = source_sa.as_ref().filter(|p| !p.exists()) {
        if args.track_plan.is_none() {
            ui.warn(&format!(
                "the estimate's source {} is not here (give --track-plan): laps from a line across the track",
                p.display()
            ));
        }
    }
    let plan = args
        .track_plan
        .clone()
        .or_else(|| source_sa.filter(|p| p.exists()));
    // Asked for (`--track-plan`, `--start-line`), a plan that does not give
    // the line is an error; taken by default from the source, it is said and
    // the laps come from a line across the track.
    let asked = args.track_plan.is_some() || args.start_line.is_some();
    let start_line = match &plan {
        Some(p) => match start_line_of(p, args.start_line) {
            Ok(line) => line,
            Err(e) if !asked => {
                ui.warn(&format!("{e:#}; laps from a line across the track"));
                None
            }
            Err(e) => return Err(e),
        },
        None => None,
    };
    let files: Vec<String> = args.est.iter().map(|p| p.display().to_string()).collect();
    let compare = others
        .iter()
        .zip(&names[1..])
        .zip(aligns)
        .map(|((log, label), align)| Overlay {
            label: label.clone(),
            log,
            align,
        })
        .collect();
    let html = render(&ReportInput {
        title: args
            .title
            .unwrap_or_else(|| format!("leanest report: {}", files.join(" vs "))),
        est: Some(&est),
        truth: truth.as_ref(),
        method,
        params,
        bench_markdown: bench,
        mu: (args.mu_x, args.mu_y),
        warmup: args.warmup,
        start_line,
        provenance,
        label: (args.est.len() > 1).then(|| names[0].clone()),
        compare,
    });
    std::fs::write(&args.output, html)
        .with_context(|| format!("writing {}", args.output.display()))?;
    ui.say(&format!("wrote {}", args.output.display()));
    Ok(())
}
