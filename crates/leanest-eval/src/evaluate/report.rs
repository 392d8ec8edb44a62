//! Evaluation as text: an aligned plain table for the terminal and a
//! Markdown table for READMEs. ESR is shown in percent, as the papers do.

use super::{Evaluation, PairScore};

const HEADER: [&str; 8] = [
    "column",
    "n",
    "RMSE",
    "peak",
    "peak t [s]",
    "ESR [%]",
    "bias",
    "unit",
];

/// About four significant digits, scientific outside [1e-3, 1e5).
fn num(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 {
        return "0".to_string();
    }
    let sci = format!("{x:.3e}");
    if !(1e-3..1e5).contains(&a) {
        return sci;
    }
    // The decimal exponent after rounding to four digits (0.099999 rounds to
    // 1.000e-1), so the fixed form keeps exactly four significant digits.
    let exponent: i32 = sci
        .rsplit_once('e')
        .and_then(|(_, e)| e.parse().ok())
        .unwrap_or(0);
    let decimals = (3 - exponent).clamp(0, 6) as usize;
    format!("{x:.decimals$}")
}

fn cells(p: &PairScore) -> [String; 8] {
    let dash = || "-".to_string();
    match &p.metrics {
        Some(m) => [
            p.column.clone(),
            m.n.to_string(),
            num(m.rmse),
            num(m.peak),
            p.peak_t.map_or_else(dash, |t| format!("{t:.3}")),
            m.esr.map_or_else(dash, |e| num(100.0 * e)),
            num(m.mean),
            p.unit.clone(),
        ],
        None => [
            p.column.clone(),
            "0".to_string(),
            dash(),
            dash(),
            dash(),
            dash(),
            dash(),
            p.unit.clone(),
        ],
    }
}

impl Evaluation {
    fn rows(&self) -> Vec<[String; 8]> {
        self.pairs.iter().map(cells).collect()
    }

    fn footer(&self) -> String {
        let mut s = format!(
            "{} vs {}, t = {} .. {} s (warm-up {} s)",
            self.estimate, self.truth, self.window[0], self.window[1], self.warmup
        );
        if !self.unpaired.is_empty() {
            s.push_str(&format!(
                "; not scored (no reference): {}",
                self.unpaired.join(", ")
            ));
        }
        s
    }

    /// A plain text table, columns aligned, the first left-aligned and the
    /// numbers right-aligned, followed by a line naming the logs and window.
    pub fn to_table(&self) -> String {
        let rows = self.rows();
        let mut width: Vec<usize> = HEADER.iter().map(|h| h.len()).collect();
        for r in &rows {
            for (w, c) in width.iter_mut().zip(r) {
                *w = (*w).max(c.len());
            }
        }
        let line = |cells: &[String]| {
            let mut s = String::new();
            for (i, (c, w)) in cells.iter().zip(&width).enumerate() {
                if i == 0 || i == cells.len() - 1 {
                    s.push_str(&format!("{c:<w$}"));
                } else {
                    s.push_str(&format!("{c:>w$}"));
                }
                if i + 1 < cells.len() {
                    s.push_str("  ");
                }
            }
            s.trim_end().to_string() + "\n"
        };
        let header: Vec<String> = HEADER.iter().map(|h| h.to_string()).collect();
        let mut out = line(&header);
        for r in &rows {
            out.push_str(&line(r));
        }
        out.push_str(&self.footer());
        out.push('\n');
        out
    }

    /// A Markdown (GitHub) table with the same content as [`Self::to_table`].
    pub fn to_markdown(&self) -> String {
        let mut out = format!("| {} |\n", HEADER.join(" | "));
        out.push_str("|:---|");
        out.push_str(&"---:|".repeat(HEADER.len() - 2));
        out.push_str(":---|\n");
        for r in self.rows() {
            out.push_str(&format!("| {} |\n", r.join(" | ")));
        }
        out.push('\n');
        out.push_str(&self.footer());
        out.push('\n');
        out
    }
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn four_significant_digits() {
        assert_eq!(num(1.23456), "1.235");
        assert_eq!(num(123.456), "123.5");
        assert_eq!(num(-0.0123456), "-0.01235");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(1.5e-6), "1.500e-6");
        assert_eq!(num(0.09999999999999962), "0.1000");
        assert_eq!(num(99999.0), "99999");
    }
}
