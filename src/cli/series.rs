//! Series input of `moments` and `classify`: a `.pvd`, a directory of snapshots or a glob
//! pattern, processed one snapshot at a time into an output directory (one output per
//! snapshot, `series.pvd`, `series.csv`, `series.png`/`.svg`; docs/io.md § Series).

use super::input::InputArgs;
pub use super::series_table::Kind;
use super::series_table::{self, Summary};
use super::usage;
use crate::io;
use anyhow::Context;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The flags of a series run, shared by `moments` and `classify`.
#[derive(clap::Args, Debug, Clone)]
pub struct SeriesArgs {
    /// For a series input: the format of the per-snapshot outputs in the -o directory: vtu
    /// (default), csv or npz. A single input file takes its format from -o's extension.
    #[arg(long, value_name = "FORMAT", value_parser = ["vtu", "csv", "npz"])]
    pub format: Option<String>,
    /// For a series input: draw no series.png/series.svg.
    #[arg(long)]
    pub no_figures: bool,
}

/// Extensions of the snapshot files a directory may hold.
const SNAPSHOT_EXTENSIONS: [&str; 6] = ["csv", "vtu", "vtp", "vtk", "pvtu", "npz"];

/// The files the series run writes beside the snapshots' outputs.
const RESERVED: [&str; 4] = ["series.csv", "series.pvd", "series.png", "series.svg"];

/// A series of snapshot files with their times.
#[derive(Debug)]
pub struct Series {
    /// The snapshot files, in order.
    pub files: Vec<PathBuf>,
    /// The times from a `.pvd`; None for a directory or a glob (index 0, 1, 2, … is used).
    pub times: Option<Vec<f64>>,
}

/// True when `path` names a series: a `.pvd`, a directory, or a glob pattern (`*`, `?`, `[`)
/// that is not the name of an existing file.
pub fn names_series(path: &Path) -> bool {
    is_pvd(path) || path.is_dir() || is_pattern(path)
}

fn is_pvd(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("pvd"))
}

fn is_pattern(path: &Path) -> bool {
    !path.exists() && path.to_string_lossy().contains(['*', '?', '['])
}

impl Series {
    /// The series `path` names (a `.pvd`, a directory, or a glob pattern matching no existing
    /// file of that name), or None for a single file.
    pub fn of(path: &Path) -> anyhow::Result<Option<Series>> {
        if !names_series(path) {
            return Ok(None);
        }
        if is_pvd(path) {
            let entries = io::vtk_xml::read_pvd(path)?;
            let (times, files) = entries.into_iter().unzip();
            return Ok(Some(Series {
                files,
                times: Some(times),
            }));
        }
        if path.is_dir() {
            return Ok(Some(Series {
                files: directory(path)?,
                times: None,
            }));
        }
        if is_pattern(path) {
            return Ok(Some(Series {
                files: glob(&path.to_string_lossy())?,
                times: None,
            }));
        }
        Ok(None)
    }

    /// The snapshots' times: the `.pvd`'s, else 0, 1, 2, ….
    pub fn times(&self) -> Vec<f64> {
        match &self.times {
            Some(t) => t.clone(),
            None => (0..self.files.len()).map(|k| k as f64).collect(),
        }
    }
}

/// The snapshot files of one known extension in `dir`, sorted by name (hidden files left out).
fn directory(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut by_ext: BTreeMap<String, Vec<PathBuf>> = BTreeMap::new();
    let entries = std::fs::read_dir(dir).map_err(|e| crate::Error::io(dir, e))?;
    for entry in entries {
        let path = entry.map_err(|e| crate::Error::io(dir, e))?.path();
        let hidden = path
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with('.'));
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        if let Some(ext) = ext.filter(|e| SNAPSHOT_EXTENSIONS.contains(&e.as_str()))
            && !hidden
            && path.is_file()
        {
            by_ext.entry(ext).or_default().push(path);
        }
    }
    match by_ext.len() {
        0 => Err(usage(format!(
            "{}: no snapshot files (.csv, .vtu, .vtp, .vtk, .pvtu, .npz) in this directory",
            dir.display()
        ))),
        1 => {
            let mut files = by_ext.into_values().next().unwrap_or_default();
            files.sort_by(|a, b| a.file_name().cmp(&b.file_name()));
            Ok(files)
        }
        _ => {
            let exts: Vec<String> = by_ext.keys().map(|e| format!(".{e}")).collect();
            Err(usage(format!(
                "{}: the directory holds snapshot files of several formats ({}); name one with \
                 a quoted glob such as '{}'",
                dir.display(),
                exts.join(", "),
                dir.join(format!("*{}", exts[0])).display()
            )))
        }
    }
}

