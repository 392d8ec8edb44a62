//! Column mapping: read a foreign log without editing it, by naming which of
//! its columns makes each canonical column and in which unit.
//!
//! A mapped value is `si = factor(unit) * (scale * raw + offset)`: scale
//! (an axis sign flip, a gain) and offset (a bias) are in the file's own
//! unit, the factor then takes that unit to the canonical column's (see
//! [`super::units`]). Columns the mapping does not use pass through under
//! their own names, unchanged. A source column that feeds a target is
//! renamed, not duplicated; one source may feed several targets.
//!
//! TOML form:
//!
//! ```toml
//! [columns]
//! t = { from = "time", unit = "ms" }
//! gyro_x = { from = "wx", unit = "deg/s" }
//! acc_y = { from = "ay", unit = "g", scale = -1.0 }
//! roll_ref = "phi"            # short form: rename only, already SI
//! ```
//!
//! Flag form: `TARGET=SOURCE[:UNIT[:SCALE[:OFFSET]]]`, e.g. `gyro_x=wx:deg/s`.

use super::error::{LogError, MappingError};
use super::units::conversion_factor;

/// Where one canonical column comes from.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnSource {
    /// Column name in the foreign file.
    pub from: String,
    /// Unit symbol of the source values (`1` for none).
    pub unit: String,
    /// Multiplier applied in the source unit (e.g. -1 to flip an axis).
    pub scale: f64,
    /// Added after the scale, in the source unit.
    pub offset: f64,
    /// Unit factor to the target's unit, checked when the entry was made.
    factor: f64,
}

impl ColumnSource {
    /// A checked source for `target`: the unit must be known and measure the
    /// target's quantity, the scale finite and non-zero, the offset finite.
    pub fn new(
        target: &str,
        from: &str,
        unit: &str,
        scale: f64,
        offset: f64,
    ) -> Result<Self, MappingError> {
        let factor = conversion_factor(target, unit)?;
        if !scale.is_finite() || scale == 0.0 {
            return Err(MappingError::BadParameter {
                target: target.to_string(),
                name: "scale",
                value: scale,
            });
        }
        if !offset.is_finite() {
            return Err(MappingError::BadParameter {
                target: target.to_string(),
                name: "offset",
                value: offset,
            });
        }
        Ok(Self {
            from: from.to_string(),
            unit: unit.trim().to_string(),
            scale,
            offset,
            factor,
        })
    }

    /// Converted value `factor * (scale * raw + offset)`; the identity steps
    /// are skipped so an unconverted value keeps every bit (including the
    /// sign of zero).
    pub fn convert(&self, raw: f64) -> f64 {
        let mut v = raw;
        if self.scale != 1.0 {
            v *= self.scale;
        }
        if self.offset != 0.0 {
            v += self.offset;
        }
        if self.factor != 1.0 {
            v *= self.factor;
        }
        v
    }
}

/// Canonical name -> source column, unit, scale and offset.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ColumnMapping {
    entries: Vec<(String, ColumnSource)>,
}

/// One column of a log as read through a mapping.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct OutputColumn {
    /// Name in the log.
    pub name: String,
    /// 0-based field in the file.
    pub field: usize,
    /// Conversion, `None` for a pass-through.
    pub source: Option<ColumnSource>,
}

impl ColumnMapping {
    /// No mapping: every column passes through as it is.
    pub fn identity() -> Self {
        Self::default()
    }

    /// True when nothing is mapped.
    pub fn is_identity(&self) -> bool {
        self.entries.is_empty()
    }

    /// The entries, in the order they were added.
    pub fn entries(&self) -> &[(String, ColumnSource)] {
        &self.entries
    }

    /// The source of `target`, if mapped.
    pub fn get(&self, target: &str) -> Option<&ColumnSource> {
        self.entries
            .iter()
            .find(|(t, _)| t == target)
            .map(|(_, s)| s)
    }

    /// Add an entry; naming a target a second time with another source is
    /// an error ([`MappingError::TwoSources`]), the same source again replaces
    /// the unit and scale.
    pub fn add(&mut self, target: &str, source: ColumnSource) -> Result<(), MappingError> {
        match self.entries.iter_mut().find(|(t, _)| t == target) {
            Some((_, old)) if old.from != source.from => Err(MappingError::TwoSources {
                target: target.to_string(),
                first: old.from.clone(),
                second: source.from,
            }),
            Some((_, old)) => {
                *old = source;
                Ok(())
            }
            None => {
                self.entries.push((target.to_string(), source));
                Ok(())
            }
        }
    }

    /// Entries of `over` replace those of `self` with the same target (flags
    /// given on the command line win over a mapping file).
    pub fn merged_with(mut self, over: ColumnMapping) -> Self {
        for (target, source) in over.entries {
            match self.entries.iter_mut().find(|(t, _)| *t == target) {
                Some((_, old)) => *old = source,
                None => self.entries.push((target, source)),
            }
        }
        self
    }

    /// Parse `--map` flags (each `TARGET=SOURCE[:UNIT[:SCALE[:OFFSET]]]`)
    /// and merge them over `self`. Two flags for one target with different
    /// sources are an error.
    pub fn with_flags<S: AsRef<str>>(self, flags: &[S]) -> Result<Self, MappingError> {
        let mut over = ColumnMapping::identity();
        for flag in flags {
            let (target, source) = Self::parse_flag(flag.as_ref())?;
            over.add(&target, source)?;
        }
        Ok(self.merged_with(over))
    }

