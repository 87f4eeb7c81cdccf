//! The run's progress bar (drawn only when stderr is a terminal).

/// A bar over the run's end time `end` (s), at time `t`, shown when `show` and stderr is a
/// terminal.
pub(crate) fn bar(show: bool, end: f64, t: f64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !show || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(1000);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{bar:40} {msg} ETA {eta}") {
        bar.set_style(style);
    }
    bar.set_position((t / end * 1000.0) as u64);
    bar
}
