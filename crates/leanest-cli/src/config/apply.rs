//! Checking a configuration against a clap command tree, and turning the
//! tables of the selected subcommand into extra command-line arguments.
//!
//! Going through argv (rather than poking values into clap's matches) keeps
//! every rule of the command line in force for values from the file: value
//! parsers, possible values, conflicts, and the typed `Args` structs built
//! from them.

use std::ffi::OsString;

use clap::parser::ValueSource;
use clap::{Arg, ArgAction, ArgMatches, Command};
use toml::{Table, Value};

use super::conflicts::Skipped;
use super::error::ConfigError;

/// Where in the file we are: for error messages.
struct Place<'a> {
    file: &'a str,
    table: String,
}

impl<'a> Place<'a> {
    fn child(&self, name: &str) -> Place<'a> {
        let table = if self.table.is_empty() {
            name.to_string()
        } else {
            format!("{}.{name}", self.table)
        };
        Place {
            file: self.file,
            table,
        }
    }

    fn shown(&self) -> String {
        if self.table.is_empty() {
            "top level".to_string()
        } else {
            self.table.clone()
        }
    }
}

/// Options that choose the file itself: meaningless inside it.
const META_OPTIONS: [&str; 2] = ["config", "no-config"];

/// Arguments a config key may set: named options of `cmd` (positionals,
/// help/version flags and [`META_OPTIONS`] excluded).
fn settable(cmd: &Command) -> impl Iterator<Item = &Arg> {
    cmd.get_arguments().filter(|a| {
        a.get_long().is_some_and(|l| !META_OPTIONS.contains(&l))
            && !matches!(
                a.get_action(),
                ArgAction::Help | ArgAction::HelpShort | ArgAction::HelpLong | ArgAction::Version
            )
    })
}

/// Keys are long option names; `snake_case` is accepted for `kebab-case`,
/// and an option's aliases (old names kept for compatibility, such as
/// `balance_lag` for `lean_lead`) are accepted too.
fn find_arg<'c>(cmd: &'c Command, key: &str) -> Option<&'c Arg> {
    let key = key.replace('_', "-");
    settable(cmd).find(|a| {
        a.get_long() == Some(key.as_str())
            || a.get_all_aliases()
                .is_some_and(|aliases| aliases.contains(&key.as_str()))
    })
}

fn find_sub<'c>(cmd: &'c Command, key: &str) -> Option<&'c Command> {
    let key = key.replace('_', "-");
    cmd.get_subcommands()
        .find(|c| c.get_name() == key || c.get_all_aliases().any(|a| a == key))
}

fn valid_keys(cmd: &Command) -> Vec<String> {
    let mut keys: Vec<String> = settable(cmd)
        .filter_map(|a| a.get_long().map(str::to_string))
        .collect();
    keys.extend(
        cmd.get_subcommands()
            .filter(|c| c.get_name() != "help")
            .map(|c| format!("[{}]", c.get_name())),
    );
    keys
}

fn type_name(v: &Value) -> &'static str {
    v.type_str()
}

/// Check every key of `table` against `cmd`, recursively: names, TOML types
/// and each value through the option's own parser.
pub(super) fn validate(cmd: &Command, table: &Table, file: &str) -> Result<(), ConfigError> {
    validate_at(
        cmd,
        table,
        &Place {
            file,
            table: String::new(),
        },
    )
}

fn validate_at(cmd: &Command, table: &Table, place: &Place<'_>) -> Result<(), ConfigError> {
    for (key, value) in table {
        if let Some(arg) = find_arg(cmd, key) {
            to_tokens(arg, key, value, place)?;
        } else if let Some(sub) = find_sub(cmd, key) {
            let Value::Table(t) = value else {
                return Err(ConfigError::WrongType {
                    file: place.file.to_string(),
                    table: place.shown(),
                    key: key.clone(),
                    expected: "a table",
                    found: type_name(value),
                });
            };
            validate_at(sub, t, &place.child(sub.get_name()))?;
        } else {
            return Err(ConfigError::UnknownKey {
                file: place.file.to_string(),
                table: place.shown(),
                key: key.clone(),
                valid: valid_keys(cmd),
            });
        }
    }
    Ok(())
}

