//! Human-readable text of a [`PresetReport`] (the CLI prints it) and the
//! GNSS-speed stand-in for wheel speed.

use super::{PresetError, PresetReport};
use crate::log::Log;
use std::fmt;

impl fmt::Display for PresetReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "preset {}: {}", self.preset, self.sources.join(", "))?;
        writeln!(
            f,
            "  time base: {} (t = 0 at {:.6} s of its clock)",
            self.time_base, self.t0
        )?;
        writeln!(f, "  accelerometer: {}", self.accelerometer)?;
        for s in &self.sensors {
            write!(
                f,
                "  {:<13} {:>7} samples at {:>6.2} Hz",
                s.sensor, s.samples, s.rate_hz
            )?;
            if s.dropped > 0 {
                write!(f, ", {} dropped (time repeated or went back)", s.dropped)?;
            }
            if s.invalid > 0 {
                write!(f, ", {} values marked invalid", s.invalid)?;
            }
            writeln!(f)?;
        }
        if self.gaps.is_empty() {
            writeln!(f, "  gaps: none longer than 5 median steps")?;
        } else {
            writeln!(f, "  gaps: {}", self.gaps.len())?;
            for g in self.gaps.iter().take(10) {
                writeln!(
                    f,
                    "    {}: {:.3} s after t = {:.3} s",
                    g.sensor, g.seconds, g.after_t
                )?;
            }
        }
        let m = &self.mount_estimate;
        writeln!(
            f,
            "  mounting ({}): body x,y,z = phone {} within {:.1} deg",
            if m.given { "given" } else { "estimated" },
            m.nearest_axes,
            m.off_axis_deg
        )?;
        for (axis, r) in ["x (forward)", "y (right)  ", "z (down)   "]
            .iter()
            .zip(&self.mount.rows)
        {
            writeln!(
                f,
                "    body {axis} = phone [{:+.3}, {:+.3}, {:+.3}]",
                r[0], r[1], r[2]
            )?;
        }
        if let Some(r) = m.roll_axis_ratio {
            writeln!(f, "    roll-axis variance ratio {r:.1} (clear axis: > 2)")?;
        }
        if let Some(c) = m.forward_check_deg {
            writeln!(
                f,
                "    forward from acceleration alone differs by {c:.1} deg"
            )?;
        }
        if let Some(c) = m.yaw_course_correlation {
            writeln!(
                f,
                "    yaw rate vs GNSS course rate correlation {c:+.2} (must be > 0)"
            )?;
        }
        for n in &self.notes {
            writeln!(f, "  note: {n}")?;
        }
        Ok(())
    }
}

/// Without a wheel-speed column, copy `gnss_speed` into `speed` so the
/// speed-based methods can run; true when it did. GNSS speed is ground
/// speed, a little below wheel speed in a lean and lagging it by the
/// receiver's filter, so the speed-based roll inherits that lag.
pub fn gnss_speed_as_wheel_speed(log: &mut Log) -> Result<bool, PresetError> {
    if log.has("speed") {
        return Ok(false);
    }
    let Some(v) = log.column("gnss_speed").map(<[f64]>::to_vec) else {
        return Ok(false);
    };
    log.push_column("speed", v)?;
    Ok(true)
}
