//! The thread pool of a run: its whole stepping loop on one rayon worker, with the other
//! workers kept busy-waiting for the step's short parallel loops.

/// Run `f` on a worker of the rayon thread pool (directly when already on one), with the
/// pool's other workers kept busy-waiting for its parallel loops until `f` returns.
///
/// A step runs about half a dozen parallel loops, some of them only a few microseconds long.
/// Started from outside the pool, each loop would hand its work over and put the calling
/// thread to sleep until it is done (two thread switches per loop); and a rayon worker that
/// finds no work for a few microseconds goes to sleep, so that every loop after a serial
/// moment (or after a loop that ended unevenly) first has to wake it. Both cost as much as the
/// loop itself for a small set. Runs and benchmarks therefore drive their whole stepping loop
/// through this: the other workers poll for the pool's jobs ([`rayon::yield_now`]) instead of
/// sleeping, and give their core to the operating system ([`std::thread::yield_now`]) when
/// there is none, so a run holds its threads' cores while it lasts, as an OpenMP code with an
/// active wait policy does. Only one call at a time keeps workers busy: a call made while
/// another is active (a nested one, or one from another thread) runs its loops as plain rayon
/// loops, so that two sets of waiting workers can never wait on each other. Results do not
/// depend on which thread runs what. On a shared machine, the environment variable
/// `SPHMOMENTS_BUSY_WAIT=0` turns the waiting off (see [`busy_wait_enabled`]).
pub fn in_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    /// Calls of `in_pool` under way.
    static ACTIVE: AtomicUsize = AtomicUsize::new(0);
    /// Decrements [`ACTIVE`] however the call ends (a panic included).
    struct Leave;
    impl Drop for Leave {
        fn drop(&mut self) {
            ACTIVE.fetch_sub(1, Ordering::AcqRel);
        }
    }
    let first = ACTIVE.fetch_add(1, Ordering::AcqRel) == 0 && busy_wait_enabled();
    let _leave = Leave;
    let done = AtomicBool::new(false);
    let done = &done;
    rayon::scope(|s| {
        let me = rayon::current_thread_index();
        if first && rayon::current_num_threads() > 1 {
            s.spawn_broadcast(move |_, ctx| {
                if Some(ctx.index()) == me {
                    return;
                }
                let mut idle = 0u32;
                while !done.load(Ordering::Acquire) {
                    if rayon::yield_now() == Some(rayon::Yield::Executed) {
                        idle = 0;
                    } else if idle < 64 {
                        idle += 1;
                        std::hint::spin_loop();
                    } else {
                        std::thread::yield_now();
                    }
                }
            });
        }
        let result = f();
        done.store(true, Ordering::Release);
        result
    })
}

/// Whether [`in_pool`] keeps the pool's other workers busy-waiting: true unless the
/// environment variable `SPHMOMENTS_BUSY_WAIT` is `0`, `false`, `no` or `off` (read once per
/// process). Without it a run gives idle cores back at once (for a machine shared with other
/// work), at the cost of waking the workers for every parallel loop; results are the same bit
/// for bit.
pub fn busy_wait_enabled() -> bool {
    static ENABLED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ENABLED.get_or_init(|| {
        std::env::var("SPHMOMENTS_BUSY_WAIT").map_or(true, |v| {
            !matches!(
                v.trim().to_ascii_lowercase().as_str(),
                "0" | "false" | "no" | "off"
            )
        })
    })
}
