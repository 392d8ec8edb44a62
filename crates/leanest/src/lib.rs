//! # leanest
#![warn(missing_docs)]
