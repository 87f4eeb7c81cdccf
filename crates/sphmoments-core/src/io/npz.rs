//! NumPy `.npz` output: one 1-D array per column (`numpy.load(file)[name]`).
//!
//! Floats are `<f8`, counts `<u4`; text columns are written as `<f8` when every cell parses as a
//! number and are left out otherwise. Arrays are stored uncompressed (as `numpy.savez`). Every
//! zip entry carries the fixed modification time 1980-01-01 00:00 (the earliest a zip header can
//! hold) instead of the time of writing, so that the same table gives the same bytes.

use super::view::TableView;
use super::{Table, atomic_write, progress};
use crate::error::Error;
use npyz::WriterBuilder;
use std::io::Write;
use std::path::Path;

/// Rows of one column converted to bytes at a time.
const BLOCK_ROWS: usize = 1 << 14;

/// Write every numeric column of `table` as an array of a `.npz` archive, atomically.
pub fn write_npz(path: &Path, table: &Table) -> Result<(), Error> {
    write_npz_view(path, &table.view())
}

/// Write every numeric column of a borrowed view to a `.npz` archive, atomically.
pub fn write_npz_view(path: &Path, table: &TableView) -> Result<(), Error> {
    atomic_write(path, |w| {
        let mut npz = npyz::npz::NpzWriter::new(w);
        let n = table.n_rows();
        let options = npyz::zip::write::FileOptions::default()
            .compression_method(npyz::zip::CompressionMethod::Stored)
            .last_modified_time(npyz::zip::DateTime::default())
            .large_file(n as u64 * 8 > u32::MAX as u64 / 2);
        let bar = progress::rows((n * table.columns.len()) as u64, "writing NPZ");
        let mut buf = Vec::with_capacity(BLOCK_ROWS * 8);
        for (k, (name, c)) in table.names.iter().zip(&table.columns).enumerate() {
            if !c.is_numeric() {
                continue;
            }
            let shape = [n as u64];
            // the header through npyz, the values in large blocks (the bytes npyz writes)
            let z = if c.is_integer() {
                npz.array::<u32>(name, options)?
                    .default_dtype()
                    .shape(&shape)
                    .write_header_only()?
            } else {
                npz.array::<f64>(name, options)?
                    .default_dtype()
                    .shape(&shape)
                    .write_header_only()?
            };
            for start in (0..n).step_by(BLOCK_ROWS) {
                buf.clear();
                c.extend_le_bytes(start..(start + BLOCK_ROWS).min(n), &mut buf);
                z.write_all(&buf)?;
            }
            bar.set_position(((k + 1) * n) as u64);
        }
        bar.finish_and_clear();
        npz.zip_writer().finish().map_err(std::io::Error::other)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::Column;

    #[test]
    fn the_same_table_gives_the_same_bytes_with_fixed_entry_times() {
        let mut table = Table::default();
        table.push("x", Column::F64(vec![0.5, -1.25, 3.0]));
        table.push("n_h", Column::U32(vec![3, 0, 7]));
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.npz"), dir.path().join("b.npz"));
        write_npz(&a, &table).unwrap();
        write_npz(&b, &table).unwrap();
        assert!(std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap());
        // the time of writing is not recorded: every entry has the zip format's earliest time
        let mut zip = npyz::zip::ZipArchive::new(std::fs::File::open(&a).unwrap()).unwrap();
        assert_eq!(zip.len(), 2);
        for i in 0..zip.len() {
            let entry = zip.by_index(i).unwrap();
            let t = entry.last_modified();
            assert_eq!(
                (
                    t.year(),
                    t.month(),
                    t.day(),
                    t.hour(),
                    t.minute(),
                    t.second()
                ),
                (1980, 1, 1, 0, 0, 0),
                "{}",
                entry.name()
            );
        }
    }
}
