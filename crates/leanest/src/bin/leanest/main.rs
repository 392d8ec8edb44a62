//! `leanest`: the command line. A thin layer over the libraries: parse,
//! call, print. Every command that prints results takes `--json`.

mod demo;
mod eigen;
mod evaluate;
mod progress;
mod simulate;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Estimate how a vehicle leans and how the road tilts under it, from the
/// cheap sensors it already carries, and prove how well it did.
///
/// Conventions: world NED, body FRD, attitude Rz(yaw)*Rx(roll)*Ry(pitch),
/// roll > 0 leaning right, SI units in every file (angles in rad).
#[derive(Parser, Debug)]
#[command(name = "leanest", version, about, long_about = None, propagate_version = true)]
struct Cli {
    /// Print nothing but errors (results still go to files and --json output).
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Simulate a ride, estimate, score, summarise: the tour of what leanest does.
    Demo(demo::Args),
    /// Simulate a named scenario into a canonical CSV log with ground truth.
    ///
    /// Example: leanest simulate motorcycle-country --seed 1 -o ride.csv
    Simulate(simulate::Args),
    /// Score estimates against a reference: RMSE, peak error, ESR, bias.
    ///
    /// Every column X of EST that has a column X_ref in the truth file is
    /// scored after aligning the two by time (linear interpolation).
    /// Angles are reported in degrees.
    Evaluate(evaluate::Args),
    /// Eigenvalues of the Whipple-Carvallo benchmark bicycle against speed.
    Eigen(eigen::Args),
}

/// Exit codes: 0 success, 1 the work failed (bad input, no convergence),
/// 2 the command line was wrong (clap's own).
fn main() -> ExitCode {
    let cli = Cli::parse();
    let ui = progress::Ui { quiet: cli.quiet };
    let result = match cli.command {
        Command::Demo(a) => demo::run(a, ui),
        Command::Simulate(a) => simulate::run(a, ui),
        Command::Evaluate(a) => evaluate::run(a, ui),
        Command::Eigen(a) => eigen::run(a, ui),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}
