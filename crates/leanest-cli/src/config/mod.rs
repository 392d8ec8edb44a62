//! The `leanest.toml` configuration file: defaults per command, command-line flags taking precedence.
//!
//! One table per command, named by its subcommand path; each key is the long
//! name of one of that command's options (`snake_case` accepted for
//! `kebab-case`), with the value it would take on the command line:
//!
//! ```toml
//! # leanest.toml
//! quiet = true            # top level: global options
//!
//! [estimate.imu]
//! method = "blend"        # same as --method blend
//! fc = 0.2                # numbers as TOML numbers or strings
//!
//! [bench.imu]
//! seeds = 5
//! ```
//!
//! Switches take `true`/`false`, counted flags an integer, options that
//! repeat an array. Positional arguments (input files) are not settable.
//!
//! **Where**: `--config FILE` if given (it must exist), else `./leanest.toml`,
//! else `$XDG_CONFIG_HOME/leanest/config.toml` (or
//! `~/.config/leanest/config.toml`); no file at all changes nothing.
//!
//! **Precedence**: command line (and environment variables) > file >
//! built-in defaults. A global option set at several depths takes the
//! deepest table's value.
//!
//! **Checks**: the whole file is checked against the command line's
//! definition before anything runs, so a typo in a table you are not using
//! is still reported: an unknown key names the file, the table and the key
//! and lists the valid ones; a wrong type or a value the option refuses is
//! reported the same way.

mod apply;
mod conflicts;
mod error;

use std::ffi::OsString;
use std::path::{Path, PathBuf};

pub use apply::Additions;
pub use conflicts::Skipped;
pub use error::ConfigError;

/// File name looked for in the working directory.
pub const LOCAL_FILE: &str = "leanest.toml";

/// A loaded configuration file.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    file: String,
    table: toml::Table,
}

impl Config {
    /// Parse `text`; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, ConfigError> {
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| ConfigError::Toml {
                file: file.to_string(),
                message: e.to_string().trim_end().to_string(),
            })?;
        Ok(Self {
            file: file.to_string(),
            table,
        })
    }

    /// Read and parse the file at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ConfigError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| ConfigError::Io {
            file: file.clone(),
            error,
        })?;
        Self::parse(&text, &file)
    }

    /// The file to use: `explicit` if given, else the first of
    /// [`Config::search_paths`] that exists; `Ok(None)` when there is none.
    pub fn find(explicit: Option<&Path>) -> Result<Option<Self>, ConfigError> {
        if let Some(p) = explicit {
            return Self::load(p).map(Some);
        }
        match Self::search_paths().into_iter().find(|p| p.is_file()) {
            Some(p) => Self::load(p).map(Some),
            None => Ok(None),
        }
    }

    /// Where a configuration is looked for, first match wins:
    /// `./leanest.toml`, then `$XDG_CONFIG_HOME/leanest/config.toml` (an
    /// empty or relative value ignored, as the XDG spec says), else
    /// `$HOME/.config/leanest/config.toml`.
    pub fn search_paths() -> Vec<PathBuf> {
        let mut paths = vec![PathBuf::from(LOCAL_FILE)];
        let xdg = std::env::var_os("XDG_CONFIG_HOME")
            .map(PathBuf::from)
            .filter(|p| p.is_absolute());
        let base = xdg.or_else(|| {
            std::env::var_os("HOME")
                .filter(|h| !h.is_empty())
                .map(|h| PathBuf::from(h).join(".config"))
        });
        if let Some(base) = base {
            paths.push(base.join("leanest").join("config.toml"));
        }
        paths
    }

    /// Name of the file, as used in errors.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The parsed tables.
    pub fn table(&self) -> &toml::Table {
        &self.table
    }

    /// Check every key of the file against the command line `cmd`: names,
    /// types and values (each through its option's own parser).
    pub fn validate(&self, cmd: &clap::Command) -> Result<(), ConfigError> {
        let mut cmd = cmd.clone();
        cmd.build();
        apply::validate(&cmd, &self.table, &self.file)
    }

    /// What the file adds for the subcommand that `matches` (a parse of
    /// `cmd`) selected, leaving out every option the command line gave.
    pub fn additions(
        &self,
        cmd: &clap::Command,
        matches: &clap::ArgMatches,
    ) -> Result<Additions, ConfigError> {
        let mut cmd = cmd.clone();
        cmd.build();
        apply::validate(&cmd, &self.table, &self.file)?;
        apply::additions(&cmd, matches, &self.table, &self.file)
    }

    /// `argv` with the file's values inserted: parse the result again to get
    /// flags over file over defaults. `matches` is a first parse of `argv`
    /// by `cmd`. Errors when the file is invalid. When a selected
    /// subcommand cannot be found in `argv` by its name (it was given by an
    /// alias), `argv` comes back unchanged.
    ///
    /// A key clap would refuse beside the command line (its option
    /// conflicts with a flag given, or requires one nobody gives) is left
    /// out, and a `note:` line saying so goes to stderr unless a `quiet`
    /// switch is on (on the command line or in the file);
    /// [`Config::apply_noting`] returns the notes instead.
    pub fn apply(
        &self,
        cmd: &clap::Command,
        matches: &clap::ArgMatches,
        argv: &[OsString],
    ) -> Result<Vec<OsString>, ConfigError> {
        let (out, skipped) = self.apply_noting(cmd, matches, argv)?;
        let on = |m: &clap::ArgMatches| matches!(m.try_get_one::<bool>("quiet"), Ok(Some(true)));
        // `quiet = true` in the file silences the notes too: ask the parse
        // of the argv the file completed.
        let quiet = on(matches)
            || (!skipped.is_empty()
                && cmd.clone().try_get_matches_from(&out).is_ok_and(|m| on(&m)));
        if !quiet {
            for s in &skipped {
                eprintln!("note: {s}");
            }
        }
        Ok(out)
    }

    /// [`Config::apply`], returning the keys it left out instead of
    /// printing them.
    pub fn apply_noting(
        &self,
        cmd: &clap::Command,
        matches: &clap::ArgMatches,
        argv: &[OsString],
    ) -> Result<(Vec<OsString>, Vec<Skipped>), ConfigError> {
        let mut cmd = cmd.clone();
        cmd.build();
        apply::validate(&cmd, &self.table, &self.file)?;
        let adds = conflicts::additions_for(&cmd, matches, argv, &self.table, &self.file)?;
        let out = apply::splice(argv, &adds).unwrap_or_else(|| argv.to_vec());
        Ok((out, adds.skipped))
    }
}
