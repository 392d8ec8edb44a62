//! File keys clap would refuse beside the command line: left out, each
//! with a note, so a `leanest.toml` default never breaks a command line
//! that is valid on its own.

use std::ffi::OsString;

use clap::error::ErrorKind;
use clap::{ArgMatches, Command};
use toml::Table;

use super::apply::{choose, collect, splice, Additions, Choice};
use super::error::ConfigError;

/// A file key left out of the command line, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// The configuration file.
    pub file: String,
    /// Its table (`estimate.imu`, `top level`).
    pub table: String,
    /// The key as written in the file.
    pub key: String,
    /// Clap's reason, one line (`the argument '--preset <NAME>' cannot be
    /// used with '--mapping <FILE>'`).
    pub reason: String,
}

impl std::fmt::Display for Skipped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: [{}] {} not applied: {}",
            self.file, self.table, self.key, self.reason
        )
    }
}

/// Clap's one-line reason for refusing `argv`, with its kind; `None` when
/// it parses.
fn refusal(root: &Command, argv: &[OsString]) -> Option<(ErrorKind, String)> {
    let e = root.clone().try_get_matches_from(argv).err()?;
    let text = e.render().to_string();
    // The message and its details (a list of missing options), without the
    // usage and help lines that follow.
    let line = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
        .trim_start_matches("error: ")
        .to_string();
    Some((e.kind(), line))
}

/// The file's additions (`apply::additions`) without the keys clap would refuse beside `argv` (the
/// command line `matches` came from), each recorded in
/// [`Additions::skipped`]:
///
/// - a key whose option conflicts with one the command line gave
///   (`conflicts_with`, groups included): the user's flag wins, as a flag
///   wins over the same key;
/// - a key whose option `requires` another that neither the command line
///   nor the rest of the file gives.
///
/// Clap itself is asked, by parsing `argv` with the key's tokens added,
/// rather than reading the links off the definition
/// (`Command::get_arg_conflicts_with` panics on an id it does not know,
/// has no counterpart for `requires`, and misses the rules of groups).
/// Keys that clash only with each other are kept: the final parse reports
/// that mistake in the file.
pub(super) fn additions_for(
    root: &Command,
    matches: &ArgMatches,
    argv: &[OsString],
    table: &Table,
    file: &str,
) -> Result<Additions, ConfigError> {
    let (path, chosen) = choose(root, matches, table, file)?;
    let with = |keys: &[&Choice]| -> Option<Vec<OsString>> {
        splice(argv, &collect(path.clone(), keys, Vec::new()))
    };
    let skip = |c: &Choice, reason: String| Skipped {
        file: file.to_string(),
        table: c.table.clone(),
        key: c.key.clone(),
        reason,
    };
    let mut kept: Vec<&Choice> = Vec::new();
    let mut needy: Vec<&Choice> = Vec::new();
    let mut skipped = Vec::new();
    for c in &chosen {
        // A subcommand given by an alias cannot be spliced: nothing to test.
        let Some(trial) = with(&[c]) else {
            kept.push(c);
            continue;
        };
        match refusal(root, &trial) {
            Some((ErrorKind::ArgumentConflict, why)) => skipped.push(skip(c, why)),
            Some((ErrorKind::MissingRequiredArgument, _)) => needy.push(c),
            _ => kept.push(c),
        }
    }
    if !needy.is_empty() {
        let all: Vec<&Choice> = kept.iter().chain(&needy).copied().collect();
        let together = with(&all).and_then(|a| refusal(root, &a));
        if matches!(together, Some((ErrorKind::MissingRequiredArgument, _))) {
            for c in needy {
                let mut keys = kept.clone();
                keys.push(c);
                match with(&keys).and_then(|a| refusal(root, &a)) {
                    Some((ErrorKind::MissingRequiredArgument, why)) => skipped.push(skip(
                        c,
                        format!("it needs an option neither the command line nor the file gives ({why})"),
                    )),
                    _ => kept.push(c),
                }
            }
        } else {
            kept.extend(needy);
        }
    }
    // Keep the file's order: the deepest table's value of a global still
    // comes last.
    kept.sort_by_key(|k| chosen.iter().position(|c| std::ptr::eq(c, *k)));
    Ok(collect(path, &kept, skipped))
}
