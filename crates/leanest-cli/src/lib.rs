//! # leanest-cli
//!
//! The `leanest` command line's library part: the configuration file
//! ([`config`]), which fills clap's defaults. The binary itself is
//! `src/bin/leanest`.
#![warn(missing_docs)]

pub mod config;
