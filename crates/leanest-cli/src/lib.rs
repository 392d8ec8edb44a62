//! # leanest-cli
//!
//! The `leanest` command line's library part: the configuration file
//! ([`config`]), which fills clap's defaults. The binary itself is
//! `src/bin/leanest`.
//!
//! ```
//! use leanest_cli::config::Config;
//!
//! let config = Config::parse("[estimate.imu]\nfc = 0.2\n", "leanest.toml").unwrap();
//! assert_eq!(config.file(), "leanest.toml");
//! assert!(config.table()["estimate"]["imu"]["fc"].as_float() == Some(0.2));
//! ```
#![warn(missing_docs)]

pub mod config;
