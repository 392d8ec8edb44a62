//! A ride file's fixes to roll and road-plane accelerations at every fix
//! (docs/methods.md section 2): local plane, clothoid spline, curvature k(s),
//! GPS speed v*(s), slope beta(s) from altitude, then the optimal-control
//! tracker (or only the steady baseline) on the arc-length mesh, read back
//! at each fix's arc length.

use leanest_core::series::interp_clamped;

use crate::antenna::path_velocity;
use crate::clothoid::{
    refine_stations, ClothoidSpline, CourseCurvature, CourseFitConfig, FitMethod, LambdaSource,
};
use crate::fix_smoothing;
use crate::handling::RoadSlope;
use crate::plane::local_track;
use crate::ride::Ride;
use crate::steady::{pendulum_lean, steady_roll};

use super::departure::{departed, fallbacks};
use super::fix_fit::gps_speeds;
pub use super::fix_fit::{fit_for_fixes, per_second, undo_receiver_smoothing};
use super::segments::{segment_mesh, split};
use super::summary::{FallbackReport, SegmentReport, Summary};
use super::window::solve_windowed_reporting;
use super::{rider_lean, Convergence, OcpError, Params, Solution, Track};

/// [`Estimate::source`]: the optimal control gave the fix's roll.
pub const SOURCE_OCP: u8 = 2;
/// [`Estimate::source`]: the steady balance gave it (method `steady`, a
/// segment too short for the tracker, a window it could not solve, or a
/// fix whose tracker speed left the GPS speed, [`Params::speed_departure`]).
pub const SOURCE_STEADY: u8 = 1;
/// [`Estimate::source`]: standing or too slow to balance by leaning.
pub const SOURCE_STANDING: u8 = 0;

/// Which estimator gives `roll`, `acc_long`, `acc_lat`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GpsMethod {
    /// The optimal-control tracker.
    Ocp,
    /// `atan(v^2 k / g)` and `v^2 k`, `v dv/ds` on the same fitted track.
    Steady,
}

/// Estimates at every fix of the ride.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Time from the first fix, s.
    pub t: Vec<f64>,
    /// Latitude, deg.
    pub lat: Vec<f64>,
    /// Longitude, deg.
    pub lon: Vec<f64>,
    /// Arc length along the fitted spline, m.
    pub s: Vec<f64>,
    /// Speed, m/s (the model's for OCP, the GPS speed for steady).
    pub speed: Vec<f64>,
    /// Curvature of the fitted spline, 1/m.
    pub curvature: Vec<f64>,
    /// Roll, rad (positive right).
    pub roll: Vec<f64>,
    /// Steady-state roll, rad.
    pub roll_steady: Vec<f64>,
    /// Longitudinal acceleration, m/s^2.
    pub acc_long: Vec<f64>,
    /// Lateral acceleration, m/s^2.
    pub acc_lat: Vec<f64>,
    /// Road slope, rad.
    pub slope: Vec<f64>,
    /// Where each fix's roll and accelerations came from: [`SOURCE_OCP`],
    /// [`SOURCE_STEADY`] (the steady method, or the OCP's fallback) or
    /// [`SOURCE_STANDING`] (slower than the vehicle's `min_speed`: roll 0,
    /// accelerations from the speed alone).
    pub source: Vec<u8>,
    /// The segments, windows and fallbacks behind `source`.
    pub summary: Summary,
    /// The solver's report (`None` for the steady method, or when no
    /// segment was long enough to solve).
    pub convergence: Option<Convergence>,
    /// The OCP solution on the mesh, the solved segments one after the
    /// other (`None` for the steady method).
    pub solution: Option<Solution>,
    /// Things the caller should print: a smoothing fit or an OCP solve
    /// that stopped before its convergence test passed.
    pub warnings: Vec<String>,
}

/// The receiver's course over ground at every fix, for
/// [`estimate_with_courses`].
#[derive(Debug, Clone, Copy)]
pub struct Courses<'a> {
    /// Course at each record of the ride, rad from north towards east
    /// (NaN where missing), one per record.
    pub course: &'a [f64],
    /// The course fit's settings (its `speed_sigma` is the receiver's
    /// velocity error per axis).
    pub config: CourseFitConfig,
}

