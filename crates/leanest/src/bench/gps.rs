//! Benchmark: gps methods (being written).
