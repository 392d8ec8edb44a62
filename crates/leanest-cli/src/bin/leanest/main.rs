//! `leanest`: the command line. A thin layer over the libraries: parse,
//! call, print. Every command that prints results takes `--json`.

mod bench_car;
mod bench_gps;
mod bench_imu;
mod bench_ocp;
mod bench_real;
mod bench_split;
mod calibrate;
mod clothoid;
mod completions;
mod config;
mod demo;
mod eigen;
mod estimate_car;
mod estimate_gps;
mod estimate_imu;
mod evaluate;
mod inspect;
mod progress;
mod report;
mod simulate;

use clap::{Parser, Subcommand};

use std::path::PathBuf;
use std::process::ExitCode;

/// Estimate how a vehicle leans and how the road tilts under it, from the
/// cheap sensors it already carries, and prove how well it did.
///
/// Conventions: world NED, body FRD, attitude Rz(yaw)*Rx(roll)*Ry(pitch),
/// roll > 0 leaning right, SI units in every file (angles in rad).
///
/// Defaults for any command's options can be kept in a leanest.toml (one
/// table per command, e.g. [estimate.imu] with fc = 0.2); flags given on
/// the command line win over it.
#[derive(Parser, Debug)]
#[command(name = "leanest", version, about, long_about = None, propagate_version = true)]
pub struct Cli {
    /// Print nothing but errors (results still go to files and --json output).
    #[arg(long, short, global = true)]
    quiet: bool,
    /// Read option defaults from FILE instead of ./leanest.toml or
    /// ~/.config/leanest/config.toml (flags still win over it).
    #[arg(long, global = true, value_name = "FILE")]
    #[allow(dead_code, reason = "read from the matches by config::parse")]
    config: Option<PathBuf>,
    /// Ignore every configuration file: built-in defaults and flags only.
    #[arg(long, global = true, conflicts_with = "config")]
    #[allow(dead_code, reason = "read from the matches by config::parse")]
    no_config: bool,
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
    /// Run an estimator over a log: roll from an IMU, slope and bank of a car, roll from GPS.
    #[command(subcommand)]
    Estimate(Estimate),
    /// Fit what an estimator needs from calibration runs (the warping function).
    #[command(subcommand)]
    Calibrate(Calibrate),
    /// Score every method and baseline on simulated rides over several seeds.
    #[command(subcommand)]
    Bench(Bench),
    /// Clothoid (Euler spiral) tools.
    #[command(subcommand)]
    Clothoid(Clothoid),
    /// Eigenvalues of the Whipple-Carvallo benchmark bicycle against speed.
    Eigen(eigen::Args),
    /// One self-contained HTML report of an estimate (plots drawn as SVG, works offline).
    Report(report::Args),
    /// What a file holds (channels, rates, gaps, repairs) and which estimators can run on it.
    Inspect(inspect::Args),
    /// Shell completions, generated from the command line's definition.
    Completions(completions::CompletionArgs),
    /// Man pages, generated from the command line's definition.
    Man(completions::ManArgs),
}

#[derive(Subcommand, Debug)]
enum Estimate {
    /// Two-wheeler roll in real time from gyros and wheel speed (Boniolo et al.).
    Imu(estimate_imu::Args),
    /// Car road slope and bank by sliding-mode observers (Jaballah et al.).
    Car(estimate_car::Args),
    /// Cyclist roll and road-plane accelerations from a GPS ride file (Zignoli).
    Gps(estimate_gps::Args),
}

#[derive(Subcommand, Debug)]
enum Calibrate {
    /// Fit the warping function of the speed-based roll from steady circles.
    Warping(calibrate::Args),
}

#[derive(Subcommand, Debug)]
enum Bench {
    /// Every roll method and baseline on every motorcycle scenario.
    Imu(bench_imu::Args),
    /// Every slope/bank method on every car scenario.
    Car(bench_car::Args),
    /// GPS roll methods on the bicycle scenarios.
    Gps(bench_gps::Args),
    /// Every real recording under a data folder through every estimator.
    Real(bench_real::Args),
    /// The optimal-control solver against CasADi + IPOPT on the same problems.
    Ocp(bench_ocp::Args),
}

#[derive(Subcommand, Debug)]
enum Clothoid {
    /// The G1 Hermite clothoid joining two poses (Bertolazzi & Frego 2015).
    Fit(clothoid::Args),
}

/// Exit codes: 0 success, 1 the work failed (bad input, no convergence),
/// 2 the command line or the configuration file was wrong.
fn main() -> ExitCode {
    restore_sigpipe();
    let cli = match config::parse(std::env::args_os().collect()) {
        Ok(cli) => cli,
        Err(e) => {
            eprintln!("error: {e}");
            eprintln!("(fix the file, or run with --no-config to ignore it)");
            return ExitCode::from(2);
        }
    };
    let ui = progress::Ui { quiet: cli.quiet };
    let result = match cli.command {
        Command::Demo(a) => demo::run(a, ui),
        Command::Simulate(a) => simulate::run(a, ui),
        Command::Evaluate(a) => evaluate::run(a, ui),
        Command::Eigen(a) => eigen::run(a, ui),
        Command::Report(a) => report::run(a, ui),
        Command::Inspect(a) => inspect::run(a, ui),
        Command::Completions(a) => completions::completions(a),
        Command::Man(a) => completions::man(a),
        Command::Estimate(Estimate::Imu(a)) => estimate_imu::run(a, ui),
        Command::Estimate(Estimate::Car(a)) => estimate_car::run(a, ui),
        Command::Estimate(Estimate::Gps(a)) => estimate_gps::run(a, ui),
        Command::Calibrate(Calibrate::Warping(a)) => calibrate::run(a, ui),
        Command::Bench(Bench::Imu(a)) => bench_imu::run(a, ui),
        Command::Bench(Bench::Car(a)) => bench_car::run(a, ui),
        Command::Bench(Bench::Gps(a)) => bench_gps::run(a, ui),
        Command::Bench(Bench::Real(a)) => bench_real::run(a, ui),
        Command::Bench(Bench::Ocp(a)) => bench_ocp::run(a, ui),
        Command::Clothoid(Clothoid::Fit(a)) => clothoid::run(a, ui),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

/// `leanest eigen --json | head` must end quietly, like any Unix filter,
/// instead of panicking in `println!`: Rust ignores SIGPIPE by default, so a
/// closed pipe turns every later write into an error; restoring the default
/// action lets the kernel end the process when the reader goes away.
#[cfg(unix)]
fn restore_sigpipe() {
    // SAFETY: called first thing in main, before any thread exists; SIG_DFL
    // is a valid disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

#[cfg(not(unix))]
fn restore_sigpipe() {}

#[cfg(test)]
mod tests {
    /// clap checks its definition (ids named by `conflicts_with` and
    /// `requires` exist, no duplicates) only in debug builds at parse time;
    /// this runs the same checks in any build.
    #[test]
    fn the_command_line_definition_is_consistent() {
        use clap::CommandFactory;
        super::Cli::command().debug_assert();
    }
}
