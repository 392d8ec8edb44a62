//! The canonical log's column catalogue (see DESIGN.md): one name, unit and
//! meaning per channel, shared by the simulator, the log reader and the
//! scorer, so a column is spelled in exactly one place.
//!
//! Truth channels are the canonical name with the suffix [`REF_SUFFIX`]
//! (`roll_ref`); estimates use the bare name (`roll`). A scorer pairs `X`
//! with `X_ref`.

/// Physical quantity of a column, which decides its unit and how errors are
/// reported (angles in degrees, with wrap-around for headings).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Seconds.
    Time,
    /// Radians; errors reported in degrees.
    Angle,
    /// Radians on a circle (heading, course); errors wrapped to (-pi, pi].
    Heading,
    /// Radians per second.
    AngularRate,
    /// Metres per second squared.
    Acceleration,
    /// Metres per second.
    Speed,
    /// Metres.
    Length,
    /// Degrees of latitude or longitude (WGS84).
    GeodeticDeg,
    /// Newton metres.
    Torque,
    /// Per metre.
    Curvature,
    /// Anything else: reported as is.
    Other,
}

impl Quantity {
    /// SI unit symbol as written in docs and reports.
    pub const fn unit(self) -> &'static str {
        match self {
            Quantity::Time => "s",
            Quantity::Angle | Quantity::Heading => "rad",
            Quantity::AngularRate => "rad/s",
            Quantity::Acceleration => "m/s^2",
            Quantity::Speed => "m/s",
            Quantity::Length => "m",
            Quantity::GeodeticDeg => "deg",
            Quantity::Torque => "N m",
            Quantity::Curvature => "1/m",
            Quantity::Other => "",
        }
    }
}

/// One column of the canonical schema.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// Name as it appears in the CSV header.
    pub name: &'static str,
    /// What it measures.
    pub quantity: Quantity,
    /// One line of meaning.
    pub meaning: &'static str,
}

const fn c(name: &'static str, quantity: Quantity, meaning: &'static str) -> Column {
    Column {
        name,
        quantity,
        meaning,
    }
}

/// Suffix that marks a truth / reference column.
pub const REF_SUFFIX: &str = "_ref";

/// Sample time column name.
pub const T: &str = "t";

/// The input log's own time of an estimate row, when the estimate's `t`
/// has another origin (`estimate gps` counts `t` from the first fix).
/// [`T_LOG`] is what lines an estimate up with the log it came from.
pub const T_LOG: &str = "t_log";

/// Every canonical measurement column (DESIGN.md), in canonical order.
pub const CANONICAL: &[Column] = &[
    c("t", Quantity::Time, "sample time"),
    c("gyro_x", Quantity::AngularRate, "body roll rate"),
    c("gyro_y", Quantity::AngularRate, "body pitch rate"),
    c("gyro_z", Quantity::AngularRate, "body yaw rate"),
    c(
        "gyro_y45",
        Quantity::AngularRate,
        "gyro on body y turned +45 deg about x",
    ),
    c(
        "gyro_z45",
        Quantity::AngularRate,
        "gyro on body z turned +45 deg about x",
    ),
    c("acc_x", Quantity::Acceleration, "specific force, body x"),
    c("acc_y", Quantity::Acceleration, "specific force, body y"),
    c(
        "acc_z",
        Quantity::Acceleration,
        "specific force, body z (-9.81 at rest, level)",
    ),
    c(
        "speed",
        Quantity::Speed,
        "wheel speed (vehicle speed from the wheel encoder)",
    ),
    c("lat", Quantity::GeodeticDeg, "GNSS latitude (WGS84)"),
    c("lon", Quantity::GeodeticDeg, "GNSS longitude (WGS84)"),
    c("alt", Quantity::Length, "GNSS or barometric altitude"),
    c("gnss_speed", Quantity::Speed, "GNSS ground speed"),
    c("course", Quantity::Heading, "GNSS course over ground"),
    c(
        "wheel_speed_fl",
        Quantity::AngularRate,
        "front-left wheel angular speed",
    ),
    c(
        "wheel_speed_fr",
        Quantity::AngularRate,
        "front-right wheel angular speed",
    ),
    c(
        "wheel_speed_rl",
        Quantity::AngularRate,
        "rear-left wheel angular speed",
    ),
    c(
        "wheel_speed_rr",
        Quantity::AngularRate,
        "rear-right wheel angular speed",
    ),
    c(
        "drive_torque",
        Quantity::Torque,
        "total wheel torque (drive positive, brake negative)",
    ),
];

