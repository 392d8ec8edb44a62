//! Where the IMU channels sit in a log's rows, and one [`ImuSample`] per row.

use leanest_core::kinematics::Body;
use leanest_core::roll::ImuSample;

use super::error::ImuError;
use super::method::ImuMethod;

/// Column positions of the channels the roll estimators read (`None`: the
/// log has no such column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ImuColumns {
    /// `gyro_x`.
    pub gyro_x: Option<usize>,
    /// `gyro_y`.
    pub gyro_y: Option<usize>,
    /// `gyro_z`.
    pub gyro_z: Option<usize>,
    /// `gyro_y45`.
    pub gyro_y45: Option<usize>,
    /// `gyro_z45`.
    pub gyro_z45: Option<usize>,
    /// `acc_x`, `acc_y`, `acc_z`.
    pub acc: [Option<usize>; 3],
    /// `speed`.
    pub speed: Option<usize>,
}

impl ImuColumns {
    /// Find the channels among `names` (a log header after mapping).
    pub fn from_names<S: AsRef<str>>(names: &[S]) -> Self {
        let at = |n: &str| names.iter().position(|x| x.as_ref() == n);
        ImuColumns {
            gyro_x: at("gyro_x"),
            gyro_y: at("gyro_y"),
            gyro_z: at("gyro_z"),
            gyro_y45: at("gyro_y45"),
            gyro_z45: at("gyro_z45"),
            acc: [at("acc_x"), at("acc_y"), at("acc_z")],
            speed: at("speed"),
        }
    }

    /// Check that `method` can run on a log with header `names`
    /// ([`ImuError::MissingColumns`] names what is missing and what is there).
    pub fn check<S: AsRef<str>>(
        names: &[S],
        method: ImuMethod,
        file: &str,
    ) -> Result<(), ImuError> {
        let has = |c: &str| names.iter().any(|n| n.as_ref() == c);
        let missing = method.missing(&has);
        if missing.is_empty() {
            return Ok(());
        }
        Err(ImuError::MissingColumns {
            file: file.to_string(),
            method: method.name(),
            needs: method.needs(),
            missing,
            has: names.iter().map(|n| n.as_ref().to_string()).collect(),
        })
    }

    /// The sample of one row (`values` in header order; NaN is no sample),
    /// held over `dt` seconds. `None` when the row carries no IMU or speed
    /// channel at all (a GNSS-only row): the caller keeps accumulating `dt`.
    // Inlined across crates: the bindings' batch calls it once per row,
    // and a call returns the 136-byte sample through memory.
    #[inline]
    pub fn sample(&self, values: &[f64], dt: f64) -> Option<ImuSample> {
        let get = |i: Option<usize>| {
            i.and_then(|i| values.get(i).copied())
                .filter(|v| !v.is_nan())
        };
        let acc = match self.acc.map(get) {
            [Some(x), Some(y), Some(z)] => Some(Body { x, y, z }),
            _ => None,
        };
        let s = ImuSample {
            dt,
            gyro_x: get(self.gyro_x).unwrap_or(f64::NAN),
            gyro_y: get(self.gyro_y),
            gyro_z: get(self.gyro_z),
            gyro_y45: get(self.gyro_y45),
            gyro_z45: get(self.gyro_z45),
            acc,
            speed: get(self.speed),
        };
        let any = !s.gyro_x.is_nan()
            || s.gyro_y.is_some()
            || s.gyro_z.is_some()
            || s.gyro_y45.is_some()
            || s.gyro_z45.is_some()
            || s.acc.is_some()
            || s.speed.is_some();
        any.then_some(s)
    }
}