/// The command-line tokens that give `arg` the value `value`, after checking
/// the value as the command line would.
fn to_tokens(
    arg: &Arg,
    key: &str,
    value: &Value,
    place: &Place<'_>,
) -> Result<Vec<OsString>, ConfigError> {
    let long = format!("--{}", arg.get_long().unwrap_or(key));
    let wrong = |expected: &'static str| ConfigError::WrongType {
        file: place.file.to_string(),
        table: place.shown(),
        key: key.to_string(),
        expected,
        found: type_name(value),
    };
    match arg.get_action() {
        ArgAction::SetTrue | ArgAction::SetFalse => {
            let Value::Boolean(b) = value else {
                return Err(wrong("true or false"));
            };
            // The switch only moves away from its default; the other value
            // is the default itself.
            let on = matches!(arg.get_action(), ArgAction::SetTrue) == *b;
            Ok(if on { vec![long.into()] } else { Vec::new() })
        }
        ArgAction::Count => {
            let n = value
                .as_integer()
                .filter(|n| (0..=255).contains(n))
                .ok_or_else(|| wrong("a count from 0 to 255"))?;
            Ok((0..n).map(|_| OsString::from(&long)).collect())
        }
        action => {
            let many = matches!(action, ArgAction::Append)
                || arg.get_num_args().is_some_and(|r| r.max_values() > 1);
            let items: Vec<&Value> = match value {
                Value::Array(a) if many => a.iter().collect(),
                Value::Array(_) => return Err(wrong("a single value")),
                v => vec![v],
            };
            let mut texts = Vec::with_capacity(items.len());
            for item in items {
                let text = match item {
                    Value::String(s) => s.clone(),
                    Value::Integer(i) => i.to_string(),
                    Value::Float(f) => f.to_string(),
                    Value::Boolean(b) => b.to_string(),
                    _ => return Err(wrong("a string, a number or a boolean")),
                };
                check_value(arg, &text, key, item, place)?;
                texts.push(text);
            }
            let tokens = if matches!(action, ArgAction::Append) || texts.len() == 1 {
                // `--long=value` keeps a value starting with '-' a value.
                texts.iter().map(|t| format!("{long}={t}").into()).collect()
            } else {
                std::iter::once(long.into())
                    .chain(texts.into_iter().map(OsString::from))
                    .collect()
            };
            Ok(tokens)
        }
    }
}

/// Run `text` through `arg`'s value parser (possible values included), on a
/// one-option command: the option's links to others (requires, conflicts)
/// are the second parse's business.
fn check_value(
    arg: &Arg,
    text: &str,
    key: &str,
    item: &Value,
    place: &Place<'_>,
) -> Result<(), ConfigError> {
    let probe = Arg::new("value")
        .long("value")
        .action(ArgAction::Set)
        .num_args(1)
        .value_parser(arg.get_value_parser().clone());
    let cmd = Command::new("leanest")
        .no_binary_name(true)
        .disable_help_flag(true)
        .arg(probe);
    cmd.try_get_matches_from([format!("--value={text}")])
        .map(|_| ())
        .map_err(|e| {
            let long = format!("--{}", arg.get_long().unwrap_or(key));
            let message = e
                .render()
                .to_string()
                .replace("'--value <value>'", &long)
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty() && !l.starts_with("For more information"))
                .collect::<Vec<_>>()
                .join(" ");
            let message = message.trim_start_matches("error: ").to_string();
            ConfigError::BadValue {
                file: place.file.to_string(),
                table: place.shown(),
                setting: format!("{key} = {item}"),
                message,
            }
        })
}

/// What the file adds to a command line: the selected subcommand path
/// (`["estimate", "imu"]`) and, for each level (0: before the first
/// subcommand, 1: after it, ...), the tokens to insert there.
#[derive(Debug, Default, PartialEq)]
pub struct Additions {
    /// Names of the selected subcommands, outermost first.
    pub path: Vec<String>,
    /// Tokens per level; `levels.len() == path.len() + 1`.
    pub levels: Vec<Vec<OsString>>,
    /// File keys left out because clap refuses them beside what the command
    /// line gave (see [`Skipped`]); filled by `Config::apply_noting`.
    pub skipped: Vec<Skipped>,
}

/// One file key chosen for the command line.
#[derive(Debug)]
pub(super) struct Choice {
    id: String,
    depth: usize,
    tokens: Vec<OsString>,
    /// The key as written.
    pub(super) key: String,
    /// Its table, as shown in messages.
    pub(super) table: String,
}

