//! Writing a distributed result: `-o FILE.pvtu` writes one `.vtu` piece per rank (its home
//! rows, ids ascending) and rank 0 the index; `-o FILE.csv|.vtu|.npz` gathers the rows on rank
//! 0, which writes the file the serial run writes, byte for byte (rank 0 then holds the whole
//! output table: docs/mpi.md).

use super::comm::Comm;
use super::exchange;
use crate::error::Error;
use crate::io::{self, Column, Table, pvtu};
use std::path::Path;

/// Write this rank's output rows `home` (rank order is id order) to `path` (collective).
/// Returns the text columns left out of a `.vtu`/`.npz`/`.pvtu` because they are not numbers.
pub fn write(comm: &Comm, path: &Path, home: Table) -> Result<Vec<String>, Error> {
    if pvtu::is_pvtu(path) {
        return write_pieces(comm, path, home);
    }
    let words = exchange::pack_table(&home);
    drop(home);
    let gathered = comm.agree(comm.gather_to_root(&words))?;
    drop(words);
    let r = match gathered {
        Some(parts) => gather_and_write(path, &parts),
        None => Ok(Vec::new()),
    };
    comm.agree(r)
}

fn gather_and_write(path: &Path, parts: &[Vec<u64>]) -> Result<Vec<String>, Error> {
    let mut all = Table::default();
    for words in parts {
        let t = exchange::unpack_table(words)?;
        if t.n_rows() > 0 || all.columns.is_empty() {
            io::pvtu::append_rows(&mut all, t)?;
        }
    }
    io::write_table(path, &all.view())
}

/// One piece per rank beside the index; a text column goes in as numbers only where it is
/// numeric on every rank.
fn write_pieces(comm: &Comm, path: &Path, mut home: Table) -> Result<Vec<String>, Error> {
    let text: Vec<String> = home
        .names
        .iter()
        .zip(&home.columns)
        .filter(|(_, c)| matches!(c, Column::Text(_)))
        .map(|(n, _)| n.clone())
        .collect();
    let numeric_here: Vec<u64> = text
        .iter()
        .map(|n| {
            let c = home.get(n).map(io::ColumnView::from);
            u64::from(c.is_none_or(|c| c.is_numeric()))
        })
        .collect();
    let everywhere = comm.sum_u64(&numeric_here);
    let p = comm.size() as u64;
    let numeric: Vec<String> = text
        .iter()
        .zip(&everywhere)
        .filter(|(_, c)| **c == p)
        .map(|(n, _)| n.clone())
        .collect();
    let skipped: Vec<String> = text
        .iter()
        .filter(|n| !numeric.contains(n))
        .cloned()
        .collect();
    io::pvtu::numeric_text_as_f64(&mut home, &numeric);
    let keep: Vec<bool> = home.names.iter().map(|n| !skipped.contains(n)).collect();
    let mut piece = Table::default();
    for ((name, c), k) in home.names.into_iter().zip(home.columns).zip(keep) {
        if k {
            piece.push(name, c);
        }
    }
    let r = io::write_table(&pvtu::piece_path(path, comm.rank()), &piece.view());
    comm.agree(r)?;
    let r = if comm.is_root() {
        pvtu::write_index(path, &piece.view(), comm.size())
    } else {
        Ok(())
    };
    comm.agree(r)?;
    Ok(skipped)
}
