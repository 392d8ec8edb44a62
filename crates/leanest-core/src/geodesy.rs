//! WGS84 geodesy: geodetic coordinates to and from Earth-centred Earth-fixed
//! (ECEF) coordinates and a local NED tangent plane.
//!
//! The ellipsoid has semi-major axis `a = 6378137 m` and flattening
//! `f = 1/298.257223563`; `e^2 = f*(2 - f)` is the first eccentricity squared
//! and `b = a*(1 - f)` the semi-minor axis.
//!
//! **Geodetic to ECEF** (latitude `phi`, longitude `lambda`, ellipsoidal height
//! `h`), with the prime-vertical radius `N = a / sqrt(1 - e^2 sin^2 phi)`:
//!
//! ```text
//! x = (N + h) cos(phi) cos(lambda)
//! y = (N + h) cos(phi) sin(lambda)
//! z = (N (1 - e^2) + h) sin(phi)
//! ```
//!
//! **ECEF to geodetic**: `lambda = atan2(y, x)`; the latitude by Bowring's
//! iteration on the reduced latitude `beta` (`tan beta = (1 - f) tan phi`),
//! with `p = sqrt(x^2 + y^2)` and `e'^2 = e^2 / (1 - e^2)`:
//!
//! ```text
//! beta_0 = atan2(z, (1 - f) p)
//! phi    = atan2(z + e'^2 b sin^3 beta, p - e^2 a cos^3 beta)
//! beta   = atan2((1 - f) sin phi, cos phi)          (repeat)
//! h      = p cos(phi) + z sin(phi) - a sqrt(1 - e^2 sin^2 phi)
//! ```
//!
//! One pass is already sub-millimetre for terrestrial heights; the loop stops
//! when `phi` changes by less than 1e-15 rad (~6 nm), at most five passes. The
//! height formula has no `1/cos(phi)` so it holds at the poles too.
//!
//! **Local NED**: the ECEF difference `d = X - X0` from the origin `X0`
//! (latitude `phi0`, longitude `lambda0`) rotated onto the origin's tangent
//! plane:
//!
//! ```text
//! n = -sin(phi0) cos(lambda0) dx - sin(phi0) sin(lambda0) dy + cos(phi0) dz
//! e = -sin(lambda0) dx + cos(lambda0) dy
//! d = -cos(phi0) cos(lambda0) dx - cos(phi0) sin(lambda0) dy - sin(phi0) dz
//! ```
//!
//! The rotation is orthonormal, so the inverse is its transpose. The plane is
//! tangent, not curved: a point on the ellipsoid `s` metres away lies
//! `~ s^2 / (2 R)` below it (`d > 0`), 784 m at 100 km.

use crate::kinematics::Ned;
use crate::math::{atan2, cos, sin, sqrt};

/// WGS84 semi-major axis, m.
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// WGS84 first eccentricity squared, `e^2 = f (2 - f)`.
pub const WGS84_E2: f64 = WGS84_F * (2.0 - WGS84_F);
/// WGS84 semi-minor axis `b = a (1 - f)`, m.
pub const WGS84_B: f64 = WGS84_A * (1.0 - WGS84_F);

/// A WGS84 geodetic position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Geodetic {
    /// Latitude, degrees, positive north.
    pub lat_deg: f64,
    /// Longitude, degrees, positive east.
    pub lon_deg: f64,
    /// Ellipsoidal height, m (not height above the geoid / sea level).
    pub alt: f64,
}

/// An Earth-centred Earth-fixed position, m: x through (0, 0), z through the
/// north pole.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ecef {
    /// Towards latitude 0, longitude 0.
    pub x: f64,
    /// Towards latitude 0, longitude 90 E.
    pub y: f64,
    /// Towards the north pole.
    pub z: f64,
}

/// Prime-vertical radius of curvature `N = a / sqrt(1 - e^2 sin^2 phi)`, m.
pub fn prime_vertical_radius(lat_rad: f64) -> f64 {
    let s = sin(lat_rad);
    WGS84_A / sqrt(1.0 - WGS84_E2 * s * s)
}

/// Meridian radius of curvature `M = a (1 - e^2) / (1 - e^2 sin^2 phi)^(3/2)`,
/// m: metres north per radian of latitude.
pub fn meridian_radius(lat_rad: f64) -> f64 {
    let s = sin(lat_rad);
    let w = 1.0 - WGS84_E2 * s * s;
    WGS84_A * (1.0 - WGS84_E2) / (w * sqrt(w))
}

