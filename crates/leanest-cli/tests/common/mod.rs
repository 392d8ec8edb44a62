//! Helpers shared by several test files (each test binary uses a part).
#![allow(dead_code, reason = "each test binary uses only some helpers")]

pub mod ride;