/// The subcommand path selected in `matches` and the file keys that would
/// apply to it: for each table along the path (top level, `[estimate]`,
/// `[estimate.imu]`), every option the command line did not set; when a
/// global option is set at several depths, the deepest table wins.
pub(super) fn choose(
    root: &Command,
    matches: &ArgMatches,
    table: &Table,
    file: &str,
) -> Result<(Vec<String>, Vec<Choice>), ConfigError> {
    let mut path = Vec::new();
    let mut levels: Vec<(&Command, &ArgMatches, Option<&Table>, Place<'_>)> = vec![(
        root,
        matches,
        Some(table),
        Place {
            file,
            table: String::new(),
        },
    )];
    while let Some(&(cmd, m, t, ref place)) = levels.last() {
        let Some((name, sub_m)) = m.subcommand() else {
            break;
        };
        let Some(sub) = cmd.find_subcommand(name) else {
            break;
        };
        let sub_t = t.and_then(|t| {
            t.iter()
                .find(|(k, _)| find_sub(cmd, k).is_some_and(|c| c.get_name() == name))
                .and_then(|(_, v)| v.as_table())
        });
        let child = place.child(name);
        path.push(name.to_string());
        levels.push((sub, sub_m, sub_t, child));
    }
    // Globals propagate down: the leaf's matches see them wherever given.
    let leaf_m = levels.last().map_or(matches, |l| l.1);
    let mut chosen: Vec<Choice> = Vec::new();
    for (depth, (cmd, m, t, place)) in levels.iter().enumerate() {
        let Some(t) = t else { continue };
        for (key, value) in t.iter() {
            let Some(arg) = find_arg(cmd, key) else {
                continue;
            };
            let id = arg.get_id().as_str();
            if from_command_line(m, id) || (arg.is_global_set() && from_command_line(leaf_m, id)) {
                continue;
            }
            let tokens = to_tokens(arg, key, value, place)?;
            chosen.retain(|c| c.id != id);
            chosen.push(Choice {
                id: id.to_string(),
                depth,
                tokens,
                key: key.clone(),
                table: place.shown(),
            });
        }
    }
    Ok((path, chosen))
}

pub(super) fn collect(path: Vec<String>, chosen: &[&Choice], skipped: Vec<Skipped>) -> Additions {
    let mut levels = vec![Vec::new(); path.len() + 1];
    for c in chosen {
        levels[c.depth].extend(c.tokens.iter().cloned());
    }
    Additions {
        path,
        levels,
        skipped,
    }
}

/// The tokens the file adds for the subcommand selected in `matches`:
/// every applicable key, whatever the command line says about its links
/// to other options (see `conflicts::additions_for` for the filtered set).
pub(super) fn additions(
    root: &Command,
    matches: &ArgMatches,
    table: &Table,
    file: &str,
) -> Result<Additions, ConfigError> {
    let (path, chosen) = choose(root, matches, table, file)?;
    Ok(collect(
        path,
        &chosen.iter().collect::<Vec<_>>(),
        Vec::new(),
    ))
}

/// True when the command line (or an environment variable) gave `id`:
/// those win over the file.
fn from_command_line(m: &ArgMatches, id: &str) -> bool {
    matches!(
        m.value_source(id),
        Some(ValueSource::CommandLine) | Some(ValueSource::EnvVariable)
    )
}

/// `argv` with each level's tokens inserted right after the token that
/// selects that level (the program name for level 0). A subcommand name is
/// looked for from where the previous one was found; `None` when one is
/// missing (an alias, say), so the caller can report it.
pub(super) fn splice(argv: &[OsString], adds: &Additions) -> Option<Vec<OsString>> {
    let mut cuts = Vec::with_capacity(adds.levels.len());
    cuts.push(usize::from(!argv.is_empty()));
    let mut from = cuts[0];
    for name in &adds.path {
        let at = from + argv[from..].iter().position(|a| a == name.as_str())?;
        cuts.push(at + 1);
        from = at + 1;
    }
    let mut out = Vec::with_capacity(argv.len() + adds.levels.iter().map(Vec::len).sum::<usize>());
    let mut prev = 0;
    for (cut, tokens) in cuts.iter().zip(&adds.levels) {
        out.extend_from_slice(&argv[prev..*cut]);
        out.extend(tokens.iter().cloned());
        prev = *cut;
    }
    out.extend_from_slice(&argv[prev..]);
    Some(out)
}
