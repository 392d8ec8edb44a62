//! The IMU benchmark's markdown tables (what the README quotes).

use super::imu::BenchReport;

impl BenchReport {
    /// The markdown tables: RMSE per method x scenario (mean over seeds),
    /// then every metric, mean and worst seed.
    pub fn to_markdown(&self) -> String {
        let mut scen: Vec<&str> = Vec::new();
        let mut meth: Vec<&str> = Vec::new();
        for c in &self.cells {
            if !scen.contains(&c.scenario.as_str()) {
                scen.push(&c.scenario);
            }
            if c.reference == "roll_ref" && !meth.contains(&c.method.as_str()) {
                meth.push(&c.method);
            }
        }
        let mut s = format!(
            "Roll error, degrees, vs `roll_ref`; mean over seeds {:?} (worst seed in the second table); first {} s (calibration) not scored. \
             Speed method and blend use the warping fitted on motorcycle-circles seed {} ({} segments, RMS {:.2} deg).\n\n",
            self.seeds, self.warmup_s, self.warping.seed, self.warping.segments, self.warping.rms_deg
        );
        s += "RMSE / peak (mean over seeds):\n\n| method |";
        for sc in &scen {
            s += &format!(" {} |", sc.trim_start_matches("motorcycle-"));
        }
        s += "\n|---|";
        s += &"---|".repeat(scen.len());
        s += "\n";
        for m in &meth {
            s += &format!("| {m} |");
            for sc in &scen {
                match self
                    .cells
                    .iter()
                    .find(|c| c.scenario == *sc && c.method == *m && c.reference == "roll_ref")
                {
                    Some(c) => s += &format!(" {:.2} / {:.1} |", c.rmse[0], c.peak[0]),
                    None => s += " - |",
                }
            }
            s += "\n";
        }
        s += "\nEvery metric (mean, worst seed):\n\n| scenario | method | reference | RMSE | RMSE worst | peak | peak worst | ESR % | ESR % worst | bias | saturated % | NaN |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for c in &self.cells {
            s += &format!(
                "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:+.2} | {:.1} | {} |\n",
                c.scenario.trim_start_matches("motorcycle-"),
                c.method,
                c.reference,
                c.rmse[0],
                c.rmse[1],
                c.peak[0],
                c.peak[1],
                100.0 * c.esr[0],
                100.0 * c.esr[1],
                c.bias,
                100.0 * c.saturated,
                if c.nan { "yes" } else { "no" }
            );
        }
        s
    }
}
