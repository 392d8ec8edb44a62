//! Column-mapping presets for real-world logs (phone sensor apps, data loggers).
