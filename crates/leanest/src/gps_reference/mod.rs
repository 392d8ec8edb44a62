//! Scoring a GPS roll estimate against the IMU roll of the same ride (the phone validation path).
