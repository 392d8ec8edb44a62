//! The header blocks of a SpeedAngle `.sa` trace that describe the circuit
//! rather than the ride: the `<trackplan>` of timing lines and the
//! `<timer>` block of the logger's own line crossings.
//!
//! ```text
//! <trackplan #sectors=2>
//! 1,43.093952,-85.385591,43.093680,-85.386009    id, lat/lon of one end, lat/lon of the other
//! 2,43.095836,-85.384206,43.096324,-85.384306
//! </trackplan>
//! <timer #unit=MILE/h>
//! #2,0:32.787                                    line 2 crossed at 32.787 s
//! 67,122,40,-23,27,-24                           six numbers per crossing: not read
//! #1,1:21.638
//! ...
//! </timer>
//! ```
//!
//! The `#LINE,M:SS.mmm` times are cumulative from the session start: on the
//! Grattan file the `F` flags of the trace rows sit at row `10 t` for each
//! of them (see [`super::sa`]), so a lap is the difference between two
//! successive crossings of one line.

use super::text::{self, error, number};
use super::RideError;
use std::path::Path;

/// One timing line of a track plan: a segment between two points.
#[derive(Debug, Clone, PartialEq)]
pub struct TimingLine {
    /// The line's number in the plan.
    pub id: u32,
    /// One end, (latitude, longitude) in degrees.
    pub a: (f64, f64),
    /// The other end.
    pub b: (f64, f64),
}

/// The logger's own crossing of a timing line.
#[derive(Debug, Clone, PartialEq)]
pub struct LoggedCrossing {
    /// The line's number ([`TimingLine::id`]).
    pub line: u32,
    /// Seconds from the session start (the `#D=` time).
    pub t: f64,
}

/// What an `.sa` file says about its circuit.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SaTrackPlan {
    /// Timing lines of `<trackplan>`, in file order (empty: no plan).
    pub lines: Vec<TimingLine>,
    /// Crossings of `<timer>`, in file order.
    pub crossings: Vec<LoggedCrossing>,
}

/// `M:SS.mmm` or `H:MM:SS.mmm` (or plain seconds) to seconds.
fn clock(text: &str) -> Option<f64> {
    let mut total = 0.0;
    for part in text.trim().split(':') {
        let v: f64 = part.trim().parse().ok()?;
        if !v.is_finite() || v < 0.0 {
            return None;
        }
        total = total * 60.0 + v;
    }
    Some(total)
}

/// Read the track plan and the logger's crossings of the `.sa` file `path`.
pub fn read_sa_track_plan(path: impl AsRef<Path>) -> Result<SaTrackPlan, RideError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| RideError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    parse(path, &bytes)
}

#[derive(PartialEq)]
enum Block {
    None,
    Plan,
    Timer,
}

/// Parse the text of an `.sa` file named `path` (in errors).
pub(super) fn parse(path: &Path, bytes: &[u8]) -> Result<SaTrackPlan, RideError> {
    let text = text::utf8(path, bytes, "SA")?;
    let mut plan = SaTrackPlan::default();
    let mut block = Block::None;
    for line in text::lines(text) {
        let s = line.text.trim();
        if s.starts_with("<trace") {
            break;
        }
        if s.starts_with("<trackplan") {
            block = Block::Plan;
            continue;
        }
        if s.starts_with("<timer") {
            block = Block::Timer;
            continue;
        }
        if s.starts_with("</") {
            block = Block::None;
            continue;
        }
        if s.is_empty() {
            continue;
        }
        match block {
            Block::Plan => {
                let cells: Vec<&str> = s.split(',').collect();
                if cells.len() != 5 {
                    return Err(error(
                        path,
                        format!(
                            "SA line {}: a <trackplan> row has 5 cells (id, lat, lon, lat, lon), found {}",
                            line.no,
                            cells.len()
                        ),
                    ));
                }
                let id = cells[0].trim().parse::<u32>().map_err(|_| {
                    error(
                        path,
                        format!(
                            "SA line {}, column 1 (line id): '{}' is not a whole number",
                            line.no, cells[0]
                        ),
                    )
                })?;
                let n = |i: usize, name: &str| number(path, "SA", line.no, i + 1, name, cells[i]);
                plan.lines.push(TimingLine {
                    id,
                    a: (n(1, "lat")?, n(2, "lon")?),
                    b: (n(3, "lat")?, n(4, "lon")?),
                });
            }
            Block::Timer => {
                // Only the `#LINE,TIME` rows; the rows of numbers after each are not read.
                let Some(rest) = s.strip_prefix('#') else {
                    continue;
                };
                if rest.starts_with("unit") {
                    continue;
                }
                let parsed = rest
                    .split_once(',')
                    .and_then(|(l, t)| Some((l.trim().parse::<u32>().ok()?, clock(t)?)));
                let Some((line_id, t)) = parsed else {
                    return Err(error(
                        path,
                        format!(
                            "SA line {}: '{s}' is not a timer crossing '#LINE,M:SS.mmm'",
                            line.no
                        ),
                    ));
                };
                plan.crossings.push(LoggedCrossing { line: line_id, t });
            }
            Block::None => {}
        }
    }
    Ok(plan)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "; GMOS Trace\r\n#D=08-30-2020 14:01:51=\r\n<trackplan #sectors=2>\r\n\
1,43.093952,-85.385591,43.093680,-85.386009\r\n2,43.095836,-85.384206,43.096324,-85.384306\r\n</trackplan>\r\n\
<timer #unit=MILE/h>\r\n#2,0:32.787\r\n67,122,40,-23,27,-24\r\n#1,1:21.638\r\n0,0,0,0,0,0\r\n#2,1:02:12.5\r\n</timer>\r\n<trace #pt=1>\r\n";

    #[test]
    fn reads_lines_and_cumulative_crossings() {
        let p = parse(Path::new("x.sa"), HEAD.as_bytes()).unwrap();
        assert_eq!(p.lines.len(), 2);
        assert_eq!(p.lines[1].id, 2);
        assert_eq!(p.lines[0].b, (43.093680, -85.386009));
        let t: Vec<(u32, f64)> = p.crossings.iter().map(|c| (c.line, c.t)).collect();
        assert_eq!(t.len(), 3);
        assert_eq!(t[0].0, 2);
        assert!((t[0].1 - 32.787).abs() < 1e-9);
        assert!((t[1].1 - 81.638).abs() < 1e-9);
        assert!((t[2].1 - 3732.5).abs() < 1e-9, "H:MM:SS: {}", t[2].1);
    }

    #[test]
    fn a_bad_plan_row_names_its_line() {
        let bad = HEAD.replace("2,43.095836,", "2,43.09x,");
        let e = parse(Path::new("x.sa"), bad.as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 5") && e.contains("43.09x"), "{e}");
        let bad = HEAD.replace("#1,1:21.638", "#1,soon");
        let e = parse(Path::new("x.sa"), bad.as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 10"), "{e}");
    }

    #[test]
    fn a_file_without_plan_gives_an_empty_plan() {
        let p = parse(
            Path::new("x.sa"),
            b"#D=08-30-2020 14:01:51=\n<trace>\n1,2\n",
        )
        .unwrap();
        assert_eq!(p, SaTrackPlan::default());
    }
}
