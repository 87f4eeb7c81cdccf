//! Progress bars for large files (on stderr, hidden when stderr is not a terminal).
//!
//! With the crate feature `progress` a [`Bar`] is an indicatif bar; without it (the library's
//! default, for programs and bindings that want no terminal output) every bar is hidden and
//! costs nothing.

use std::io::Read;

/// Files with at least this many particles show a progress bar.
pub const LARGE_ROWS: u64 = 1_000_000;

/// Input files of at least this many bytes show a progress bar while read (about 10⁶ particles
/// of a 2D CSV with positions and one more column in shortest round-trip form).
pub const LARGE_BYTES: u64 = 32 << 20;

/// Rows between two progress updates.
pub const STEP: usize = 1 << 16;

/// A progress bar (hidden without the `progress` feature).
#[derive(Clone, Debug)]
pub struct Bar {
    #[cfg(feature = "progress")]
    inner: indicatif::ProgressBar,
}

impl Bar {
    /// A bar that never shows.
    pub fn hidden() -> Self {
        Self {
            #[cfg(feature = "progress")]
            inner: indicatif::ProgressBar::hidden(),
        }
    }

    /// A bar over `len` units with `message` in the given indicatif `template`.
    #[cfg_attr(not(feature = "progress"), allow(unused_variables))]
    fn shown(len: u64, message: &'static str, template: &str) -> Self {
        #[cfg(feature = "progress")]
        {
            let bar = indicatif::ProgressBar::new(len).with_message(message);
            if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
                bar.set_style(style);
            }
            Self { inner: bar }
        }
        #[cfg(not(feature = "progress"))]
        Self::hidden()
    }

    /// Advance by `n` units.
    #[cfg_attr(not(feature = "progress"), allow(unused_variables))]
    pub fn inc(&self, n: u64) {
        #[cfg(feature = "progress")]
        self.inner.inc(n);
    }

    /// Set the position to `pos` units.
    #[cfg_attr(not(feature = "progress"), allow(unused_variables))]
    pub fn set_position(&self, pos: u64) {
        #[cfg(feature = "progress")]
        self.inner.set_position(pos);
    }

    /// Remove the bar from the terminal.
    pub fn finish_and_clear(&self) {
        #[cfg(feature = "progress")]
        self.inner.finish_and_clear();
    }
}

/// A bar over `n` rows; hidden for fewer than [`LARGE_ROWS`].
pub fn rows(n: u64, message: &'static str) -> Bar {
    if n < LARGE_ROWS {
        return Bar::hidden();
    }
    Bar::shown(n, message, "{msg} {wide_bar} {pos}/{len} ({eta})")
}

/// A bar over `n` bytes; hidden below [`LARGE_BYTES`].
pub fn bytes(n: u64, message: &'static str) -> Bar {
    if n < LARGE_BYTES {
        return Bar::hidden();
    }
    Bar::shown(n, message, "{msg} {wide_bar} {bytes}/{total_bytes} ({eta})")
}

/// A reader that advances a byte progress bar.
pub struct Reader<R> {
    inner: R,
    bar: Bar,
}

impl<R> Reader<R> {
    /// Wrap `inner`; `bar` counts bytes.
    pub fn new(inner: R, bar: Bar) -> Self {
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
