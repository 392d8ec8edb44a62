//! What can be wrong when loading a foreign log through a preset, each error
//! saying which file, line and column, and what to do.

use thiserror::Error;

/// An error loading a foreign log through a preset.
#[derive(Debug, Error)]
pub enum PresetError {
    /// The preset name is not one we know.
    #[error("unknown preset '{name}': choose one of {known}")]
    UnknownPreset {
        /// The name given.
        name: String,
        /// The known names, comma separated.
        known: String,
    },
    /// The preset needs a different number or kind of input paths.
    #[error("preset {preset}: {reason}")]
    Inputs {
        /// Preset name.
        preset: &'static str,
        /// What was expected.
        reason: String,
    },
    /// A file could not be read.
    #[error("{file}: cannot read: {error}")]
    Io {
        /// File name.
        file: String,
        /// The operating system's error.
        #[source]
        error: std::io::Error,
    },
    /// The csv parser rejected the file.
    #[error("{file}, line {line}: not a readable CSV: {message}")]
    Csv {
        /// File name.
        file: String,
        /// Line where the parser stopped (1 = header).
        line: u64,
        /// The parser's message.
        message: String,
    },
    /// A column the preset needs is not in the header.
    #[error("{file}: no column '{column}' in the header; {hint}")]
    MissingColumn {
        /// File name.
        file: String,
        /// The column looked for.
        column: String,
        /// What to do about it.
        hint: String,
    },
    /// A cell that should hold a number does not.
    #[error(
        "{file}, line {line}, column '{column}': '{text}' is not a number; fix or blank the cell"
    )]
    Number {
        /// File name.
        file: String,
        /// Line number (1 = header).
        line: u64,
        /// Column name.
        column: String,
        /// The cell's text.
        text: String,
    },
    /// A NumPy array file that is cut off, corrupt or of a kind not read.
    #[error("{file}: not a readable .npy array: {reason}")]
    Npy {
        /// File name.
        file: String,
        /// What is wrong.
        #[source]
        reason: super::npy::NpyError,
    },
    /// A pose stream from which no road reference can be derived.
    #[error("{file}: no road reference from the poses: {reason}")]
    PoseReference {
        /// The pose directory.
        file: String,
        /// What is wrong.
        #[source]
        reason: super::pose_reference::ReferenceError,
    },
    /// A sensor the estimators need has no samples at all.
    #[error("{file}: no {sensor} samples; {hint}")]
    NoSamples {
        /// File name.
        file: String,
        /// The sensor.
        sensor: &'static str,
        /// What to do.
        hint: String,
    },
    /// The phone-to-body mounting could not be estimated from the data.
    #[error("{file}: cannot estimate the phone mounting: {reason}; give it with --mount (e.g. --mount=-y,-x,-z)")]
    Mount {
        /// File name.
        file: String,
        /// Why not.
        reason: String,
    },
    /// A `--mount` text that does not name a rotation.
    #[error("--mount '{text}': {reason}; give three signed phone axes for body x (forward), y (right), z (down), e.g. -y,-x,-z")]
    MountSpec {
        /// The text given.
        text: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The joined log broke an invariant of the canonical log.
    #[error(transparent)]
    Log(#[from] crate::log::LogError),
}
