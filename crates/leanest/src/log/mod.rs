//! Canonical log I/O (being written).
