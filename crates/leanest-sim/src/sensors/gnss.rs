//! GNSS receiver: delayed, noisy position and velocity of the antenna.
//!
//! **Antenna.** At lever arm `r` (body FRD) the antenna sits at `p + R r` and
//! moves at `v + R (omega x r)`; a leaning two-wheeler's antenna swings
//! sideways, which is real and part of what a GNSS-only method sees.
//!
//! **Timing.** Fixes fall on `t_k = k / rate` from t = 0: a fix is issued at
//! the first read with `t >= t_k - fine_dt/2` (so the output rate should be a
//! multiple of the GNSS rate for fixes to land exactly on `t_k`). A fix read
//! at `t` describes the antenna at `t - latency`, taken from a ring of the
//! past fine steps (the nearest one, within `fine_dt/2`); a fix whose
//! delayed instant predates the ride's first step is skipped (`None`), as a
//! receiver still acquiring.
//!
//! **Errors.** Horizontal, per axis: a first-order Gauss-Markov
//! ([`GaussMarkov`], sigma `horizontal_sigma`, time constant
//! `horizontal_tau`, stepped at each fix) plus white `horizontal_white`;
//! vertical: Gauss-Markov (`vertical_sigma`, `vertical_tau`). Velocity: white
//! `speed_sigma` on north and east. Reported
//!
//! ```text
//! lat, lon   = geodetic(n + e_n, e + e_e, d)            (WGS84, LocalNed)
//! alt        = alt_0 - d - e_d
//! gnss_speed = sqrt(vn'^2 + ve'^2),   course = atan2(ve', vn')
//! ```
//!
//! `alt` is measured from the origin's tangent plane, not the ellipsoid: the
//! simulated world is that plane, so a level road reads a constant altitude
//! (an ellipsoidal height would rise by `s^2 / 2R`, 0.8 m after 3.2 km).
//! Below `min_course_speed` the course is meaningless (the noise dominates
//! the velocity), so the last valid course is repeated (0 before the first).
//!
//! **Receiver smoothing** (`smoothing_alpha < 1`, a bike computer): the noisy
//! horizontal positions go through an alpha-beta tracker, per axis,
//!
//! ```text
//! x_p = x + u T,   r = z - x_p,   x = x_p + alpha r,   u = u + beta r / T
//! ```
//!
//! (`T` the fix interval, `beta = alpha^2 / (2 - alpha)`, started on the first
//! fix at rest), and `lat`/`lon` report `x`. With `doppler = false`
//! `gnss_speed` and `course` are NaN (a positions-only log).

use super::config::{GnssConfig, MountConfig};
use super::noise::{normal, stream, GaussMarkov};
use crate::truth::TruthSample;
use leanest_core::geodesy::{Geodetic, LocalNed};
use leanest_core::kinematics::{body_to_world, wrap_pi, Body, Ned};
use rand_chacha::ChaCha8Rng;

const ID: u32 = 9;

/// One GNSS fix.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GnssFix {
    /// Latitude, deg (WGS84).
    pub lat: f64,
    /// Longitude, deg (WGS84).
    pub lon: f64,
    /// Altitude, m (see module docs).
    pub alt: f64,
    /// Horizontal ground speed, m/s.
    pub gnss_speed: f64,
    /// Course over ground, rad in (-pi, pi], clockwise from north.
    pub course: f64,
}

/// A past antenna state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Past {
    t: f64,
    pos: Ned,
    vel: Ned,
}

/// The GNSS receiver (see module docs).
#[derive(Debug, Clone)]
pub struct Gnss {
    cfg: GnssConfig,
    errors: bool,
    lever_arm: Body,
    plane: LocalNed,
    dt: f64,
    ring: Vec<Past>,
    head: usize,
    len: usize,
    next_fix: u64,
    last_fix_t: Option<f64>,
    last_course: f64,
    err_n: GaussMarkov,
    err_e: GaussMarkov,
    err_d: GaussMarkov,
    white: ChaCha8Rng,
    /// Alpha-beta tracker state: position and rate, north and east.
    track: Option<[f64; 4]>,
}

fn antenna(truth: &TruthSample, r: Body) -> Past {
    let off = body_to_world(truth.att, r);
    let w = truth.omega;
    let wxr = Body {
        x: w.y * r.z - w.z * r.y,
        y: w.z * r.x - w.x * r.z,
        z: w.x * r.y - w.y * r.x,
    };
    let dv = body_to_world(truth.att, wxr);
    Past {
        t: truth.t,
        pos: Ned {
            n: truth.pos.n + off.n,
            e: truth.pos.e + off.e,
            d: truth.pos.d + off.d,
        },
        vel: Ned {
            n: truth.vel.n + dv.n,
            e: truth.vel.e + dv.e,
            d: truth.vel.d + dv.d,
        },
    }
}

