//! Eigenvalues against speed, as rows ready to print or serialise.

use nalgebra::Complex;
use serde::ser::{Serialize, Serializer};

use super::{LinearModel, Modes};

/// The eigenvalues at one speed, in the order of [`LinearModel::eigenvalues`].
///
/// Serialises as `{"speed": v, "re": [..4], "im": [..4]}` so it needs no
/// serde support from the complex type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EigenRow {
    /// Forward speed, m/s.
    pub speed: f64,
    /// Eigenvalues, 1/s (ascending real part, a conjugate pair as `[-im, +im]`).
    pub eigenvalues: [Complex<f64>; 4],
}

impl EigenRow {
    /// Real parts, 1/s.
    pub fn re(&self) -> [f64; 4] {
        self.eigenvalues.map(|z| z.re)
    }

    /// Imaginary parts, rad/s.
    pub fn im(&self) -> [f64; 4] {
        self.eigenvalues.map(|z| z.im)
    }

    /// The eigenvalues named (weave, capsize, castering), if they have the
    /// benchmark's structure.
    pub fn modes(&self) -> Option<Modes> {
        Modes::from_eigenvalues(&self.eigenvalues)
    }

    /// True when every eigenvalue has a negative real part.
    pub fn is_stable(&self) -> bool {
        self.eigenvalues.iter().all(|z| z.re < 0.0)
    }
}

#[derive(serde::Serialize)]
struct EigenRowRepr {
    speed: f64,
    re: [f64; 4],
    im: [f64; 4],
}

impl Serialize for EigenRow {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        EigenRowRepr {
            speed: self.speed,
            re: self.re(),
            im: self.im(),
        }
        .serialize(serializer)
    }
}

/// One [`EigenRow`] per speed, in the given order.
pub fn eigen_table(model: &LinearModel, speeds: &[f64]) -> Vec<EigenRow> {
    speeds
        .iter()
        .map(|&speed| EigenRow {
            speed,
            eigenvalues: model.eigenvalues(speed),
        })
        .collect()
}
