//! Progress bars on stderr (indicatif), hidden by `--quiet` or when stderr is not a
//! terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar counting planner calls.
pub fn calls_bar(quiet: bool, label: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(
        None,
        if quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        },
    );
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} calls ({per_sec}, eta {eta}) {msg}")
            .expect("a valid template"),
    );
    bar.set_prefix(label.to_string());
    bar
}