/// Why the pipeline failed.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// The clothoid fit failed.
    #[error("clothoid fit: {0}")]
    Clothoid(#[from] crate::clothoid::ClothoidError),
    /// The courses are not one per record.
    #[error("clothoid fit: {courses} courses for {records} records")]
    CourseCount {
        /// Courses given.
        courses: usize,
        /// Records in the ride.
        records: usize,
    },
    /// The course fit's antenna mount is implausible.
    #[error("clothoid fit: {0}")]
    Antenna(#[source] crate::error::ParamError),
    /// The optimal control failed (a non-converged solve is returned, flagged).
    #[error(transparent)]
    Ocp(#[from] OcpError),
}

/// The steady lean of the rider at fix `i` (stations `s`, times `t`,
/// speeds `v`, curvature `kappa` at a station), led by `lean_lead` and
/// smoothed over `lean_smoothing` ([`rider_lean`]): the balance `d` s
/// after the fix, at the station `s_i + v_i d` and at the speed logged
/// then, `v(t_i + d)`, as the OCP's roll at that station is at its own
/// speed there. (Riders brake into corners: the speed falls as the
/// curvature rises, so the fix's own speed would over-lean every entry.)
/// With neither, the paper's `atan(v_i^2 k(s_i) / g)`. Without a
/// smoothing the balance is taken through the machine's pendulum
/// ([`pendulum_lean`], time constant [`Params::pendulum_time`]): the lean
/// a machine of that inertia has on the fitted path, rather than a steady
/// turn's. A smoothing replaces the pendulum rather than adding to it: it
/// is measured against the plain balance (`estimate_lean_lead`), so it
/// already holds the pendulum's response.
fn steady_lean(
    s: &[f64],
    t: &[f64],
    v: &[f64],
    kappa: impl Fn(f64) -> f64,
    i: usize,
    params: &Params,
) -> f64 {
    let balance = |d: f64| steady_roll(interp_clamped(t, v, t[i] + d), kappa(s[i] + v[i] * d));
    let tau = if params.lean_smoothing > 0.0 {
        0.0
    } else {
        params.pendulum_time()
    };
    let pendulum = |d: f64| pendulum_lean(|u| balance(d + u), tau);
    rider_lean(pendulum, params.lean_lead, params.lean_smoothing)
}

/// Passes of the antenna correction ([`crate::antenna`]), each with the
/// lean and curvature of the previous fit (one; `leanest bench gps`
/// shows what it earns).
const ANTENNA_PASSES: usize = 1;

/// Run the pipeline on `ride`. A solve that hits the iteration limit is
/// returned with `convergence.converged == false` and a warning: callers
/// must report it. `progress(iterations, share)` is called as the OCP
/// goes, with the Gauss-Newton iterations so far and the share of the
/// moving distance solved (0 to 1).
pub fn estimate(
    ride: &Ride,
    method: GpsMethod,
    fit: FitMethod,
    mesh: f64,
    params: &Params,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Estimate, PipelineError> {
    run(ride, None, method, fit, mesh, params, progress)
}

/// [`estimate`] with the receiver's Doppler course: the curvature then
/// comes from [`CourseCurvature`], which differences the receiver's course
/// once instead of the positions twice (docs/methods.md section 2.2), and
/// each fix's arc length from the position fit
/// refined with the receiver's speeds ([`refine_stations`], unless the
/// config's `station_sigma` is 0), which every later step then uses.
pub fn estimate_with_courses(
    ride: &Ride,
    courses: Courses<'_>,
    method: GpsMethod,
    fit: FitMethod,
    mesh: f64,
    params: &Params,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Estimate, PipelineError> {
    if courses.course.len() != ride.records.len() {
        return Err(PipelineError::CourseCount {
            courses: courses.course.len(),
            records: ride.records.len(),
        });
    }
    run(ride, Some(courses), method, fit, mesh, params, progress)
}

/// The lead added for the receiver's own smoothing: `smoothed_fix_lead`
/// times the share the fixes' smoothing calls for when they look smoothed
/// ([`fix_smoothing::smoothed_lead_share`]), else 0.
fn receiver_lead(params: &Params, points: &[[f64; 2]], t: &[f64]) -> f64 {
    if params.smoothed_fix_lead > 0.0 {
        fix_smoothing::smoothed_lead_share(points, t)
            .map_or(0.0, |share| share * params.smoothed_fix_lead)
    } else {
        0.0
    }
}

fn run(
    ride: &Ride,
    courses: Option<Courses<'_>>,
    method: GpsMethod,
    fit: FitMethod,
    mesh: f64,
    params: &Params,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Estimate, PipelineError> {
    params.validate()?;
    let local = local_track(ride);
    let t: Vec<f64> = ride.records.iter().map(|r| r.t).collect();
    // A receiver that smoothed its fixes bends the position fit's path
    // late: the roll is read further ahead ([`Params::smoothed_fix_lead`]).
    // Not with a Doppler course: the curvature then comes from the
    // receiver's velocities, which its position filter does not delay.
    // Only the reading moves; the OCP solves with the parameters as given
    // (its check bounds the rider's own lead).
    let solve_params = params;
    // A bike computer's own smoothing moves its turns outwards and late;
    // the fit then sees its raw fixes (`receiver_smoothing`, opt-in). Its
    // fixes are then no longer the smoothed ones, so the extra lead below
    // does not apply on top (it would correct the same delay twice).
    let unsmoothed = undo_receiver_smoothing(fit, &local.points, &t);
    let extra = if courses.is_none() && unsmoothed.is_none() {
        receiver_lead(params, &local.points, &t)
    } else {
        0.0
    };
    let led = Params {
        lean_lead: params.lean_lead + extra,
        ..*params
    };
    let params = &led;
    let points: &[[f64; 2]] = unsmoothed.as_ref().map_or(&local.points, |u| &u.0);
    let fit = fit_for_fixes(fit, points, &t, courses.is_some());

    let spline = ClothoidSpline::fit(points, fit)?;
    let mut warnings = Vec::new();
    if extra > 0.0 {
        warnings.push(format!(
            "the fixes look smoothed by the receiver (positions only, ~1 s fixes): the roll is read {extra:.2} s further ahead, {:.2} s in all (smoothed_fix_lead; 0 in a params file turns it off)",
            params.lean_lead
        ));
    }
    if !spline.converged() {
        warnings.push(format!(
            "clothoid smoothing fit stopped at its iteration cap ({} iterations) before converging",
            spline.iterations()
        ));
    }
    if spline.lambda_source() == LambdaSource::PriorKept {
        warnings.push(format!(
            "position fit: cross-validation of the smoothing was degenerate (correlated or \
             pre-smoothed fixes?); kept the prior lambda {:.3e} m^3",
            spline.lambda()
        ));
    }
    // Arc length of each fix, forced non-decreasing (projections can step back).
    let mut s_fit: Vec<f64> = spline.fix_s().to_vec();
    for i in 1..s_fit.len() {
        s_fit[i] = s_fit[i].max(s_fit[i - 1]);
    }
    let n = s_fit.len();
    let logged: Vec<f64> = ride
        .records
        .iter()
        .map(|r| r.speed.filter(|v| v.is_finite()).unwrap_or(f64::NAN))
        .collect();
    // With a Doppler receiver (courses logged), its speeds also know the
    // distance between fixes better than the position fit does. The
    // refined stations stay on the fitted path, whose length the OCP's
    // mesh covers. (A bad `station_sigma` fails in the course fit below.)
    let stations = |v: &[f64]| -> Vec<f64> {
        match &courses {
            Some(c) if c.config.station_sigma > 0.0 => {
                let length = spline.length();
                refine_stations(&s_fit, &t, v, c.config.speed_sigma, c.config.station_sigma)
                    .into_iter()
                    .map(|x| x.clamp(0.0, length))
                    .collect()
            }
            _ => s_fit.clone(),
        }
    };
    let mut s = stations(&logged);
    let mut speed_gps = gps_speeds(&logged, &s, &t);
    let from_course = match courses {
        Some(c) => {
            c.config
                .antenna
                .validate()
                .map_err(PipelineError::Antenna)?;
            let fit = |s: &[f64], course: &[f64], v: &[f64]| {
                CourseCurvature::fit(s, course, v, &c.config, params.lean_lead)
                    .map_err(PipelineError::from)
            };
            let mut cc = fit(&s, c.course, &speed_gps)?;
            // The antenna's offset out of the courses and speeds (`ahead k`
            // and `height k sin(phi)`), with the curvature and the rider's
            // (led) lean of the first fit. The swing while the rider tips
            // in (`height cos(phi) phi'`) is not corrected here but
            // modelled inside the course fit ([`CourseCurvature`]):
            // subtracting a swing estimated from a previous fit and
            // refitting amplifies the curvature near the antenna's
            // pendulum frequency and diverges. A fix with a course but no
            // logged speed is corrected at the stations' speed and keeps
            // no speed.
            let passes = if c.config.antenna.is_zero() {
                0
            } else {
                ANTENNA_PASSES
            };
            for _ in 0..passes {
                let (course, v): (Vec<f64>, Vec<f64>) = (0..n)
                    .map(|i| {
                        let (vi, k) = (speed_gps[i], cc.curvature(s[i]));
                        let lean = steady_lean(&s, &t, &speed_gps, |x| cc.curvature(x), i, params);
                        let (course, v) =
                            path_velocity(c.course[i], vi, k, lean, 0.0, &c.config.antenna);
                        (course, if logged[i].is_finite() { v } else { f64::NAN })
                    })
                    .unzip();
                s = stations(&v);
                speed_gps = gps_speeds(&v, &s, &t);
                cc = fit(&s, &course, &speed_gps)?;
            }
            Some(cc)
        }
        None => None,
    };
    let kappa_at = |x: f64| {
        from_course
            .as_ref()
            .map_or_else(|| spline.curvature(x), |c| c.curvature(x))
    };
    let down: Vec<f64> = local
        .down
        .iter()
        .map(|d| d.map_or(f64::NAN, |d| -d))
        .collect();
    let road_slope = RoadSlope::fit(&s, &down, 100.0).ok();
    let slope_at = |x: f64| road_slope.as_ref().map_or(0.0, |r| r.slope(x));
    let curvature: Vec<f64> = s.iter().map(|&x| kappa_at(x)).collect();
    let slope: Vec<f64> = s.iter().map(|&x| slope_at(x)).collect();
    let roll_steady: Vec<f64> = (0..n)
        .map(|i| steady_lean(&s, &t, &speed_gps, kappa_at, i, params))
        .collect();
    let segments = split(&t, &local.points, &speed_gps, &params.segments);
    let mut source = vec![SOURCE_STANDING; n];
    for seg in &segments {
        source[seg.first..=seg.last].fill(SOURCE_STEADY);
    }
    let acc_long_steady =
        crate::handling::acc_long(&s, &speed_gps).unwrap_or_else(|_| vec![0.0; n]);
    let acc_long_time = speed_rate(&t, &speed_gps);
    let standing = |i: usize| source[i] == SOURCE_STANDING;
    let roll_steady: Vec<f64> = (0..n)
        .map(|i| {
            if standing(i) {
                0.0
            } else {
                params.machine_lean(roll_steady[i])
            }
        })
        .collect();
    let mut base = Estimate {
        t,
        lat: ride.records.iter().map(|r| r.lat_deg).collect(),
        lon: ride.records.iter().map(|r| r.lon_deg).collect(),
        s: s.clone(),
        speed: speed_gps.clone(),
        curvature: curvature.clone(),
        roll: roll_steady.clone(),
        roll_steady,
        acc_long: (0..n)
            .map(|i| {
                if standing(i) {
                    acc_long_time[i]
                } else {
                    acc_long_steady[i]
                }
            })
            .collect(),
        acc_lat: (0..n)
            .map(|i| {
                if standing(i) {
                    0.0
                } else {
                    speed_gps[i] * speed_gps[i] * curvature[i]
                }
            })
            .collect(),
        slope,
        source,
        summary: Summary::default(),
        convergence: None,
        solution: None,
        warnings,
    };
    if method == GpsMethod::Steady {
        base.summary = Summary::new(&base, &segments, Vec::new());
        return Ok(base);
    }
    let mut reports = Vec::with_capacity(segments.len());
    let mut solutions: Vec<Solution> = Vec::new();
    let mut done = 0;
    let moving_total: f64 = segments.iter().map(|g| s[g.last] - s[g.first]).sum();
    let mut moving_before = 0.0;
    for seg in &segments {
        let (s0, s1) = (s[seg.first], s[seg.last]);
        let mut report = SegmentReport::new(seg, &base);
        if seg.fixes() < 3 || s1 - s0 < params.segments.min_length.max(2.0 * mesh) {
            report.skipped = Some(format!(
                "{} fixes over {:.0} m: too short for the tracker",
                seg.fixes(),
                s1 - s0
            ));
            reports.push(report);
            moving_before += s1 - s0;
            continue;
        }
        let track = Track::sample(
            s1 - s0,
            segment_mesh(mesh, &speed_gps[seg.first..=seg.last]),
            |x| {
                let x = x + s0;
                (
                    kappa_at(x).clamp(-0.9, 0.9),
                    slope_at(x).clamp(-0.45, 0.45),
                    interp_clamped(&s, &speed_gps, x).max(0.0),
                )
            },
        )?;
        let base_it = done;
        // Progress is the share of the moving distance solved; the
        // iterations go along for the record.
        let iterations = std::cell::Cell::new(base_it);
        let share = |x: f64| {
            ((moving_before + x.clamp(0.0, s1 - s0)) / moving_total.max(f64::MIN_POSITIVE)).min(1.0)
        };
        let last_share = std::cell::Cell::new(share(0.0));
        let progress_cell = std::cell::RefCell::new(&mut *progress);
        let mut prog = |it: usize, _: f64| {
            iterations.set(base_it + it);
            (progress_cell.borrow_mut())(base_it + it, last_share.get());
        };
        let mut reached = |x: f64| {
            // A halved window reports its halves, overlap included, before
            // the window itself: the bar never goes back.
            last_share.set(last_share.get().max(share(x)));
            (progress_cell.borrow_mut())(iterations.get(), last_share.get());
        };
        let w = solve_windowed_reporting(&track, solve_params, &mut prog, &mut reached)?;
        moving_before += s1 - s0;
        done += w.solution.convergence.iterations;
        report.windows = w.windows.len();
        report.converged = w
            .windows
            .iter()
            .all(|x| x.convergence.converged || x.fallback.is_some());
        for f in w.fallbacks() {
            report.fallbacks.push(FallbackReport {
                s_start: s0 + f.start,
                s_end: s0 + f.keep_end,
                reason: f.fallback.clone().unwrap_or_default(),
            });
        }
        let mut sol = w.solution;
        for x in sol.s.iter_mut() {
            *x += s0;
        }
        // A fix takes the OCP's values when both mesh nodes around its
        // station were solved.
        let ocp_at = |x: f64| {
            let k = ((x - s0) / track.mesh).floor().max(0.0) as usize;
            let last = w.ocp.len().saturating_sub(1);
            let node = |j: usize| w.ocp.get(j.min(last)).copied().unwrap_or(false);
            node(k) && node(k + 1)
        };
        let at = |col: &[f64], x: f64| interp_clamped(&sol.s, col, x);
        // Fixes whose tracker speed left the GPS speed keep the steady
        // estimate (`departure`), each run reported as a fallback.
        let speeds: Vec<f64> = (seg.first..=seg.last)
            .map(|i| {
                if ocp_at(s[i]) {
                    at(&sol.speed, s[i])
                } else {
                    f64::NAN
                }
            })
            .collect();
        let off = departed(
            &speeds,
            &speed_gps[seg.first..=seg.last],
            params.speed_departure,
        );
        report.fallbacks.extend(fallbacks(
            &off,
            &speeds,
            &speed_gps[seg.first..=seg.last],
            &s[seg.first..=seg.last],
            params.speed_departure,
        ));
        for i in seg.first..=seg.last {
            if !ocp_at(s[i]) || off[i - seg.first] {
                continue;
            }
            base.source[i] = SOURCE_OCP;
            base.speed[i] = at(&sol.speed, s[i]);
            // The linearised pendulum balances at phi = ay / g, which is the
            // exact balance's tan(roll): report atan(phi), the lean itself
            // (8 degrees less at 40 degrees of lean; docs/methods.md
            // section 2.7). Led, not smoothed: the pendulum's own response already
            // smooths the balance, over 1/omega = 0.30 s each side (README),
            // wider than a rider's 0.12 s.
            let model = |d: f64| at(&sol.roll, s[i] + speed_gps[i] * d).atan();
            base.roll[i] = params.machine_lean(rider_lean(model, params.lean_lead, 0.0));
            base.acc_long[i] = at(&sol.acc_long, s[i]);
            base.acc_lat[i] = at(&sol.acc_lat, s[i]);
        }
        if !report.converged {
            base.warnings.push(format!(
                "OCP not converged on the segment {:.0}-{:.0} s (predicted decrease {:.3e}, KKT residual {:.3e})",
                report.t_start, report.t_end,
                sol.convergence.predicted_decrease, sol.convergence.kkt_residual
            ));
        }
        reports.push(report);
        solutions.push(sol);
    }
    let solution = Solution::concat(solutions);
    base.convergence = solution.as_ref().map(|s| s.convergence);
    base.solution = solution;
    base.summary = Summary::new(&base, &segments, reports);
    if let Some(w) = base.summary.warning() {
        base.warnings.push(w);
    }
    Ok(base)
}

/// `dv/dt` at every fix by central differences (one-sided at the ends and
/// across a repeated time), m/s^2: the acceleration of a fix too slow for
/// the path's curvature to mean anything.
fn speed_rate(t: &[f64], v: &[f64]) -> Vec<f64> {
    let n = t.len();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n.saturating_sub(1)));
            let dt = t[b] - t[a];
            if dt > 0.0 && v[a].is_finite() && v[b].is_finite() {
                (v[b] - v[a]) / dt
            } else {
                0.0
            }
        })
        .collect()
}
