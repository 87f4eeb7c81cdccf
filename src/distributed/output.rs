//! Writing a distributed result: `-o FILE.pvtu` writes one `.vtu` piece per rank (its home
//! rows, ids ascending) and rank 0 the index; `-o FILE.csv|.vtu|.npz` gathers the rows on rank
//! 0, which writes the file the serial run writes, byte for byte (rank 0 then holds the whole
//! output table, and its packed form while unpacking: docs/mpi.md).

use super::HomeRows;
use super::comm::Comm;
use super::exchange;
use crate::error::Error;
use crate::io::{self, ColumnView, Table, TableView, pvtu};
use std::path::Path;

/// Write this rank's output rows `home` (rank order is id order) to `path` (collective).
/// Returns the text columns left out of a `.vtu`/`.npz`/`.pvtu` because they are not numbers.
pub fn write(comm: &Comm, path: &Path, home: HomeRows) -> Result<Vec<String>, Error> {
    if pvtu::is_pvtu(path) {
        return write_pieces(comm, path, &home.view());
    }
    let words = exchange::pack_table(&home.view());
    drop(home);
    let gathered = comm.agree(comm.gather_to_root(&words))?;
    drop(words);
    let r = match gathered {
        Some((words, counts)) => gather_and_write(path, words, &counts),
        None => Ok(Vec::new()),
    };
    comm.agree(r)
}

fn gather_and_write(path: &Path, words: Vec<u64>, counts: &[usize]) -> Result<Vec<String>, Error> {
    let mut all = Table::default();
    let mut at = 0;
    for &c in counts {
        let t = exchange::unpack_table(&words[at..at + c])?;
        at += c;
        if t.n_rows() > 0 || all.columns.is_empty() {
            io::pvtu::append_rows(&mut all, t)?;
        }
    }
    drop(words);
    io::write_table(path, &all.view())
}

/// One piece per rank beside the index; a text column goes in (as numbers) only where it is
/// numeric on every rank, so that every piece has the same arrays.
fn write_pieces(comm: &Comm, path: &Path, home: &TableView) -> Result<Vec<String>, Error> {
    let text: Vec<usize> = (0..home.columns.len())
        .filter(|&k| matches!(home.columns[k], ColumnView::Text(_)))
        .collect();
    let numeric_here: Vec<u64> = text
        .iter()
        .map(|&k| u64::from(home.columns[k].is_numeric()))
        .collect();
    let everywhere = comm.sum_u64(&numeric_here);
    let p = comm.size() as u64;
    let skipped: Vec<usize> = text
        .iter()
        .zip(&everywhere)
        .filter(|(_, c)| **c != p)
        .map(|(&k, _)| k)
        .collect();
    let mut piece = TableView::default();
    for (k, (name, c)) in home.names.iter().zip(&home.columns).enumerate() {
        if !skipped.contains(&k) {
            piece.push(name.clone(), *c);
        }
    }
    let r = io::write_table(&pvtu::piece_path(path, comm.rank()), &piece);
    comm.agree(r)?;
    let r = if comm.is_root() {
        pvtu::write_index(path, &piece, comm.size())
    } else {
        Ok(())
    };
    comm.agree(r)?;
    Ok(skipped.iter().map(|&k| home.names[k].clone()).collect())
}
