//! The few collective operations the distributed run uses, over MPI (rsmpi), with a count of
//! the bytes each rank sends to the others (reported by `--verbose`, docs/mpi.md).
//!
//! Payloads travel as `u64` words (floats by their bits), so that one message can hold up to
//! 2³¹ − 1 words (16 GiB) within MPI's `int` counts.

use crate::error::Error;
use mpi::collective::SystemOperation;
use mpi::datatype::{Partition, PartitionMut};
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use std::cell::Cell;

/// MPI started for this process; dropping it finalises MPI.
pub struct Session {
    comm: Comm,
    _universe: mpi::environment::Universe,
}

impl Session {
    /// Initialise MPI (once per process; a process started without `mpirun` is one rank).
    pub fn start() -> Result<Self, Error> {
        let (universe, _) = mpi::initialize_with_threading(mpi::Threading::Funneled)
            .ok_or_else(|| Error::Distributed("MPI is already initialised".into()))?;
        let world = universe.world();
        let comm = Comm {
            rank: world.rank() as usize,
            size: world.size() as usize,
            world,
            sent: Cell::new(0),
        };
        Ok(Self {
            comm,
            _universe: universe,
        })
    }

    /// The communicator of all ranks.
    pub fn comm(&self) -> &Comm {
        &self.comm
    }
}

/// What rank 0 gathers: every rank's words in rank order, and how many came from each.
pub type Gathered = (Vec<u64>, Vec<usize>);

/// All ranks of the run.
pub struct Comm {
    world: SimpleCommunicator,
    rank: usize,
    size: usize,
    sent: Cell<u64>,
}

fn count(n: usize) -> Result<i32, Error> {
    i32::try_from(n).map_err(|_| {
        Error::Distributed(format!("a message of {n} words is beyond MPI's int counts"))
    })
}

impl Comm {
    /// This rank (0-based).
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// Number of ranks P.
    pub fn size(&self) -> usize {
        self.size
    }

    /// True on rank 0.
    pub fn is_root(&self) -> bool {
        self.rank == 0
    }

    /// Bytes this rank has sent to other ranks so far (collectives counted as one send of the
    /// buffer to each other rank for reductions and gathers to all, the payload for point to
    /// point and all-to-all exchanges).
    pub fn bytes_sent(&self) -> u64 {
        self.sent.get()
    }

    fn note(&self, bytes: usize) {
        self.sent.set(self.sent.get() + bytes as u64);
    }

    /// Element-wise sum over the ranks.
    pub fn sum_u64(&self, v: &[u64]) -> Vec<u64> {
        let mut out = vec![0u64; v.len()];
        self.world
            .all_reduce_into(v, &mut out[..], SystemOperation::sum());
        self.note(8 * v.len());
        out
    }

