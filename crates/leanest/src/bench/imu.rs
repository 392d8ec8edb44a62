//! Benchmark: imu methods (being written).
