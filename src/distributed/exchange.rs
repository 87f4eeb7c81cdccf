//! What travels between ranks: particles (to their owner and as halo, once), result rows (back
//! to the rank that read them) and whole tables (to rank 0 for a gathered output file), packed
//! into `u64` words.

use super::comm::Comm;
use super::decompose::Decomposition;
use crate::error::Error;
use crate::io::{Column, ColumnView, Table, TableView};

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
    /// The particles of received words, sorted by global index.
    pub fn unpack(received: &[u64]) -> Self {
        let w = D + 2;
        let m = received.len() / w;
        let word = |i: usize, k: usize| received[i * w + k];
        let mut perm: Vec<u32> = (0..m as u32).collect();
        perm.sort_unstable_by_key(|&i| word(i as usize, 0) & !OWNED);
        let at = |i: &u32| *i as usize;
        Self {
            index: perm.iter().map(|i| word(at(i), 0) & !OWNED).collect(),
            owned: perm.iter().map(|i| word(at(i), 0) & OWNED != 0).collect(),
            position: perm
                .iter()
                .map(|i| std::array::from_fn(|k| f64::from_bits(word(at(i), 1 + k))))
                .collect(),
            volume: perm
                .iter()
                .map(|i| f64::from_bits(word(at(i), 1 + D)))
                .collect(),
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
    ids: impl Fn(usize) -> u64,
    reach: f64,
) -> Result<Particles<D>, Error> {
    let w = D + 2;
    let mut halo = Vec::new();
    // two passes: the words for each rank, then the words in place
    let mut counts = vec![0usize; comm.size()];
    for x in positions {
        let owner = decomposition.owner(x);
        counts[owner] += w;
        decomposition.halo_ranks(x, reach, owner, &mut halo);
        for &q in &halo {
            counts[q] += w;
        }
    }
    let mut at: Vec<usize> = counts
        .iter()
        .scan(0, |s, &c| {
            let a = *s;
            *s += c;
            Some(a)
        })
        .collect();
    let mut send = vec![0u64; counts.iter().sum()];
    for (i, (x, &v)) in positions.iter().zip(volumes).enumerate() {
        let owner = decomposition.owner(x);
        decomposition.halo_ranks(x, reach, owner, &mut halo);
        for (q, owned) in std::iter::once((owner, true)).chain(halo.iter().map(|&q| (q, false))) {
            let slot = &mut send[at[q]..at[q] + w];
            slot[0] = ids(i) | if owned { OWNED } else { 0 };
            for k in 0..D {
                slot[1 + k] = x[k].to_bits();
            }
            slot[1 + D] = v.to_bits();
            at[q] += w;
        }
    }
    let (received, _) = comm.all_to_all(&send, &counts)?;
    drop(send);
    Ok(Particles::unpack(&received))
}

/// The way of some result rows back to the ranks that read them: row i (global id `ids[i]`)
/// to rank q with `starts[q] <= id < starts[q + 1]`. Columns then travel one at a time, and the
/// rows in chunks, so that a rank holds its results, the part already received and one column
/// of one chunk in transit (see `Part::home_table`).
pub struct Route {
    order: Vec<u32>,
    counts: Vec<usize>,
    place: Vec<u32>,
}

impl Route {
    /// Send the ids and learn where each arriving row goes (collective); `seen` marks this
    /// rank's home rows received so far (an id twice or out of range is an error).
    pub fn new(comm: &Comm, ids: &[u64], starts: &[u64], seen: &mut [bool]) -> Result<Self, Error> {
        let p = comm.size();
        let dest: Vec<usize> = ids
            .iter()
            .map(|&id| (starts.partition_point(|&s| s <= id) - 1).min(p - 1))
            .collect();
        let mut counts = vec![0usize; p];
        for &q in &dest {
            counts[q] += 1;
        }
        let mut at: Vec<usize> = counts
            .iter()
            .scan(0, |s, &c| {
                let a = *s;
                *s += c;
                Some(a)
            })
            .collect();
        let mut order = vec![0u32; ids.len()];
        for (i, &q) in dest.iter().enumerate() {
            order[at[q]] = i as u32;
            at[q] += 1;
        }
        let send: Vec<u64> = order.iter().map(|&i| ids[i as usize]).collect();
        let (received, _) = comm.all_to_all(&send, &counts)?;
        let me = comm.rank();
        let start = starts[me];
        let mut place = Vec::with_capacity(received.len());
        for &id in &received {
            let at = id
                .checked_sub(start)
                .map(|a| a as usize)
                .filter(|&a| a < seen.len());
            match at {
                Some(a) if !seen[a] => {
                    seen[a] = true;
                    place.push(a as u32);
                }
                _ => {
                    return Err(Error::Distributed(format!(
                        "rank {me} received the result row {id} twice or out of its range"
                    )));
                }
            }
        }
        Ok(Self {
            order,
            counts,
            place,
        })
    }

    /// Send `value(i)` of every row i and hand each arriving word to `put(home row, word)`.
    pub fn send(
        &self,
        comm: &Comm,
        value: impl Fn(usize) -> u64,
        mut put: impl FnMut(usize, u64),
    ) -> Result<(), Error> {
        let send: Vec<u64> = self.order.iter().map(|&i| value(i as usize)).collect();
        let (received, _) = comm.all_to_all(&send, &self.counts)?;
        for (&a, w) in self.place.iter().zip(received) {
            put(a as usize, w);
        }
        Ok(())
    }
}

/// A table as words: column count, then per column its name, type and values.
pub fn pack_table(t: &TableView) -> Vec<u64> {
    let mut bytes: Vec<u8> = Vec::new();
    let put = |b: &mut Vec<u8>, x: u64| b.extend_from_slice(&x.to_le_bytes());
    put(&mut bytes, t.columns.len() as u64);
    put(&mut bytes, t.n_rows() as u64);
    for (name, c) in t.names.iter().zip(&t.columns) {
        put(&mut bytes, name.len() as u64);
        bytes.extend_from_slice(name.as_bytes());
        let n = c.len();
        match c {
            ColumnView::Text(v) => {
                put(&mut bytes, 2);
                for s in v.iter() {
                    put(&mut bytes, s.len() as u64);
                    bytes.extend_from_slice(s.as_bytes());
                }
            }
            c if c.is_integer() => {
                put(&mut bytes, 1);
                (0..n).for_each(|i| put(&mut bytes, u64::from(c.u32_at(i))));
            }
            c => {
                put(&mut bytes, 0);
                (0..n).for_each(|i| put(&mut bytes, c.f64_at(i).to_bits()));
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
    let bad = || Error::Distributed("a received table is truncated".into());
    let (&len, rest) = words.split_first().ok_or_else(bad)?;
    let bytes: Vec<u8> = rest.iter().flat_map(|w| w.to_le_bytes()).collect();
    let bytes = bytes.get(..len as usize).ok_or_else(bad)?;
    unpack_columns(bytes)
}

fn unpack_columns(bytes: &[u8]) -> Result<Table, Error> {
    let bad = || Error::Distributed("a received table is truncated".into());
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
