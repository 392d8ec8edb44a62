//! The position fit's settings for one ride's fixes, and the speeds read
//! from its stations: what the fixes themselves say about their noise
//! ([`crate::clothoid::fix_noise`]) and about how many of them are
//! independent (`INDEPENDENT_FIX_INTERVAL`).

use crate::clothoid::{fix_noise, FitMethod};
use crate::receiver_smoothing::{self, SmoothingEstimate};

use super::segments::median_interval;

/// Speed at every fix: the device's where logged (`logged`, NaN where
/// not), else `ds/dt` between the fixes [`INDEPENDENT_FIX_INTERVAL`]
/// before and after it (at least the neighbours): at 1 Hz the two
/// neighbours, at 10 Hz the fixes 1 s away, whose stations' errors are
/// independent, rather than 0.1 s away, where the same station error is
/// divided by a tenth of the time.
pub(super) fn gps_speeds(logged: &[f64], s: &[f64], t: &[f64]) -> Vec<f64> {
    let n = s.len();
    (0..n)
        .map(|i| match logged.get(i) {
            Some(v) if v.is_finite() => *v,
            _ => {
                let reach = INDEPENDENT_FIX_INTERVAL;
                let a = t[..i]
                    .partition_point(|&x| x < t[i] - reach)
                    .min(i.saturating_sub(1));
                let b = (i + t[i..].partition_point(|&x| x <= t[i] + reach))
                    .saturating_sub(1)
                    .max((i + 1).min(n - 1));
                if t[b] > t[a] {
                    (s[b] - s[a]) / (t[b] - t[a])
                } else {
                    0.0
                }
            }
        })
        .collect()
}

/// The fix interval at which a fix's position error is independent of the
/// next one's, s. GNSS position errors
/// (multipath, the atmosphere, the receiver's own filter) are correlated
/// over seconds, so ten fixes a second are not ten times the information
/// of one. Read at face value they weigh the positions ten times against
/// the curvature penalty and the fit follows the receiver's wander.
const INDEPENDENT_FIX_INTERVAL: f64 = 1.0;

/// `fit` for fixes `dt` s apart: a fix closer than
/// `INDEPENDENT_FIX_INTERVAL` to the next carries a share `dt / T` of an
/// independent fix's information, i.e. its error is
/// `sigma sqrt(T / dt)`. This keeps the fit's balance of positions against
/// the curvature penalty per second of ride, so a 10 Hz log is smoothed
/// over the same time as a 1 Hz one; at 1 Hz and slower nothing changes.
pub fn per_second(fit: FitMethod, dt: f64) -> FitMethod {
    match fit {
        FitMethod::Smooth(mut cfg) => {
            cfg.sigma *= independent_share(dt);
            FitMethod::Smooth(cfg)
        }
        other => other,
    }
}

/// `sqrt(T / dt)` for fixes `dt` s apart closer than `T` =
/// `INDEPENDENT_FIX_INTERVAL`, else 1 ([`per_second`]).
fn independent_share(dt: f64) -> f64 {
    if dt > 0.0 && dt < INDEPENDENT_FIX_INTERVAL {
        (INDEPENDENT_FIX_INTERVAL / dt).sqrt()
    } else {
        1.0
    }
}

/// `fit` for the fixes `points` (local plane, m) at times `t`: with
/// `sigma_from_fixes`, `sigma` becomes the noise the fixes show
/// ([`fix_noise`], read at the independent interval; the config's `sigma`
/// where the ride is too short to read it), then [`per_second`] shares it
/// among the fixes of a second. The fit's smoothing `λ σ²` per fix then
/// follows the receiver (module docs of [`crate::clothoid::noise`]).
///
/// `with_courses`: the ride has the receiver's Doppler course, so the
/// curvature comes from the courses and this fit only sets the stations
/// (which the receiver's speeds then refine): cross-validation and the
/// noise shortening are turned off there, as they are for fixes closer than
/// the independent interval.
pub fn fit_for_fixes(
    fit: FitMethod,
    points: &[[f64; 2]],
    t: &[f64],
    with_courses: bool,
) -> FitMethod {
    let fit = match fit {
        FitMethod::Smooth(mut cfg) if cfg.sigma_from_fixes => {
            // The stations' chord does not depend on whether the noise
            // could be read: a ride too short to read it keeps the chord
            // of a long one, not the fallback sigma's.
            if cfg.min_chord <= 0.0 {
                cfg.min_chord = STATION_CHORD * independent_share(median_interval(t));
            }
            if let Some(sigma) = fix_noise(points, t, INDEPENDENT_FIX_INTERVAL) {
                cfg.sigma = sigma.clamp(MIN_SIGMA, MAX_SIGMA);
            }
            FitMethod::Smooth(cfg)
        }
        other => other,
    };
    // Cross-validation takes the fixes' errors as independent; closer
    // than the independent interval they are not, and it would follow
    // their wander (`clothoid::gcv`). This holds whether or not `sigma`
    // was read from the fixes.
    let fit = match fit {
        FitMethod::Smooth(mut cfg)
            if median_interval(t) < 0.9 * INDEPENDENT_FIX_INTERVAL || with_courses =>
        {
            cfg.lambda_from_fixes = false;
            cfg.shorten_by_noise = false;
            FitMethod::Smooth(cfg)
        }
        other => other,
    };
    per_second(fit, median_interval(t))
}

/// The shortest chord between the fit's starting stations at 1 Hz when the
/// noise is read from the fixes, m (widened per second like `sigma`): the
/// fixed `sigma` the fit had before, kept because the noise read at 1 s is
/// not the white error between neighbouring fixes that lengthens chords.
const STATION_CHORD: f64 = 1.5;

/// Bounds of the noise read from the fixes, m: below a decimetre the fixes
/// are a survey receiver's or a synthetic track's, where the read noise is
/// rounding and the fit would follow it knot for knot; above 20 m it is
/// no longer a road.
const MIN_SIGMA: f64 = 0.1;
/// See [`MIN_SIGMA`].
const MAX_SIGMA: f64 = 20.0;

/// The fixes `points` at times `t` with their receiver's own smoothing
/// undone ([`receiver_smoothing`]), and what was read: `None` unless the
/// fit asks for it (`undo_receiver_smoothing`), the fixes are about a
/// second apart (the tracker the module models is a 1 Hz bike
/// computer's) and they show a smoothing.
pub fn undo_receiver_smoothing(
    fit: FitMethod,
    points: &[[f64; 2]],
    t: &[f64],
) -> Option<(Vec<[f64; 2]>, SmoothingEstimate)> {
    let FitMethod::Smooth(cfg) = fit else {
        return None;
    };
    if !cfg.undo_receiver_smoothing || median_interval(t) < 0.9 * INDEPENDENT_FIX_INTERVAL {
        return None;
    }
    let e = receiver_smoothing::estimate(points, t)?;
    e.is_smoothed()
        .then(|| (receiver_smoothing::invert_points(points, t, e.alpha), e))
}
