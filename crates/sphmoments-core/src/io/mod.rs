//! Particle files: tables of named columns, read from and written to disk.
//!
//! Every write goes to a temporary file in the target directory that is renamed into place, so
//! an interrupted run never leaves a half-written file (docs/conventions.md § 6).
//!
//! Formats follow the file extension ([`read_particles`], [`write_view`]): CSV (`.csv`), VTK XML
//! (`.vtu`, `.vtp` in; `.vtu` out), legacy VTK (`.vtk` in) and NumPy (`.npz` out).
//!
//! * [`table`] — the [`Table`] of named columns, and [`read_table`] (a file's columns as they are);
//! * [`mod@format`] — [`Format`] by extension, [`read_particles`], [`write_view`], [`write_table`];
//! * [`mod@file`] — [`atomic_write`] and [`read_bytes`];
//! * [`csv`] (reading) and [`view`] (borrowed tables, CSV writing); [`vtk_xml`] (`read` and
//!   `write`: `.vtu`/`.vtp` and `.pvd`); [`vtk_legacy`] (reading); [`npz`] (writing); [`pvtu`]
//!   (the pieces of a distributed run); [`points`], [`numfmt`], [`progress`], [`csv_part`].

pub mod csv;
pub mod csv_part;
pub mod file;
pub mod format;
pub mod npz;
pub mod numfmt;
pub mod points;
pub mod progress;
pub mod pvtu;
pub mod table;
pub mod view;
pub mod vtk_legacy;
pub mod vtk_xml;

pub use file::{SyncingFile, atomic_write, read_bytes};
pub use format::{Format, read_particles, write_table, write_view};
pub use points::VolumeSource;
pub use table::{Column, Table, read_table, retain_rows};
pub use view::{ColumnView, TableView};

/// The error for an input file of no known format (`formats` lists the known ones); PySPH's
/// own `.hdf5` dumps are named with the two routes that read them (its `.npz` ones: `npz`).
pub(crate) fn unknown_input(path: &std::path::Path, formats: &str) -> crate::error::Error {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let pysph = matches!(ext.as_deref(), Some("hdf5" | "h5"));
    let hint = if pysph {
        "; a PySPH dump (.hdf5, .npz) is read by the Python package's sphmoments.read_pysph, or converted to .vtu by `pysph dump_vtk`"
    } else {
        ""
    };
    crate::error::Error::InvalidInput(format!(
        "{}: unknown input format (use {formats}){hint}",
        path.display()
    ))
}
