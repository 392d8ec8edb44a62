//! Progress bars and quiet mode, shared by the commands.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// What the user asked of the terminal.
#[derive(Debug, Clone, Copy)]
pub struct Ui {
    /// `--quiet`: no progress, no chatter.
    pub quiet: bool,
}

impl Ui {
    /// A bar on stderr from 0 to 1000 (permille), hidden when quiet or when
    /// stderr is not a terminal (indicatif checks).
    pub fn bar(&self, what: &str) -> ProgressBar {
        let target = if self.quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let bar = ProgressBar::with_draw_target(Some(1000), target);
        bar.set_style(
            ProgressStyle::with_template("{msg:>12} [{bar:40}] {percent:>3}% {elapsed_precise}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.set_message(what.to_string());
        bar
    }

    /// Print a line to stdout unless quiet.
    pub fn say(&self, text: &str) {
        if !self.quiet {
            println!("{text}");
        }
    }

    /// A line for the user: on stdout, or on stderr when stdout carries
    /// `--json` output (so it stays parseable); muted by `--quiet`.
    pub fn tell(&self, text: &str, json: bool) {
        if !json {
            self.say(text)
        } else if !self.quiet {
            eprintln!("{text}")
        }
    }

    /// A warning: the work went on but its result deserves a look. On
    /// stderr, so `--json` output on stdout stays clean; muted by `--quiet`.
    pub fn warn(&self, text: &str) {
        if !self.quiet {
            eprintln!("warning: {text}");
        }
    }
}
