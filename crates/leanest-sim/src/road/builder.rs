//! Building a road (and the rider's speed plan on it) element by element.

use super::{Profile, Road};

/// A road plus what the rider means to do on it: target speeds and stops.
#[derive(Debug, Clone)]
pub struct Course {
    /// The road.
    pub road: Road,
    /// Target cruising speed from each `s` on, m/s: `(s, v)` in increasing `s`.
    pub speed_targets: Vec<(f64, f64)>,
    /// Stops: `(s, dwell seconds)` in increasing `s`.
    pub stops: Vec<(f64, f64)>,
}

impl Course {
    /// Target cruising speed at `s`.
    pub fn target_speed(&self, s: f64) -> f64 {
        let i = self.speed_targets.partition_point(|&(ks, _)| ks <= s);
        self.speed_targets[i.saturating_sub(1)].1
    }
}

/// Element-by-element road builder. Turns get clothoid transitions (linear
/// curvature ramps); grade changes ramp linearly over a given distance and run
/// in parallel with the horizontal elements.
#[derive(Debug, Clone)]
pub struct RoadBuilder {
    s: f64,
    heading0: f64,
    curvature: Vec<(f64, f64)>,
    slope: Vec<(f64, f64)>,
    bank: Vec<(f64, f64)>,
    speed_targets: Vec<(f64, f64)>,
    stops: Vec<(f64, f64)>,
}

impl RoadBuilder {
    /// Start at the origin heading `heading0_deg` (clockwise from north) at
    /// target speed `speed` m/s.
    pub fn new(heading0_deg: f64, speed: f64) -> Self {
        RoadBuilder {
            s: 0.0,
            heading0: heading0_deg.to_radians(),
            curvature: vec![(0.0, 0.0)],
            slope: vec![(0.0, 0.0)],
            bank: vec![(0.0, 0.0)],
            speed_targets: vec![(0.0, speed)],
            stops: Vec::new(),
        }
    }

    /// Current arc length, m.
    pub fn position(&self) -> f64 {
        self.s
    }

    /// Target cruising speed from here on, m/s.
    pub fn speed(mut self, v: f64) -> Self {
        if let Some(last) = self.speed_targets.last_mut().filter(|l| l.0 == self.s) {
            last.1 = v;
        } else {
            self.speed_targets.push((self.s, v));
        }
        self
    }

    /// Straight of `length` m.
    pub fn straight(mut self, length: f64) -> Self {
        self.s += length.max(0.0);
        self.curvature.push((self.s, 0.0));
        self
    }

    /// Turn of `radius` m through `angle_deg` (positive right, negative left)
    /// with clothoid transitions of `transition` m at entry and exit (shortened
    /// if the turn is too short for them).
    pub fn turn(self, radius: f64, angle_deg: f64, transition: f64) -> Self {
        self.turn_banked(radius, angle_deg, transition, 0.0)
    }

    /// [`turn`](Self::turn) on a road banked by `bank_deg` into the turn (the
    /// inside lower), the bank ramping in and out with the curvature.
    pub fn turn_banked(
        mut self,
        radius: f64,
        angle_deg: f64,
        transition: f64,
        bank_deg: f64,
    ) -> Self {
        let k = angle_deg.signum() / radius.max(1e-3);
        let arc = angle_deg.to_radians().abs() * radius;
        let lt = transition.clamp(0.0, arc);
        let lc = arc - lt;
        let chi = bank_deg.to_radians().abs() * angle_deg.signum();
        let s0 = self.s;
        for (ds, kv, bv) in [(lt, k, chi), (lc, k, chi), (lt, 0.0, 0.0)] {
            self.s += ds;
            self.curvature.push((self.s, kv));
            if chi != 0.0 {
                self.bank.push((self.s, bv));
            }
        }
        if chi != 0.0 {
            // Anchor the bank ramp at the turn's entry.
            let at = self.bank.len() - 3;
            self.bank.insert(at, (s0, 0.0));
        }
        self
    }

    /// Change the grade to `percent` % (rise over horizontal run x 100),
    /// ramping smoothly (smoothstep in angle, a vertical curve) over the next
    /// `over` m.
    pub fn grade(mut self, percent: f64, over: f64) -> Self {
        let last = self.slope.last().copied().unwrap_or((0.0, 0.0));
        let start = self.s.max(last.0);
        self.slope.push((start, last.1));
        self.slope
            .push((start + over.max(0.0), (percent / 100.0).atan()));
        self
    }

    /// Stop here for `dwell` seconds (traffic light, junction).
    pub fn stop(mut self, dwell: f64) -> Self {
        self.stops.push((self.s, dwell.max(0.0)));
        self
    }

    /// The finished course.
    pub fn build(self) -> Course {
        let length = self.s;
        Course {
            road: Road::new(
                Profile::new(self.curvature),
                Profile::smooth(self.slope),
                Profile::new(self.bank),
                self.heading0,
                length,
            ),
            speed_targets: self.speed_targets,
            stops: self.stops,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turn_turns_through_its_angle() {
        let c = RoadBuilder::new(0.0, 10.0)
            .straight(50.0)
            .turn(40.0, 90.0, 20.0)
            .straight(10.0)
            .build();
        let turned = c.road.heading(c.road.length()) - c.road.heading(0.0);
        assert!((turned - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let left = RoadBuilder::new(0.0, 10.0)
            .turn_banked(30.0, -180.0, 15.0, 6.0)
            .build();
        let turned = left.road.heading(left.road.length());
        assert!((turned + std::f64::consts::PI).abs() < 1e-12);
        // Banked into a left turn: left side low = negative bank.
        assert!((left.road.bank(left.road.length() / 2.0) + 6f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn grade_ramps_to_its_angle() {
        let c = RoadBuilder::new(0.0, 10.0)
            .straight(100.0)
            .grade(8.0, 50.0)
            .straight(200.0)
            .build();
        assert_eq!(c.road.slope(50.0), 0.0);
        assert!((c.road.slope(200.0) - 0.08f64.atan()).abs() < 1e-15);
        assert!((c.road.slope(125.0) - 0.5 * 0.08f64.atan()).abs() < 1e-15);
        assert_eq!(c.road.slope_rate(100.0), 0.0);
    }
}
