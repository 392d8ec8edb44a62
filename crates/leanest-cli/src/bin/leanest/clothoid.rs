//! `leanest clothoid fit`: the G1 Hermite clothoid between two poses.

use crate::progress::Ui;
use anyhow::Result;
use leanest_track::clothoid::g1_hermite;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Solves the G1 Hermite problem of Bertolazzi & Frego (2015): the clothoid\n\
(curvature linear in arc length, kappa(s) = kappa0 + dkappa*s) leaving (X0, Y0) with\n\
heading TH0 and reaching (X1, Y1) with heading TH1. Coordinates in metres, x north\n\
and y east; headings in radians from north towards east (positive kappa turns right).\n\n\
Example: leanest clothoid fit 0 0 0 10 10 1.5707963267948966   (a quarter circle, R = 10 m)",
    allow_negative_numbers = true
)]
pub struct Args {
    /// Start x (north), m.
    x0: f64,
    /// Start y (east), m.
    y0: f64,
    /// Start heading, rad.
    th0: f64,
    /// End x (north), m.
    x1: f64,
    /// End y (east), m.
    y1: f64,
    /// End heading, rad.
    th1: f64,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(serde::Serialize)]
struct Output {
    kappa0: f64,
    dkappa: f64,
    length: f64,
}

pub fn run(args: Args, ui: Ui) -> Result<()> {
    let _ = ui;
    let c = g1_hermite(args.x0, args.y0, args.th0, args.x1, args.y1, args.th1)?;
    let out = Output {
        kappa0: c.kappa0,
        dkappa: c.dkappa,
        length: c.length,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("kappa0 {:.17e} 1/m", out.kappa0);
        println!("dkappa {:.17e} 1/m^2", out.dkappa);
        println!("length {:.17e} m", out.length);
    }
    Ok(())
}