impl Gnss {
    /// A receiver stepped every `fine_dt` s, reporting in WGS84 around `origin`.
    pub fn new(
        cfg: &GnssConfig,
        mount: &MountConfig,
        errors: bool,
        seed: u64,
        fine_dt: f64,
        origin: Geodetic,
    ) -> Self {
        let (hs, vs) = if errors {
            (cfg.horizontal_sigma, cfg.vertical_sigma)
        } else {
            (0.0, 0.0)
        };
        let ring_len = (cfg.latency / fine_dt).ceil() as usize + 2;
        Gnss {
            cfg: *cfg,
            errors,
            lever_arm: Body::from_array(mount.gnss_lever_arm),
            plane: LocalNed::new(origin),
            dt: fine_dt,
            ring: vec![Past::default(); ring_len],
            head: 0,
            len: 0,
            next_fix: 0,
            last_fix_t: None,
            last_course: 0.0,
            err_n: GaussMarkov::new(stream(seed, ID, 0), hs, cfg.horizontal_tau),
            err_e: GaussMarkov::new(stream(seed, ID, 1), hs, cfg.horizontal_tau),
            err_d: GaussMarkov::new(stream(seed, ID, 2), vs, cfg.vertical_tau),
            white: stream(seed, ID, 3),
            track: None,
        }
    }

    /// Record the antenna state at the end of one fine step.
    pub fn step(&mut self, truth: &TruthSample) {
        self.head = (self.head + 1) % self.ring.len();
        self.ring[self.head] = antenna(truth, self.lever_arm);
        self.len = (self.len + 1).min(self.ring.len());
    }

    /// The recorded state nearest to `t`, if one lies within half a step.
    fn past(&self, t: f64) -> Option<Past> {
        let n = self.ring.len();
        (0..self.len)
            .map(|k| self.ring[(self.head + n - k) % n])
            .filter(|p| (p.t - t).abs() <= 0.5 * self.dt * (1.0 + 1e-9))
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
    }

    fn white(&mut self, sigma: f64) -> f64 {
        if self.errors && sigma > 0.0 {
            sigma * normal(&mut self.white)
        } else {
            0.0
        }
    }

    /// The fix due at `truth.t`, if any (see module docs).
    pub fn read(&mut self, truth: &TruthSample) -> Option<GnssFix> {
        // Index of the last fix instant at or before t (within half a step).
        let due = ((truth.t + 0.5 * self.dt) * self.cfg.rate).floor();
        if !(due.is_finite() && due >= 0.0) || (due as u64) < self.next_fix {
            return None;
        }
        self.next_fix = due as u64 + 1;
        let target = truth.t - self.cfg.latency;
        let state = if self.cfg.latency == 0.0 {
            antenna(truth, self.lever_arm)
        } else {
            self.past(target)?
        };
        let mut interval = 0.0;
        if let Some(t0) = self.last_fix_t {
            let dt = (truth.t - t0).max(0.0);
            interval = dt;
            self.err_n.step(dt);
            self.err_e.step(dt);
            self.err_d.step(dt);
        }
        self.last_fix_t = Some(truth.t);
        let hw = self.cfg.horizontal_white;
        let mut n = state.pos.n + self.err_n.value() + self.white(hw);
        let mut e = state.pos.e + self.err_e.value() + self.white(hw);
        let alpha = self.cfg.smoothing_alpha;
        if alpha < 1.0 {
            let beta = alpha * alpha / (2.0 - alpha);
            let x = match self.track {
                Some([xn, un, xe, ue]) if interval > 0.0 => {
                    let (pn, pe) = (xn + un * interval, xe + ue * interval);
                    let (rn, re) = (n - pn, e - pe);
                    [
                        pn + alpha * rn,
                        un + beta * rn / interval,
                        pe + alpha * re,
                        ue + beta * re / interval,
                    ]
                }
                Some(x) => x,
                None => [n, 0.0, e, 0.0],
            };
            self.track = Some(x);
            (n, e) = (x[0], x[2]);
        }
        let d = state.pos.d + self.err_d.value();
        let g = self.plane.to_geodetic(Ned { n, e, d });
        let sv = self.cfg.speed_sigma;
        let vn = state.vel.n + self.white(sv);
        let ve = state.vel.e + self.white(sv);
        let speed = vn.hypot(ve);
        if speed >= self.cfg.min_course_speed && speed > 0.0 {
            self.last_course = wrap_pi(ve.atan2(vn));
        }
        let (gnss_speed, course) = if self.cfg.doppler {
            (speed, self.last_course)
        } else {
            (f64::NAN, f64::NAN)
        };
        Some(GnssFix {
            lat: g.lat_deg,
            lon: g.lon_deg,
            alt: self.plane.origin().alt - d,
            gnss_speed,
            course,
        })
    }

    /// The WGS84 tangent plane the fixes are expressed around.
    pub fn plane(&self) -> &LocalNed {
        &self.plane
    }
}