    /// Element-wise minimum over the ranks.
    pub fn min_f64(&self, v: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; v.len()];
        self.world
            .all_reduce_into(v, &mut out[..], SystemOperation::min());
        self.note(8 * v.len());
        out
    }

    /// Element-wise maximum over the ranks.
    pub fn max_f64(&self, v: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; v.len()];
        self.world
            .all_reduce_into(v, &mut out[..], SystemOperation::max());
        self.note(8 * v.len());
        out
    }

    /// Every rank's value, in rank order.
    pub fn all_gather_u64(&self, v: u64) -> Vec<u64> {
        let mut out = vec![0u64; self.size];
        self.world.all_gather_into(&v, &mut out[..]);
        self.note(8 * (self.size - 1));
        out
    }

    /// The sum of the values of the lower ranks (0 on rank 0).
    pub fn exclusive_sum(&self, v: u64) -> u64 {
        self.all_gather_u64(v)[..self.rank].iter().sum()
    }

    /// Send `counts[q]` consecutive words of `send` to rank q (ranks in order) and receive
    /// what every rank sent here, by source rank: the words and the count from each rank.
    pub fn all_to_all(
        &self,
        send: &[u64],
        counts: &[usize],
    ) -> Result<(Vec<u64>, Vec<usize>), Error> {
        assert_eq!(counts.len(), self.size, "one count per rank");
        let counts: Vec<i32> = counts.iter().map(|&n| count(n)).collect::<Result<_, _>>()?;
        let mut recv_counts = vec![0i32; self.size];
        self.world
            .all_to_all_into(&counts[..], &mut recv_counts[..]);
        let displs = |c: &[i32]| -> Result<Vec<i32>, Error> {
            let mut d = Vec::with_capacity(c.len());
            let mut at = 0usize;
            for &n in c {
                d.push(count(at)?);
                at += n as usize;
            }
            Ok(d)
        };
        let send_displs = displs(&counts)?;
        let recv_displs = displs(&recv_counts)?;
        let total: usize = recv_counts.iter().map(|&c| c as usize).sum();
        let mut recv = vec![0u64; total];
        {
            let s = Partition::new(send, &counts[..], &send_displs[..]);
            let mut r = PartitionMut::new(&mut recv[..], &recv_counts[..], &recv_displs[..]);
            self.world.all_to_all_varcount_into(&s, &mut r);
        }
        let others: usize = counts
            .iter()
            .enumerate()
            .filter(|(q, _)| *q != self.rank)
            .map(|(_, &c)| c as usize)
            .sum();
        self.note(8 * others + 4 * self.size);
        Ok((recv, recv_counts.iter().map(|&c| c as usize).collect()))
    }

    /// Gather every rank's words on rank 0: the words in rank order and the count from each
    /// rank; `None` on the other ranks.
    pub fn gather_to_root(&self, data: &[u64]) -> Result<Option<Gathered>, Error> {
        let n = data.len() as u64;
        let counts = self.all_gather_u64(n);
        let root = self.world.process_at_rank(0);
        if !self.is_root() {
            root.gather_varcount_into(data);
            self.note(8 * data.len());
            return Ok(None);
        }
        let c: Vec<i32> = counts
            .iter()
            .map(|&n| count(n as usize))
            .collect::<Result<_, _>>()?;
        let mut d = Vec::with_capacity(c.len());
        let mut at = 0usize;
        for &k in &c {
            d.push(count(at)?);
            at += k as usize;
        }
        let mut recv = vec![0u64; at];
        {
            let mut r = PartitionMut::new(&mut recv[..], &c[..], &d[..]);
            root.gather_varcount_into_root(data, &mut r);
        }
        let counts = c.iter().map(|&k| k as usize).collect();
        Ok(Some((recv, counts)))
    }

    /// Rank `root`'s bytes on every rank.
    pub fn broadcast_bytes(&self, root: usize, bytes: &mut Vec<u8>) {
        let p = self.world.process_at_rank(root as i32);
        let mut len = bytes.len() as u64;
        p.broadcast_into(&mut len);
        bytes.resize(len as usize, 0);
        if len > 0 {
            p.broadcast_into(&mut bytes[..]);
        }
        if self.rank == root {
            self.note(8 + bytes.len());
        }
    }

    /// Point-to-point exchange with a few peers: `sends[j]` = (rank, words) goes to that rank
    /// by a non-blocking send, and `recvs[j]` = (rank, buffer) is filled from that rank (the
    /// buffer's length is the count expected). Every send must be matched by the receiving
    /// rank's buffer of the same length.
    pub fn exchange_f64(&self, sends: &[(usize, Vec<f64>)], recvs: &mut [(usize, &mut [f64])]) {
        mpi::request::scope(|scope| {
            let requests: Vec<_> = sends
                .iter()
                .map(|(q, words)| {
                    self.note(8 * words.len());
                    self.world
                        .process_at_rank(*q as i32)
                        .immediate_send(scope, &words[..])
                })
                .collect();
            for (q, buffer) in recvs.iter_mut() {
                self.world
                    .process_at_rank(*q as i32)
                    .receive_into(&mut buffer[..]);
            }
            for r in requests {
                r.wait();
            }
        });
    }

    /// Wait for every rank.
    pub fn barrier(&self) {
        self.world.barrier();
    }

    /// Make every rank see the same outcome: when some rank failed, the error of the lowest
    /// such rank (its message; exit code 2 for input errors, 1 otherwise) on every rank.
    pub fn agree<T>(&self, r: Result<T, Error>) -> Result<T, Error> {
        let me = if r.is_err() { self.rank } else { self.size } as u64;
        let mut first = 0u64;
        self.world
            .all_reduce_into(&me, &mut first, SystemOperation::min());
        if first as usize == self.size {
            return r;
        }
        let first = first as usize;
        let mut bytes = match &r {
            Err(e) if first == self.rank => {
                let mut b = vec![u8::from(e.is_user_error())];
                b.extend_from_slice(e.to_string().as_bytes());
                b
            }
            _ => Vec::new(),
        };
        self.broadcast_bytes(first, &mut bytes);
        if first == self.rank {
            return r;
        }
        let message = String::from_utf8_lossy(bytes.get(1..).unwrap_or_default()).into_owned();
        Err(if bytes.first() == Some(&1) {
            Error::InvalidInput(message)
        } else {
            Error::Distributed(message)
        })
    }
}
