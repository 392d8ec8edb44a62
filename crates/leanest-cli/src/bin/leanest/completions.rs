//! `leanest completions SHELL` and `leanest man`: generated from the clap
//! definitions, so they never drift from the real command line.

use anyhow::{Context, Result};
use clap::CommandFactory;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(after_help = "Example: leanest completions bash > /etc/bash_completion.d/leanest")]
pub struct CompletionArgs {
    /// Shell to generate for.
    shell: clap_complete::Shell,
}

#[derive(clap::Args, Debug)]
#[command(after_help = "Example: leanest man --out-dir man/ && man man/leanest.1")]
pub struct ManArgs {
    /// Folder for the pages (leanest.1 and one page per subcommand).
    #[arg(long, default_value = ".")]
    out_dir: PathBuf,
}

pub fn completions(args: CompletionArgs) -> Result<()> {
    let mut cmd = crate::Cli::command();
    clap_complete::generate(args.shell, &mut cmd, "leanest", &mut std::io::stdout());
    Ok(())
}

pub fn man(args: ManArgs) -> Result<()> {
    std::fs::create_dir_all(&args.out_dir)
        .with_context(|| format!("creating {}", args.out_dir.display()))?;
    let cmd = crate::Cli::command();
    clap_mangen::generate_to(cmd, &args.out_dir)
        .with_context(|| format!("writing man pages to {}", args.out_dir.display()))?;
    println!("wrote man pages to {}", args.out_dir.display());
    Ok(())
}
