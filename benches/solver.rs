//! `cargo bench --bench solver`: one solver step of the Colagrossi dam break (the paper's
//! Sec. III-D case, compiled in) at H/dx = 50 and 100, uniform and with the criterion-driven
//! adaptivity of `cases/dambreak_colagrossi_2d_adaptive.toml` (one step plus one adaptation).
//! Each iteration steps a copy of the state after 200 steps (rebuilt by `Solver::from_state`,
//! untimed), so the particle arrangement is a flowing one, not the set-up lattice. The
//! iterations run on a worker of the pool inside one `solver::in_pool` call, as a run does, and
//! only the steps are timed.

use criterion::{Criterion, criterion_group, criterion_main};
use sphmoments::case::{COLAGROSSI, Case};
use sphmoments::solver::adaptivity::{self, State};
use sphmoments::solver::{Solver, setup};
use sphmoments::study::adaptivity::COLAGROSSI_ADAPTIVE;
use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

fn warmed(text: &str, resolution: f64) -> (Case, sphmoments::solver::Solver<2>) {
    let case = Case::parse(text, Path::new("bench.toml"))
        .and_then(|c| c.with_overrides(Some(resolution), None, None))
        .expect("built-in case");
    let mut s = setup::solver::<2>(&case).expect("set-up");
    for _ in 0..200 {
        let dt = s.stable_dt();
        s.step(dt).expect("stable");
    }
    (case, s)
}

fn copy(s: &Solver<2>) -> Solver<2> {
    Solver::from_state(
        s.params.clone(),
        s.particles.clone(),
        s.acceleration().to_vec(),
        s.time,
        s.steps,
    )
    .expect("a valid state")
}

fn benches(c: &mut Criterion) {
    for resolution in [50.0, 100.0] {
        let (_, s) = warmed(COLAGROSSI, resolution);
        let mut g = c.benchmark_group(format!("colagrossi_hdx{resolution}"));
        g.sample_size(10);
        g.bench_function("step", |b| {
            b.iter_custom(|iters| {
                // on a worker of the pool with its other workers waiting, as `sphmoments run`
                // steps; only the steps are timed (not the copies, nor starting the waiting)
                sphmoments::solver::in_pool(|| {
                    let mut total = Duration::ZERO;
                    for _ in 0..iters {
                        let mut s = copy(&s);
                        let t = Instant::now();
                        let dt = s.stable_dt();
                        s.step(dt).expect("stable");
                        total += t.elapsed();
                        black_box(s.time);
                    }
                    total
                })
            })
        });
        g.finish();
    }
    let (case, s) = warmed(COLAGROSSI_ADAPTIVE, 25.0);
    let params = setup::adaptivity_params::<2>(&case).expect("adaptive case");
    let state = State::new(s.particles.id.iter().copied().max().unwrap_or(0));
    let mut g = c.benchmark_group("colagrossi_adaptive_hdx25");
    g.sample_size(10);
    g.bench_function("step_and_adapt", |b| {
        b.iter_custom(|iters| {
            sphmoments::solver::in_pool(|| {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let (mut s, mut st) = (copy(&s), state.clone());
                    let t = Instant::now();
                    let dt = s.stable_dt();
                    s.step(dt).expect("stable");
                    adaptivity::adapt(&mut s, &params, &mut st).expect("adaptation");
                    total += t.elapsed();
                    black_box(s.particles.len());
                }
                total
            })
        })
    });
    g.finish();
}

// no plots: criterion's own plot backend needs system fonts that a bare machine lacks
criterion_group! {
    name = group;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(group);
