//! Benchmark: car methods (being written).
