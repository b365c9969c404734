//! Progress bars for long work: shown on a terminal, silent in pipes.
//!
//! The library reports progress to a [`lrc::progress::Progress`] sink; this
//! is the binary's sink. indicatif already draws nothing when its target is
//! not a terminal; this module fixes the style once so every pass's bar
//! looks alike, and hides bars when `LRC_NO_PROGRESS` is set (tests, CI
//! logs).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use lrc::progress::{Counter, Progress};

/// Bars on standard error when it is a terminal and `LRC_NO_PROGRESS` is
/// unset.
pub struct Bars {
    visible: bool,
}

impl Bars {
    pub fn from_env() -> Bars {
        Bars {
            visible: std::io::stderr().is_terminal()
                && std::env::var_os("LRC_NO_PROGRESS").is_none(),
        }
    }

    /// A bar over `len` steps, labelled `what`.
    pub fn bar(&self, len: u64, what: &str) -> ProgressBar {
        let target = if self.visible {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let bar = ProgressBar::with_draw_target(Some(len), target);
        let style =
            ProgressStyle::with_template("{msg:>12} [{bar:30}] {pos}/{len} {elapsed_precise}")
                .expect("the template is valid")
                .progress_chars("=> ");
        bar.set_style(style);
        bar.set_message(what.to_string());
        bar
    }
}

/// A bar that clears itself when its stage ends.
struct Stage(ProgressBar);

impl Counter for Stage {
    fn inc(&self, n: u64) {
        self.0.inc(n);
    }
}

impl Drop for Stage {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

impl Progress for Bars {
    fn stage(&self, what: &str, len: u64) -> Box<dyn Counter + '_> {
        Box::new(Stage(self.bar(len, what)))
    }
}