/// Geodetic to ECEF (closed form, see module docs).
pub fn to_ecef(g: Geodetic) -> Ecef {
    let (lat, lon) = (g.lat_deg.to_radians(), g.lon_deg.to_radians());
    let n = prime_vertical_radius(lat);
    let (sl, cl) = (sin(lat), cos(lat));
    Ecef {
        x: (n + g.alt) * cl * cos(lon),
        y: (n + g.alt) * cl * sin(lon),
        z: (n * (1.0 - WGS84_E2) + g.alt) * sl,
    }
}

/// ECEF to geodetic by Bowring's iteration (see module docs). Accurate to
/// well under 1e-9 m for any point outside a few km of the Earth's centre.
pub fn from_ecef(p: Ecef) -> Geodetic {
    let ep2 = WGS84_E2 / (1.0 - WGS84_E2);
    let rho = sqrt(p.x * p.x + p.y * p.y);
    let lon = atan2(p.y, p.x);
    let mut beta = atan2(p.z, (1.0 - WGS84_F) * rho);
    let mut lat = 0.0;
    for _ in 0..5 {
        let (sb, cb) = (sin(beta), cos(beta));
        let next = atan2(
            p.z + ep2 * WGS84_B * sb * sb * sb,
            rho - WGS84_E2 * WGS84_A * cb * cb * cb,
        );
        let done = crate::math::fabs(next - lat) < 1e-15;
        lat = next;
        if done {
            break;
        }
        beta = atan2((1.0 - WGS84_F) * sin(lat), cos(lat));
    }
    let (sl, cl) = (sin(lat), cos(lat));
    let alt = rho * cl + p.z * sl - WGS84_A * sqrt(1.0 - WGS84_E2 * sl * sl);
    Geodetic {
        lat_deg: lat.to_degrees(),
        lon_deg: lon.to_degrees(),
        alt,
    }
}

/// A local NED tangent plane at a fixed origin (see module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalNed {
    origin: Geodetic,
    origin_ecef: Ecef,
    /// Rows are the north, east and down unit vectors in ECEF.
    rot: [[f64; 3]; 3],
}

impl LocalNed {
    /// The tangent plane at `origin` (the origin maps to NED `(0, 0, 0)`).
    pub fn new(origin: Geodetic) -> Self {
        let (lat, lon) = (origin.lat_deg.to_radians(), origin.lon_deg.to_radians());
        let (sp, cp) = (sin(lat), cos(lat));
        let (sl, cl) = (sin(lon), cos(lon));
        LocalNed {
            origin,
            origin_ecef: to_ecef(origin),
            rot: [
                [-sp * cl, -sp * sl, cp],
                [-sl, cl, 0.0],
                [-cp * cl, -cp * sl, -sp],
            ],
        }
    }

    /// The rotation ECEF -> NED: rows are the north, east and down unit
    /// vectors in ECEF, so `v_ned = R v_ecef` for any vector (velocity,
    /// attitude axes), not only for positions.
    pub fn rotation(&self) -> [[f64; 3]; 3] {
        self.rot
    }

    /// The plane's origin.
    pub fn origin(&self) -> Geodetic {
        self.origin
    }

    /// NED coordinates of a geodetic position, m.
    pub fn to_ned(&self, g: Geodetic) -> Ned {
        let p = to_ecef(g);
        let d = [
            p.x - self.origin_ecef.x,
            p.y - self.origin_ecef.y,
            p.z - self.origin_ecef.z,
        ];
        let row = |i: usize| self.rot[i][0] * d[0] + self.rot[i][1] * d[1] + self.rot[i][2] * d[2];
        Ned {
            n: row(0),
            e: row(1),
            d: row(2),
        }
    }

