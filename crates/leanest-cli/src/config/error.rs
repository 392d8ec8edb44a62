//! What can be wrong with a configuration file, each error naming the file,
//! the table and the key, and saying what would be right.

use thiserror::Error;

/// An error loading or applying a `leanest.toml`.
#[derive(Debug, Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{file}: cannot read the configuration: {error}")]
    Io {
        /// File name.
        file: String,
        /// The operating system's error.
        #[source]
        error: std::io::Error,
    },

    /// The file is not valid TOML.
    #[error("{file}: not valid TOML: {message}")]
    Toml {
        /// File name.
        file: String,
        /// The parser's message (with line and column).
        message: String,
    },

    /// A key names neither an option nor a subcommand of its table's command.
    #[error(
        "{file}: [{table}] has unknown key `{key}`; valid keys: {}",
        if valid.is_empty() { "(none)".to_string() } else { valid.join(", ") }
    )]
    UnknownKey {
        /// File name.
        file: String,
        /// Table (`estimate.imu`; `top level` for the root).
        table: String,
        /// The key.
        key: String,
        /// Options and subcommand tables allowed there.
        valid: Vec<String>,
    },

    /// A value of the wrong TOML type (a table for an option, a string for
    /// a switch...).
    #[error("{file}: [{table}] {key}: expected {expected}, found {found}")]
    WrongType {
        /// File name.
        file: String,
        /// Table.
        table: String,
        /// The key.
        key: String,
        /// What the option takes.
        expected: &'static str,
        /// The TOML type found.
        found: &'static str,
    },

    /// The option's own parser refused the value (the same check as on the
    /// command line).
    #[error("{file}: [{table}] {setting}: {message}")]
    BadValue {
        /// File name.
        file: String,
        /// Table.
        table: String,
        /// The key and its value as written (`fc = "fast"`).
        setting: String,
        /// The option parser's message.
        message: String,
    },
}