    /// Parse one flag `TARGET=SOURCE[:UNIT[:SCALE[:OFFSET]]]`. The unit
    /// defaults to `1` (no conversion), the scale to 1, the offset to 0.
    pub fn parse_flag(flag: &str) -> Result<(String, ColumnSource), MappingError> {
        let bad = |reason: &str| MappingError::BadFlag {
            flag: flag.to_string(),
            reason: reason.to_string(),
        };
        let (target, rest) = flag.split_once('=').ok_or_else(|| bad("no `=`"))?;
        let target = target.trim();
        if target.is_empty() {
            return Err(bad("no target column before `=`"));
        }
        let mut parts = rest.split(':');
        let from = parts.next().unwrap_or("").trim();
        if from.is_empty() {
            return Err(bad("no source column after `=`"));
        }
        let unit = match parts.next().map(str::trim) {
            None | Some("") => "1",
            Some(u) => u,
        };
        let mut number = |what: &str| -> Result<Option<f64>, MappingError> {
            match parts.next().map(str::trim) {
                None => Ok(None),
                Some(text) => text
                    .parse::<f64>()
                    .map(Some)
                    .map_err(|_| bad(&format!("{what} `{text}` is not a number"))),
            }
        };
        let scale = number("scale")?.unwrap_or(1.0);
        let offset = number("offset")?.unwrap_or(0.0);
        if parts.next().is_some() {
            return Err(bad("too many `:` fields"));
        }
        let source = ColumnSource::new(target, from, unit, scale, offset)?;
        Ok((target.to_string(), source))
    }

    /// The log's columns for a file with this `header`: mapped targets take
    /// the place of their source, other columns pass through, `t` first.
    pub(crate) fn resolve(
        &self,
        header: &[String],
        file: &str,
    ) -> Result<Vec<OutputColumn>, LogError> {
        let mut targets_of: Vec<Vec<usize>> = vec![Vec::new(); header.len()];
        for (i, (target, source)) in self.entries.iter().enumerate() {
            let field = header
                .iter()
                .position(|h| *h == source.from)
                .ok_or_else(|| LogError::UnknownSourceColumn {
                    file: file.to_string(),
                    target: target.clone(),
                    from: source.from.clone(),
                    available: header.to_vec(),
                })?;
            targets_of[field].push(i);
        }
        let mut out = Vec::with_capacity(header.len() + self.entries.len());
        for (field, name) in header.iter().enumerate() {
            if targets_of[field].is_empty() {
                if let Some((target, source)) = self.entries.iter().find(|(t, _)| t == name) {
                    return Err(LogError::TargetShadowsColumn {
                        file: file.to_string(),
                        target: target.clone(),
                        from: source.from.clone(),
                    });
                }
                out.push(OutputColumn {
                    name: name.clone(),
                    field,
                    source: None,
                });
            }
            for &i in &targets_of[field] {
                let (target, source) = &self.entries[i];
                out.push(OutputColumn {
                    name: target.clone(),
                    field,
                    source: Some(source.clone()),
                });
            }
        }
        let t = out
            .iter()
            .position(|c| c.name == leanest_core::columns::T)
            .ok_or_else(|| LogError::MissingTime {
                file: file.to_string(),
                columns: out.iter().map(|c| c.name.clone()).collect(),
            })?;
        let time = out.remove(t);
        out.insert(0, time);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(cols: &[OutputColumn]) -> Vec<&str> {
        cols.iter().map(|c| c.name.as_str()).collect()
    }

    #[test]
    fn flag_forms() {
        let (t, s) = ColumnMapping::parse_flag("acc_y=ay:g:-1:0.5").expect("valid");
        assert_eq!(t, "acc_y");
        // -1 g * (raw) + 0.5 g: raw 1 g gives -0.5 g.
        assert!((s.convert(1.0) + 0.5 * leanest_core::G).abs() < 1e-12);
        let (_, s) = ColumnMapping::parse_flag("roll_ref=phi").expect("valid");
        assert_eq!(s.convert(-0.0).to_bits(), (-0.0f64).to_bits());
        for bad in [
            "roll",
            "=phi",
            "roll=",
            "a=b:1:x",
            "a=b:1:1:1:1",
            "speed=v:deg",
        ] {
            assert!(ColumnMapping::parse_flag(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn resolve_renames_and_moves_time_first() {
        let m = ColumnMapping::identity()
            .with_flags(&["t=time:ms", "roll=phi:deg", "roll_ref=phi:deg"])
            .expect("valid");
        let header: Vec<String> = ["phi", "x", "time"].iter().map(|s| s.to_string()).collect();
        let cols = m.resolve(&header, "f").expect("resolves");
        assert_eq!(names(&cols), ["t", "roll", "roll_ref", "x"]);
        assert_eq!(cols[0].field, 2);
    }

    #[test]
    fn resolve_errors() {
        let header: Vec<String> = ["t", "wx"].iter().map(|s| s.to_string()).collect();
        let m = ColumnMapping::identity()
            .with_flags(&["gyro_x=wy"])
            .expect("valid");
        assert!(matches!(
            m.resolve(&header, "f"),
            Err(LogError::UnknownSourceColumn { .. })
        ));
        let m = ColumnMapping::identity()
            .with_flags(&["t=wx"])
            .expect("valid");
        assert!(matches!(
            m.resolve(&header, "f"),
            Err(LogError::TargetShadowsColumn { .. })
        ));
        assert!(matches!(
            ColumnMapping::identity().with_flags(&["gyro_x=wx", "gyro_x=wy"]),
            Err(MappingError::TwoSources { .. })
        ));
    }
}