/// The files matching a glob pattern, sorted by path.
fn glob(pattern: &str) -> anyhow::Result<Vec<PathBuf>> {
    let paths = ::glob::glob(pattern)
        .map_err(|e| usage(format!("`{pattern}` is not a valid glob pattern: {e}")))?;
    let mut files = Vec::new();
    for p in paths {
        let p = p.map_err(|e| {
            let path = e.path().to_path_buf();
            crate::Error::io(path, e.into())
        })?;
        if p.is_file() {
            files.push(p);
        }
    }
    if files.is_empty() {
        return Err(usage(format!(
            "no file matches `{pattern}` (neither a file nor a glob pattern of files)"
        )));
    }
    files.sort();
    Ok(files)
}

/// The --boundary files of snapshot k: each --boundary is one file for every snapshot, or a
/// series of as many files as the input, matched by position.
fn boundaries(paths: &[PathBuf], n: usize) -> anyhow::Result<Vec<Vec<PathBuf>>> {
    let mut per = vec![Vec::new(); n];
    for b in paths {
        match Series::of(b)? {
            Some(s) if s.files.len() != n => {
                return Err(usage(format!(
                    "--boundary {}: a series of {} files, but the input has {n} snapshots \
                     (a boundary series is matched to the input by position)",
                    b.display(),
                    s.files.len()
                )));
            }
            Some(s) => {
                for (k, f) in s.files.into_iter().enumerate() {
                    per[k].push(f);
                }
            }
            None => per.iter_mut().for_each(|p| p.push(b.clone())),
        }
    }
    Ok(per)
}

/// The output of each snapshot, `out/<input stem>.<format>`; refuses names that collide with
/// each other, with series.*, or with an input file.
fn outputs(
    series: &Series,
    out: &Path,
    ext: &str,
    inputs: &[PathBuf],
) -> anyhow::Result<Vec<PathBuf>> {
    let canonical = |p: &Path| std::fs::canonicalize(p).ok();
    let inputs: Vec<PathBuf> = inputs.iter().filter_map(|p| canonical(p)).collect();
    let mut seen: BTreeMap<String, &Path> = BTreeMap::new();
    let mut files = Vec::new();
    for f in &series.files {
        let stem = f.file_stem().map(|s| s.to_string_lossy().into_owned());
        let Some(stem) = stem.filter(|s| !s.is_empty()) else {
            return Err(usage(format!(
                "{}: a snapshot without a file name",
                f.display()
            )));
        };
        let name = format!("{stem}.{ext}");
        if RESERVED.contains(&name.as_str()) {
            return Err(usage(format!(
                "{}: its output {name} would overwrite the series' own {name}; rename the \
                 snapshot or choose another --format",
                f.display()
            )));
        }
        if let Some(other) = seen.insert(name.clone(), f) {
            return Err(usage(format!(
                "{} and {} would both be written to {} (outputs are named after the input's stem)",
                other.display(),
                f.display(),
                out.join(&name).display()
            )));
        }
        let path = out.join(&name);
        if canonical(&path).is_some_and(|p| inputs.contains(&p)) {
            return Err(usage(format!(
                "{}: the output would overwrite an input file; choose another -o directory",
                path.display()
            )));
        }
        files.push(path);
    }
    Ok(files)
}

