//! Virtual sensors (being written).