/// Estimated / reference quantities that are not sensor channels. Each may
/// appear bare (an estimate) or with [`REF_SUFFIX`] (the truth).
pub const ESTIMATES: &[Column] = &[
    c(
        "t_log",
        Quantity::Time,
        "the input log's own time of the row (t counts from the first fix)",
    ),
    c(
        "roll",
        Quantity::Angle,
        "absolute roll from gravity's vertical, positive right",
    ),
    c("pitch", Quantity::Angle, "pitch, positive nose up"),
    c("yaw", Quantity::Heading, "heading, clockwise from north"),
    c(
        "road_roll",
        Quantity::Angle,
        "roll relative to the road surface (roll - bank)",
    ),
    c(
        "bank",
        Quantity::Angle,
        "road bank, positive right side low",
    ),
    c("slope", Quantity::Angle, "road slope, positive uphill"),
    c(
        "acc_long",
        Quantity::Acceleration,
        "road-plane longitudinal acceleration",
    ),
    c(
        "acc_lat",
        Quantity::Acceleration,
        "road-plane lateral acceleration, positive right",
    ),
    c(
        "curvature",
        Quantity::Curvature,
        "path curvature, positive turning right",
    ),
    c("pos_n", Quantity::Length, "position north of the origin"),
    c("pos_e", Quantity::Length, "position east of the origin"),
    c("pos_d", Quantity::Length, "position below the origin"),
];

/// Look a column up by name in [`CANONICAL`] and [`ESTIMATES`], ignoring a
/// trailing [`REF_SUFFIX`] and a method-specific suffix after a known stem
/// (`roll_hf` is an angle like `roll`).
pub fn lookup(name: &str) -> Option<&'static Column> {
    let bare = name.strip_suffix(REF_SUFFIX).unwrap_or(name);
    let exact = CANONICAL.iter().chain(ESTIMATES).find(|c| c.name == bare);
    exact.or_else(|| {
        ESTIMATES
            .iter()
            .filter(|c| {
                bare.len() > c.name.len()
                    && bare.starts_with(c.name)
                    && bare.as_bytes()[c.name.len()] == b'_'
            })
            .max_by_key(|c| c.name.len())
    })
}

/// Quantity of a column by name; [`Quantity::Other`] when unknown.
pub fn quantity_of(name: &str) -> Quantity {
    lookup(name).map_or(Quantity::Other, |c| c.quantity)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique() {
        let all: &[&[Column]] = &[CANONICAL, ESTIMATES];
        for (i, a) in all.iter().flat_map(|s| s.iter()).enumerate() {
            for b in all.iter().flat_map(|s| s.iter()).skip(i + 1) {
                assert_ne!(a.name, b.name);
            }
        }
    }

    #[test]
    fn lookup_strips_suffixes() {
        assert_eq!(quantity_of("roll_ref"), Quantity::Angle);
        assert_eq!(quantity_of("roll_hf"), Quantity::Angle);
        assert_eq!(quantity_of("yaw_ref"), Quantity::Heading);
        assert_eq!(quantity_of("gyro_x"), Quantity::AngularRate);
        assert_eq!(quantity_of("road_roll"), Quantity::Angle);
        assert_eq!(quantity_of("whatever"), Quantity::Other);
    }
}
