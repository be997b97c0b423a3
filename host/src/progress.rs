//! Progress bars on stderr (indicatif), hidden by `--quiet` or when stderr is not a
//! terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar counting planner calls.
pub fn calls_bar(quiet: bool, label: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(None, target(quiet));
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} calls ({per_sec}, eta {eta}) {msg}")
            .expect("a valid template"),
    );
    bar.set_prefix(label.to_string());
    bar
}

/// A bar counting the bytes of a download of `len` bytes, starting at `start`.
pub fn bytes_bar(quiet: bool, label: &str, len: u64, start: u64) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), target(quiet));
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} {wide_bar} {bytes}/{total_bytes} ({bytes_per_sec}, eta {eta})",
        )
        .expect("a valid template"),
    );
    bar.set_prefix(label.to_string());
    bar.set_position(start);
    bar
}

/// Where bars draw: stderr, or nowhere with `--quiet` (indicatif hides them itself when
/// stderr is not a terminal).
fn target(quiet: bool) -> ProgressDrawTarget {
    match quiet {
        true => ProgressDrawTarget::hidden(),
        false => ProgressDrawTarget::stderr(),
    }
}
