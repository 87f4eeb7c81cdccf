//! What travels between ranks: particles (to their owner and as halo, once), result rows (back
//! to the rank that read them) and whole tables (to rank 0 for a gathered output file), packed
//! into `u64` words.

use super::comm::Comm;
use super::decompose::Decomposition;
use crate::error::Error;
use crate::io::{Column, Table};

/// Flag in the index word of a packed particle: owned by the receiving rank (else halo).
const OWNED: u64 = 1 << 63;

/// A rank's particles: global index (main rows first, then boundary particles), position,
/// volume, and whether the rank owns it (else it is a halo copy); ascending global index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Particles<const D: usize> {
    /// Global index.
    pub index: Vec<u64>,
    /// Position (length).
    pub position: Vec<[f64; D]>,
    /// Volume (length^D).
    pub volume: Vec<f64>,
    /// Owned by this rank (else a halo particle).
    pub owned: Vec<bool>,
}

impl<const D: usize> Particles<D> {
    /// Append a particle to a send buffer.
    pub fn pack(buf: &mut Vec<u64>, index: u64, position: &[f64; D], volume: f64, owned: bool) {
        buf.push(index | if owned { OWNED } else { 0 });
        buf.extend(position.iter().map(|x| x.to_bits()));
        buf.push(volume.to_bits());
    }

