//! `leanest bench_car` (being written).

use crate::progress::Ui;
use anyhow::{bail, Result};

#[derive(clap::Args, Debug)]
pub struct Args {}

pub fn run(_args: Args, _ui: Ui) -> Result<()> {
    bail!("this command is not built yet")
}
