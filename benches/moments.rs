//! `cargo bench`: moments of a jittered lattice (h = 3 dx) against the traversal-only baseline.

use criterion::{Criterion, criterion_group, criterion_main};
use sphmoments::bench::bench_lattice;
use sphmoments::kernel::{Kernel, KernelKind};
use sphmoments::moments;
use sphmoments::neighbors::CellList;
use std::hint::black_box;

fn bench_dim<const D: usize>(c: &mut Criterion, n: usize) {
    let (pos, dx) = bench_lattice::<D>(n, 1).expect("valid lattice");
    let h = 3.0 * dx;
    let vol = vec![dx.powi(D as i32); pos.len()];
    let kernel = Kernel::<D>::new(KernelKind::WendlandC2, h).expect("valid h");
    let cells = CellList::new(&pos, h).expect("valid positions");
    let mut g = c.benchmark_group(format!("{D}d_n{}", pos.len()));
    g.sample_size(10);
    g.bench_function("cell_list", |b| {
        b.iter(|| black_box(CellList::new(&pos, h).unwrap()))
    });
    g.bench_function("traversal_baseline", |b| {
        b.iter(|| black_box(moments::traversal_baseline(&cells)))
    });
    g.bench_function("moments", |b| {
        b.iter(|| black_box(moments::compute_with(&cells, &vol, &kernel, false).unwrap()))
    });
    g.bench_function("moments_cheap", |b| {
        b.iter(|| black_box(moments::compute_with(&cells, &vol, &kernel, true).unwrap()))
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    bench_dim::<2>(c, 100_000);
    bench_dim::<3>(c, 100_000);
}

criterion_group!(group, benches);
criterion_main!(group);
