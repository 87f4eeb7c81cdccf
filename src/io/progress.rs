//! Progress bars for large files (on stderr, hidden when stderr is not a terminal).

use indicatif::{ProgressBar, ProgressStyle};
use std::io::Read;

/// Files with at least this many particles show a progress bar.
pub const LARGE_ROWS: u64 = 1_000_000;

/// Input files of at least this many bytes show a progress bar while read (about 10⁶ particles
/// of a 2D CSV with positions and one more column in shortest round-trip form).
pub const LARGE_BYTES: u64 = 32 << 20;

/// Rows between two progress updates.
pub const STEP: usize = 1 << 16;

/// A bar over `n` rows; hidden for fewer than [`LARGE_ROWS`].
pub fn rows(n: u64, message: &'static str) -> ProgressBar {
    if n < LARGE_ROWS {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(n).with_message(message);
    if let Ok(style) = ProgressStyle::with_template("{msg} {wide_bar} {pos}/{len} ({eta})") {
        bar.set_style(style);
    }
    bar
}

/// A bar over `n` bytes; hidden below [`LARGE_BYTES`].
pub fn bytes(n: u64, message: &'static str) -> ProgressBar {
    if n < LARGE_BYTES {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(n).with_message(message);
    if let Ok(style) =
        ProgressStyle::with_template("{msg} {wide_bar} {bytes}/{total_bytes} ({eta})")
    {
        bar.set_style(style);
    }
    bar
}

/// A reader that advances a byte progress bar.
pub struct Reader<R> {
    inner: R,
    bar: ProgressBar,
}

impl<R> Reader<R> {
    /// Wrap `inner`; `bar` counts bytes.
    pub fn new(inner: R, bar: ProgressBar) -> Self {
        Self { inner, bar }
    }
}

impl<R: Read> Read for Reader<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.bar.inc(n as u64);
        if n == 0 {
            self.bar.finish_and_clear();
        }
        Ok(n)
    }
}
