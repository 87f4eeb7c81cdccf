//! Checks of the distributed building blocks on P = 1…4 ranks: the exact selection against a
//! sort, the criterion's global statistics against the serial ones, and the decomposition
//! (each particle owned once, balanced, halo complete against a brute-force search). Every
//! rank generates the same global set and works on its share.
//!
//! A test without the harness: run by `cargo test`, it starts itself under `mpirun -n P`
//! (SPHMOMENTS_MPI_CHECK set in the ranks); exit code 1 on a failed check.

use rand::{RngExt, SeedableRng};
use sphmoments::criterion::{RobustStat, StatSource};
use sphmoments::distributed::decompose::Decomposition;
use sphmoments::distributed::{Comm, Session, exchange, select};
use std::process::ExitCode;

fn main() -> ExitCode {
    if std::env::var_os("SPHMOMENTS_MPI_CHECK").is_none() {
        return launch();
    }
    let session = match Session::start() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("mpi_check: {e}");
            return ExitCode::from(1);
        }
    };
    let comm = session.comm();
    let mut failures = Vec::new();
    selection(comm, &mut failures);
    decomposition::<2>(comm, 20_000, 0.02, &mut failures);
    decomposition::<3>(comm, 20_000, 0.08, &mut failures);
    let all = comm.sum_u64(&[failures.len() as u64])[0];
    for f in &failures {
        eprintln!("rank {}: FAILED {f}", comm.rank());
    }
    if all > 0 {
        return ExitCode::from(1);
    }
    if comm.is_root() {
        eprintln!("mpi_check: all checks passed on {} ranks", comm.size());
    }
    ExitCode::SUCCESS
}

/// Run this program under `mpirun -n P` for P = 1…4.
fn launch() -> ExitCode {
    let me = std::env::current_exe().expect("the test's path");
    for p in 1..=4 {
        let status = std::process::Command::new("mpirun")
            .args(["--oversubscribe", "-np", &p.to_string()])
            .arg(&me)
            .env("SPHMOMENTS_MPI_CHECK", "1")
            .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
            .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
            // shared-memory copies without ptrace rights (containers)
            .env("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
            .status()
            .expect("mpirun (Open MPI) must be installed for the mpi feature's tests");
        if !status.success() {
            eprintln!("mpi_check: FAILED on {p} ranks");
            return ExitCode::from(1);
        }
    }
    eprintln!("mpi_check: passed on 1 to 4 ranks");
    ExitCode::SUCCESS
}

/// This rank's share a..b of n items.
fn share(comm: &Comm, n: usize) -> std::ops::Range<usize> {
    n * comm.rank() / comm.size()..n * (comm.rank() + 1) / comm.size()
}

fn selection(comm: &Comm, failures: &mut Vec<String>) {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
    let n = 5001;
    // duplicates, both zeros, negatives, tiny and huge values, NaN and infinities
    let all: Vec<f64> = (0..n)
        .map(|i| match i % 97 {
            0 => -0.0,
            1 => 0.0,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => -1e300,
            5 => 5e-324,
            _ => ((rng.random::<f64>() - 0.3) * 64.0).round() / 8.0,
        })
        .collect();
    let mine = &all[share(comm, n)];
    let finite: Vec<f64> = all.iter().copied().filter(|x| x.is_finite()).collect();
    let mut sorted = finite.clone();
    sorted.sort_by(f64::total_cmp);
    let keys: Vec<u64> = mine
        .iter()
        .filter(|x| x.is_finite())
        .map(|&x| select::key(x))
        .collect();
    for k in [0, 1, sorted.len() / 3, sorted.len() / 2, sorted.len() - 1] {
        let got = select::value(select::kth(comm, &keys, k as u64));
        if got.to_bits() != sorted[k].to_bits() {
            failures.push(format!("selection k = {k}: {got} instead of {}", sorted[k]));
        }
    }
    // the criterion's statistics: a subset, the whole set, an empty subset
    let stats = select::GlobalStats { comm };
    let offset = share(comm, n).start;
    let cases: [(&dyn Fn(usize) -> bool, f64); 3] =
        [(&|a| a % 3 != 0, 1.0), (&|_| true, 0.0), (&|_| false, 7.0)];
    for (c, (include, fallback)) in cases.iter().enumerate() {
        let serial = RobustStat::of(&all, include, *fallback);
        let local = |a: usize| include(a + offset);
        let global = stats.robust(mine, &local, *fallback);
        let same = serial.median.to_bits() == global.median.to_bits()
            && serial.spread.to_bits() == global.spread.to_bits()
            && serial.count == global.count;
        if !same {
            failures.push(format!(
                "statistics case {c}: {global:?} instead of {serial:?}"
            ));
        }
    }
}

fn decomposition<const D: usize>(comm: &Comm, n: usize, h: f64, failures: &mut Vec<String>) {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5 + D as u64);
    // clustered: denser towards the origin
    let all: Vec<[f64; D]> = (0..n)
        .map(|_| std::array::from_fn(|_| rng.random::<f64>().powi(2)))
        .collect();
    let range = share(comm, n);
    let mine = &all[range.clone()];
    let d = Decomposition::bisect(comm, mine);
    let ids: Vec<u64> = range.clone().map(|i| i as u64).collect();
    let vols = vec![1.0; mine.len()];
    let local = match exchange::distribute(comm, &d, mine, &vols, |i| ids[i], h) {
        Ok(l) => l,
        Err(e) => {
            failures.push(format!("{D}D exchange: {e}"));
            return;
        }
    };
    // every particle lies in exactly one region
    if let Some(x) = all
        .iter()
        .find(|x| d.regions.iter().filter(|r| r.contains(x)).count() != 1)
    {
        failures.push(format!("{D}D: {x:?} is not in exactly one region"));
    }
    // owned once, and balanced
    let owned: Vec<u64> = (0..local.len())
        .filter(|&i| local.owned[i])
        .map(|i| local.index[i])
        .collect();
    let counts = comm.all_gather_u64(owned.len() as u64);
    if counts.iter().sum::<u64>() != n as u64 {
        failures.push(format!("{D}D: {counts:?} owned particles for {n}"));
    }
    let (lo, hi) = (n / comm.size(), n.div_ceil(comm.size()));
    if counts
        .iter()
        .any(|&c| (c as usize) + comm.size() < lo || c as usize > hi + comm.size())
    {
        failures.push(format!("{D}D: unbalanced {counts:?} for {n} particles"));
    }
    if owned
        .iter()
        .any(|&i| !d.regions[comm.rank()].contains(&all[i as usize]))
    {
        failures.push(format!("{D}D: an owned particle lies outside the region"));
    }
    // halo complete: every neighbour of an owned particle is here (brute force)
    let h2 = h * h;
    for &a in &owned {
        let xa = all[a as usize];
        for (b, xb) in all.iter().enumerate() {
            let r2: f64 = (0..D).map(|k| (xa[k] - xb[k]) * (xa[k] - xb[k])).sum();
            if r2 < h2 && local.index.binary_search(&(b as u64)).is_err() {
                failures.push(format!("{D}D: neighbour {b} of {a} missing from the halo"));
                return;
            }
        }
    }
}