/// How often series.csv and series.pvd are rewritten while a series runs (and always after
/// the last snapshot, or the snapshots done when one fails): each rewrite is two synced files,
/// which would otherwise cost small snapshots more than their own work.
const REWRITE: Duration = Duration::from_secs(1);

/// Run `snapshot(input, output)` on every snapshot of `series` in order, one at a time,
/// rewriting `series.csv` and `series.pvd` for the snapshots done at least every [`REWRITE`],
/// at the end and when a snapshot fails, and drawing the figure at the end.
pub fn run(
    series: &Series,
    input: &InputArgs,
    flags: &SeriesArgs,
    out: &Path,
    kind: Kind,
    mut snapshot: impl FnMut(&InputArgs, &Path) -> anyhow::Result<Summary>,
) -> anyhow::Result<()> {
    let n = series.files.len();
    if out.is_file() || io::Format::of(out).is_some() && !out.is_dir() {
        return Err(usage(format!(
            "{}: for a series input, -o names a directory (the outputs are named after the \
             snapshots; their format is --format, default vtu)",
            out.display()
        )));
    }
    let ext = flags.format.as_deref().unwrap_or("vtu");
    let boundary = boundaries(&input.boundary, n)?;
    let mut inputs = series.files.clone();
    inputs.extend(boundary.iter().flatten().cloned());
    let outputs = outputs(series, out, ext, &inputs)?;
    std::fs::create_dir_all(out).map_err(|e| crate::Error::io(out, e))?;
    if series.times.is_none() {
        eprintln!(
            "note: {}: no times (not a .pvd); series.csv and series.pvd use the index 0, 1, 2, … \
             as the time",
            input.input.display()
        );
    }
    let times = series.times();
    let bar = progress(n as u64);
    let mut done: Vec<(f64, Summary)> = Vec::with_capacity(n);
    let index = |done: &[(f64, Summary)]| -> anyhow::Result<()> {
        let entries: Vec<(f64, PathBuf)> = (0..done.len())
            .map(|j| (times[j], outputs[j].clone()))
            .collect();
        io::vtk_xml::write_pvd(&out.join("series.pvd"), &entries)?;
        series_table::write_csv(&out.join("series.csv"), done, kind)
    };
    let mut written = Instant::now();
    for (k, file) in series.files.iter().enumerate() {
        let mut one = input.clone();
        one.input = file.clone();
        one.boundary = boundary[k].clone();
        let summary = match snapshot(&one, &outputs[k]) {
            Ok(s) => s,
            Err(e) => {
                bar.finish_and_clear();
                if !done.is_empty()
                    && let Err(w) = index(&done)
                {
                    eprintln!(
                        "warning: series.csv and series.pvd: {}",
                        super::one_line(&w)
                    );
                }
                let named = e
                    .chain()
                    .any(|c| c.to_string().contains(&*file.to_string_lossy()));
                let place = format!("snapshot {} of {n}", k + 1);
                return Err(if named {
                    e.context(place)
                } else {
                    e.context(format!("{place}, {}", file.display()))
                });
            }
        };
        done.push((times[k], summary));
        if k + 1 == n || written.elapsed() >= REWRITE {
            index(&done)?;
            written = Instant::now();
        }
        bar.inc(1);
        let line = series_table::line(file, &done[k].1, &outputs[k]);
        bar.suspend(|| eprintln!("{line}"));
    }
    bar.finish_and_clear();
    if !flags.no_figures {
        let index = series.times.is_none();
        series_table::figure(&out.join("series"), &done, kind, index)
            .context("drawing series.png")?;
    }
    eprintln!(
        "{n} snapshots -> {} (series.csv, series.pvd{})",
        out.display(),
        if flags.no_figures { "" } else { ", series.png" }
    );
    Ok(())
}

/// One bar over the series' snapshots, drawn only when stderr is a terminal.
fn progress(n: u64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n).with_message("snapshots");
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg} {wide_bar} {pos}/{len} ({eta})")
    {
        bar.set_style(style);
    }
    bar
}
