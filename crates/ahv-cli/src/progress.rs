//! Progress bars for long commands: drawn on a terminal's stderr, silent in `--json` mode
//! or when stderr is not a terminal.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

/// A bar of `len` steps labelled `what`; hidden when `quiet` or stderr is not a terminal.
pub fn bar(len: u64, what: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    if let Ok(style) =
        ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} ({elapsed}, eta {eta})")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    bar
}

/// The library's [`ahv::study::Progress`] as one bar, restarted for each phase.
pub struct Bars {
    bar: ProgressBar,
}

impl Bars {
    /// Bars hidden when `quiet` or stderr is not a terminal.
    pub fn new(quiet: bool) -> Bars {
        Bars {
            bar: bar(0, "", quiet),
        }
    }
}

impl ahv::study::Progress for Bars {
    fn start(&self, what: &'static str, total: u64) {
        self.bar.reset();
        self.bar.set_length(total);
        self.bar.set_message(what);
    }

    fn tick(&self) {
        self.bar.inc(1);
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
