//! Whipple-Carvallo benchmark bicycle (being written).