    /// The particles of received buffers, sorted by global index.
    pub fn unpack(received: &[Vec<u64>]) -> Self {
        let w = D + 2;
        let mut all: Vec<(u64, bool, [f64; D], f64)> = received
            .iter()
            .flat_map(|b| b.chunks_exact(w))
            .map(|c| {
                let mut p = [0.0; D];
                for k in 0..D {
                    p[k] = f64::from_bits(c[1 + k]);
                }
                (
                    c[0] & !OWNED,
                    c[0] & OWNED != 0,
                    p,
                    f64::from_bits(c[1 + D]),
                )
            })
            .collect();
        all.sort_unstable_by_key(|t| t.0);
        Self {
            index: all.iter().map(|t| t.0).collect(),
            owned: all.iter().map(|t| t.1).collect(),
            position: all.iter().map(|t| t.2).collect(),
            volume: all.iter().map(|t| t.3).collect(),
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.index.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.index.is_empty()
    }
}

/// Send every particle (`positions`, `volumes`, global `ids`) to the rank whose region holds
/// it and, as a halo particle, to every other rank whose region lies within `reach`: one
/// all-to-all. Returns the particles this rank owns or holds as halo, by global index.
pub fn distribute<const D: usize>(
    comm: &Comm,
    decomposition: &Decomposition<D>,
    positions: &[[f64; D]],
    volumes: &[f64],
    ids: &[u64],
    reach: f64,
) -> Result<Particles<D>, Error> {
    let mut send = vec![Vec::new(); comm.size()];
    let mut halo = Vec::new();
    for ((x, &v), &id) in positions.iter().zip(volumes).zip(ids) {
        let owner = decomposition.owner(x);
        Particles::pack(&mut send[owner], id, x, v, true);
        decomposition.halo_ranks(x, reach, owner, &mut halo);
        for &q in &halo {
            Particles::pack(&mut send[q], id, x, v, false);
        }
    }
    let received = comm.all_to_all(&send)?;
    drop(send);
    Ok(Particles::unpack(&received))
}

/// Send the rows of `table` (number columns only), row i having the global id `ids[i]`, to
/// the rank that read that row: rank q holds ids `starts[q]..starts[q + 1]`. Returns this
/// rank's rows in id order (every id of its range must arrive).
pub fn rows_home(comm: &Comm, table: &Table, ids: &[u64], starts: &[u64]) -> Result<Table, Error> {
    let p = comm.size();
    let mut send = vec![Vec::new(); p];
    for (i, &id) in ids.iter().enumerate() {
        let q = starts.partition_point(|&s| s <= id) - 1;
        let b = &mut send[q.min(p - 1)];
        b.push(id);
        for c in &table.columns {
            b.push(match c {
                Column::F64(v) => v[i].to_bits(),
                Column::U32(v) => u64::from(v[i]),
                Column::Text(_) => 0,
            });
        }
    }
    let received = comm.all_to_all(&send)?;
    let me = comm.rank();
    let (start, n) = (starts[me], (starts[me + 1] - starts[me]) as usize);
    let w = 1 + table.columns.len();
    let mut out = Table::default();
    let mut slots: Vec<Vec<u64>> = vec![vec![0; n]; table.columns.len()];
    let mut seen = 0usize;
    for row in received.iter().flat_map(|b| b.chunks_exact(w)) {
        let at = (row[0] - start) as usize;
        for (c, slot) in slots.iter_mut().enumerate() {
            slot[at] = row[1 + c];
        }
        seen += 1;
    }
    if seen != n {
        return Err(Error::Simulation(format!(
            "rank {me} received {seen} result rows for its {n} particles"
        )));
    }
    for ((name, c), words) in table.names.iter().zip(&table.columns).zip(slots) {
        let column = match c {
            Column::U32(_) => Column::U32(words.iter().map(|&x| x as u32).collect()),
            _ => Column::F64(words.iter().map(|&x| f64::from_bits(x)).collect()),
        };
        out.push(name.clone(), column);
    }
    Ok(out)
}

/// A table as words: column count, then per column its name, type and values.
pub fn pack_table(t: &Table) -> Vec<u64> {
    let mut bytes: Vec<u8> = Vec::new();
    let put = |b: &mut Vec<u8>, x: u64| b.extend_from_slice(&x.to_le_bytes());
    put(&mut bytes, t.columns.len() as u64);
    put(&mut bytes, t.n_rows() as u64);
    for (name, c) in t.names.iter().zip(&t.columns) {
        put(&mut bytes, name.len() as u64);
        bytes.extend_from_slice(name.as_bytes());
        match c {
            Column::F64(v) => {
                put(&mut bytes, 0);
                v.iter().for_each(|x| put(&mut bytes, x.to_bits()));
            }
            Column::U32(v) => {
                put(&mut bytes, 1);
                v.iter().for_each(|&x| put(&mut bytes, u64::from(x)));
            }
            Column::Text(v) => {
                put(&mut bytes, 2);
                for s in v {
                    put(&mut bytes, s.len() as u64);
                    bytes.extend_from_slice(s.as_bytes());
                }
            }
        }
    }
    let mut words = vec![bytes.len() as u64];
    words.extend(bytes.chunks(8).map(|c| {
        let mut w = [0u8; 8];
        w[..c.len()].copy_from_slice(c);
        u64::from_le_bytes(w)
    }));
    words
}

/// The table of [`pack_table`]'s words.
pub fn unpack_table(words: &[u64]) -> Result<Table, Error> {
    let bad = || Error::Simulation("a received table is truncated".into());
    let (&len, rest) = words.split_first().ok_or_else(bad)?;
    let bytes: Vec<u8> = rest.iter().flat_map(|w| w.to_le_bytes()).collect();
    let bytes = bytes.get(..len as usize).ok_or_else(bad)?;
    unpack_columns(bytes)
}

fn unpack_columns(bytes: &[u8]) -> Result<Table, Error> {
    let bad = || Error::Simulation("a received table is truncated".into());
    let mut at = 0usize;
    let word = |at: &mut usize| -> Result<u64, Error> {
        let b = bytes.get(*at..*at + 8).ok_or_else(bad)?;
        *at += 8;
        Ok(u64::from_le_bytes(b.try_into().map_err(|_| bad())?))
    };
    let text = |at: &mut usize, n: usize| -> Result<String, Error> {
        let b = bytes.get(*at..*at + n).ok_or_else(bad)?;
        *at += n;
        Ok(String::from_utf8_lossy(b).into_owned())
    };
    let ncols = word(&mut at)? as usize;
    let nrows = word(&mut at)? as usize;
    let mut t = Table::default();
    for _ in 0..ncols {
        let len = word(&mut at)? as usize;
        let name = text(&mut at, len)?;
        let column = match word(&mut at)? {
            0 => Column::F64(
                (0..nrows)
                    .map(|_| word(&mut at).map(f64::from_bits))
                    .collect::<Result<_, _>>()?,
            ),
            1 => Column::U32(
                (0..nrows)
                    .map(|_| word(&mut at).map(|x| x as u32))
                    .collect::<Result<_, _>>()?,
            ),
            _ => Column::Text(
                (0..nrows)
                    .map(|_| {
                        let n = word(&mut at)? as usize;
                        text(&mut at, n)
                    })
                    .collect::<Result<_, _>>()?,
            ),
        };
        t.columns.push(column);
        t.names.push(name);
    }
    Ok(t)
}
