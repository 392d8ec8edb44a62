//! Parsing the command line with `leanest.toml` underneath: flags over the
//! file over clap's defaults (see [`leanest_cli::config`] for the file).

use std::ffi::OsString;
use std::path::PathBuf;

use clap::{CommandFactory, FromArgMatches};
use leanest_cli::config::{Config, ConfigError};

use crate::Cli;

/// Parse `argv` (program name first). Command-line mistakes exit through
/// clap as usual (code 2, help and version printed); a bad configuration
/// file is returned for the caller to report.
pub fn parse(argv: Vec<OsString>) -> Result<Cli, Box<ConfigError>> {
    let cmd = Cli::command();
    let matches = cmd
        .clone()
        .try_get_matches_from(&argv)
        .unwrap_or_else(|e| e.exit());
    let config = if matches.get_flag("no_config") {
        None
    } else {
        Config::find(matches.get_one::<PathBuf>("config").map(PathBuf::as_path))
            .map_err(Box::new)?
    };
    let matches = match config {
        None => matches,
        Some(config) => {
            let argv = config.apply(&cmd, &matches, &argv).map_err(Box::new)?;
            cmd.try_get_matches_from(argv).unwrap_or_else(|e| {
                // The command line alone parsed, so the file's values are what
                // clap refuses (an option that conflicts with a flag given, or
                // one that needs another): say which file, or the user is left
                // looking for an option they never typed.
                eprintln!(
                    "note: option defaults from {} were applied to this command line; \
                     remove the clashing key or run with --no-config",
                    config.file()
                );
                e.exit()
            })
        }
    };
    Ok(Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit()))
}
