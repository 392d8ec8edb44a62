//! The `leanest.toml` configuration file: defaults per command, command-line flags taking precedence.