    /// Geodetic position of a point given in NED coordinates, m.
    pub fn to_geodetic(&self, v: Ned) -> Geodetic {
        let a = v.to_array();
        let col = |j: usize| self.rot[0][j] * a[0] + self.rot[1][j] * a[1] + self.rot[2][j] * a[2];
        from_ecef(Ecef {
            x: self.origin_ecef.x + col(0),
            y: self.origin_ecef.y + col(1),
            z: self.origin_ecef.z + col(2),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dist(a: Ned, b: Ned) -> f64 {
        sqrt((a.n - b.n) * (a.n - b.n) + (a.e - b.e) * (a.e - b.e) + (a.d - b.d) * (a.d - b.d))
    }

    #[test]
    fn ecef_round_trip_below_a_nanometre_scale() {
        for &(lat, lon, alt) in &[
            (0.0, 0.0, 0.0),
            (45.5, 9.2, 120.0),
            (-33.9, 151.2, -30.0),
            (89.999, -170.0, 3000.0),
            (-90.0, 0.0, 10.0),
            (67.0, 23.0, 10_000.0),
        ] {
            let g = Geodetic {
                lat_deg: lat,
                lon_deg: lon,
                alt,
            };
            let back = from_ecef(to_ecef(g));
            // Compare in metres: positions from both, not angles.
            let (p, q) = (to_ecef(g), to_ecef(back));
            let err = dist(
                Ned::from_array([p.x, p.y, p.z]),
                Ned::from_array([q.x, q.y, q.z]),
            );
            assert!(err < 1e-8, "{lat} {lon} {alt}: {err}");
            assert!((back.alt - alt).abs() < 1e-8, "alt {} vs {alt}", back.alt);
            assert!((back.lat_deg - lat).abs() * 111_000.0 < 1e-8);
        }
    }

    #[test]
    fn origin_maps_to_zero() {
        let o = Geodetic {
            lat_deg: 45.0,
            lon_deg: 7.5,
            alt: 250.0,
        };
        let p = LocalNed::new(o).to_ned(o);
        assert!(dist(p, Ned::default()) < 1e-9);
    }

    #[test]
    fn one_arc_minute_of_latitude_at_the_equator() {
        let plane = LocalNed::new(Geodetic::default());
        let p = plane.to_ned(Geodetic {
            lat_deg: 1.0 / 60.0,
            lon_deg: 0.0,
            alt: 0.0,
        });
        // The meridian arc is M * dphi to second order; the chord differs from
        // the arc by ~ M dphi^3 / 24, micrometres.
        let want = meridian_radius(0.0) * (1.0f64 / 60.0).to_radians();
        assert!((want - 1842.9).abs() < 0.1);
        assert!((p.n - want).abs() < 1e-3, "n {}", p.n);
        assert!(p.e.abs() < 1e-9);
        // The ellipsoid curves away: the point is below the tangent plane by
        // ~ s^2 / (2 M) = 0.27 m.
        assert!((p.d - want * want / (2.0 * meridian_radius(0.0))).abs() < 0.01);
    }

    #[test]
    fn hundred_km_east_on_the_equator_lies_below_the_plane() {
        // The equator is a circle of radius a, so the answer is exact.
        let s = 100_000.0;
        let dl = s / WGS84_A;
        let plane = LocalNed::new(Geodetic::default());
        let p = plane.to_ned(Geodetic {
            lat_deg: 0.0,
            lon_deg: dl.to_degrees(),
            alt: 0.0,
        });
        assert!((p.e - WGS84_A * sin(dl)).abs() < 1e-6);
        assert!((p.d - WGS84_A * (1.0 - cos(dl))).abs() < 1e-6);
        assert!((p.d - 783.9).abs() < 0.1, "d {}", p.d);
        assert!(p.n.abs() < 1e-6);
    }

    #[test]
    fn ned_round_trip_far_away_and_at_high_latitude() {
        for &(lat, lon) in &[(45.0, 9.0), (78.2, 15.6), (-89.5, 40.0), (0.0, 179.9)] {
            let plane = LocalNed::new(Geodetic {
                lat_deg: lat,
                lon_deg: lon,
                alt: 300.0,
            });
            for &v in &[
                [100_000.0, 0.0, 0.0],
                [0.0, -100_000.0, 785.0],
                [70_000.0, 70_000.0, -2000.0],
                [-3.0, 4.0, 0.5],
            ] {
                let p = Ned::from_array(v);
                let back = plane.to_ned(plane.to_geodetic(p));
                assert!(dist(p, back) < 1e-6, "{lat} {v:?}: {}", dist(p, back));
            }
        }
    }

    #[test]
    fn north_east_down_axes_point_the_right_way() {
        let o = Geodetic {
            lat_deg: 45.0,
            lon_deg: 10.0,
            alt: 0.0,
        };
        let plane = LocalNed::new(o);
        let north = plane.to_geodetic(Ned {
            n: 10.0,
            e: 0.0,
            d: 0.0,
        });
        let east = plane.to_geodetic(Ned {
            n: 0.0,
            e: 10.0,
            d: 0.0,
        });
        let down = plane.to_geodetic(Ned {
            n: 0.0,
            e: 0.0,
            d: 10.0,
        });
        assert!(north.lat_deg > o.lat_deg && (north.lon_deg - o.lon_deg).abs() < 1e-12);
        assert!(east.lon_deg > o.lon_deg);
        assert!((down.alt + 10.0).abs() < 1e-6);
    }
}
