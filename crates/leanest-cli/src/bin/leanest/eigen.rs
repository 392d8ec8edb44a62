//! `leanest eigen`: the Whipple-Carvallo benchmark bicycle's eigenvalues.

use crate::progress::Ui;
use anyhow::{bail, Context, Result};
use leanest_sim::whipple::{eigen_table, BenchmarkParams, LinearModel};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "The model is the linearised Whipple-Carvallo bicycle of Meijaard, Papadopoulos,\n\
Ruina and Schwab (2007), built from its 25 parameters. With no --params it is the\n\
paper's benchmark bicycle (weave speed 4.2924 m/s, capsize speed 6.0243 m/s).\n\n\
Example: leanest eigen --speeds 0:10:0.5"
)]
pub struct Args {
    /// Speeds, m/s: START:STOP:STEP (inclusive) or a comma list `1,2.5,5`.
    #[arg(long, default_value = "0:10:0.5")]
    speeds: String,
    /// TOML file overriding any of the 25 benchmark parameters (w, c, lambda, g, rR, mR, ...).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Parse `START:STOP:STEP` or `a,b,c`.
pub fn parse_speeds(text: &str) -> Result<Vec<f64>> {
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .with_context(|| format!("'{s}' is not a speed in m/s"))
    };
    let parts: Vec<&str> = text.split(':').collect();
    match parts.as_slice() {
        [a, b, step] => {
            let (a, b, step) = (num(a)?, num(b)?, num(step)?);
            if step.is_nan() || step <= 0.0 || !a.is_finite() || !b.is_finite() || b < a {
                bail!("--speeds START:STOP:STEP needs START <= STOP and STEP > 0, got {text}");
            }
            let n = ((b - a) / step + 1e-9).floor() as usize;
            if n > 100_000 {
                bail!("--speeds {text} asks for {n} speeds; use a larger step");
            }
            Ok((0..=n).map(|i| a + i as f64 * step).collect())
        }
        [list] => list.split(',').map(num).collect(),
        _ => bail!("--speeds takes START:STOP:STEP or a comma list, got {text}"),
    }
}

#[derive(serde::Serialize)]
struct Output<'a> {
    weave_speed: Option<f64>,
    capsize_speed: Option<f64>,
    rows: &'a [leanest_sim::whipple::EigenRow],
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    let params = match &args.params {
        Some(p) => {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            BenchmarkParams::from_toml_str(&text).with_context(|| format!("in {}", p.display()))?
        }
        None => BenchmarkParams::default(),
    };
    let model = LinearModel::from_params(&params)?;
    let speeds = parse_speeds(&args.speeds)?;
    let rows = eigen_table(&model, &speeds);
    let (weave, capsize) = (model.weave_speed().ok(), model.capsize_speed().ok());
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&Output {
                weave_speed: weave,
                capsize_speed: capsize,
                rows: &rows
            })?
        );
        return Ok(());
    }
    let _ = ui;
    println!(
        "{:>7}  {:>34}  {:>34}  stable",
        "v [m/s]", "eigenvalues 1-2 [1/s]", "eigenvalues 3-4 [1/s]"
    );
    let z = |c: leanest_sim::whipple::Complex<f64>| format!("{:>+9.5}{:>+9.5}i", c.re, c.im);
    for r in &rows {
        let e = r.eigenvalues;
        println!(
            "{:>7.3}  {} {}  {} {}  {}",
            r.speed,
            z(e[0]),
            z(e[1]),
            z(e[2]),
            z(e[3]),
            if r.is_stable() { "yes" } else { "no" }
        );
    }
    let show = |x: Option<f64>| x.map_or("not found".to_string(), |v| format!("{v:.11} m/s"));
    println!(
        "weave speed {}, capsize speed {}: self-stable between them",
        show(weave),
        show(capsize)
    );
    Ok(())
}
