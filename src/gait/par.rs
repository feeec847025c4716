//! The gait solve's work split over threads: stages 1–2 point by point on the half-sample grid, the shooting
//! segments of every residual evaluation of the trunk's boundary-value problem, and stage 4 sample by sample.
//!
//! Each part is a contiguous run of points (or segments), computed exactly as one thread computes it alone and
//! put back in order, so a result does not depend on the number of threads, bit for bit (tested). The calling
//! thread computes the first part and a thread pool of the solve's own (rayon, named `biped-cosim-gait-N`,
//! started at the first solve) the others ([`map`]). Its threads live as long as the process: a solve has a
//! dozen parallel steps, and threads started for each (scoped threads) cost a quarter of what two threads saved
//! (their start and their stacks' page faults). The pool is not rayon's global one, which a host application
//! may configure itself. In an FMU's shared library the pool's threads keep the library loaded (their
//! thread-local destructors pin it, as the C runtime does for any such thread), so a host's unload never pulls
//! code from under them.
//!
//! A process forked after the pool started (Python's `multiprocessing` forks by default on Linux) has no pool
//! threads: there the parts run on scoped threads started for them ([`std::thread::scope`]), which a fork
//! cannot leave behind (tested through FMPy, `tests/python/test_fmu_fork.py`).
//!
//! How many parts: [`set_threads`], else the environment variable [`THREADS_ENV`], else the cores up to
//! [`MAX_THREADS`]; the pool has one thread fewer than that default. With one part, the calling thread alone
//! runs it. A host that already runs one FMU instance per core (a parameter sweep) may set
//! `BIPED_COSIM_THREADS=1`.

use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

/// The environment variable that sets the number of threads of a gait solve (a whole number ≥ 1).
pub const THREADS_ENV: &str = "BIPED_COSIM_THREADS";

/// Most threads a gait solve uses by default (its parts get too short to pay for a thread beyond).
pub const MAX_THREADS: usize = 8;

/// The solve's own thread pool (rayon), started at its first use: [`default_threads`] − 1 threads, the calling
/// thread computing a part too; with the process it was started in (its threads exist only there). `None`
/// when the threads could not be started (the parts then run on scoped threads).
fn pool() -> &'static (u32, Option<rayon::ThreadPool>) {
    static POOL: OnceLock<(u32, Option<rayon::ThreadPool>)> = OnceLock::new();
    POOL.get_or_init(|| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(default_threads().saturating_sub(1).max(1))
            .thread_name(|i| format!("biped-cosim-gait-{i}"))
            .build()
            .ok();
        (std::process::id(), pool)
    })
}

/// Threads set by [`set_threads`] (0: not set).
static SET: AtomicUsize = AtomicUsize::new(0);

/// Sets the number of threads of every gait solve in this process from now on (`0`: back to the default).
pub fn set_threads(n: usize) {
    SET.store(n, Ordering::Relaxed);
}

/// The number of threads a gait solve uses now (see the module's documentation).
pub fn threads() -> usize {
    match SET.load(Ordering::Relaxed) {
        0 => default_threads(),
        n => n,
    }
}

/// [`THREADS_ENV`] if set to a whole number ≥ 1, else the cores up to [`MAX_THREADS`]; read once. A value that
/// is not such a number is reported once on standard error and ignored.
fn default_threads() -> usize {
    static DEFAULT: OnceLock<usize> = OnceLock::new();
    *DEFAULT.get_or_init(|| {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get().min(MAX_THREADS));
        match std::env::var(THREADS_ENV) {
            Err(_) => cores,
            Ok(v) => match v.trim().parse::<usize>() {
                Ok(n) if n >= 1 => n,
                _ => {
                    eprintln!(
                        "biped-cosim: {THREADS_ENV}={v:?} is not a whole number >= 1; using {cores} thread(s)"
                    );
                    cores
                }
            },
        }
    })
}

/// `0..len` cut into at most `parts` contiguous ranges of near-equal length, none shorter than `min_len`
/// (one range when `len < 2 * min_len`).
pub(crate) fn split(len: usize, parts: usize, min_len: usize) -> Vec<Range<usize>> {
    let parts = parts.min(len / min_len.max(1)).max(1);
    (0..parts)
        .map(|p| len * p / parts..len * (p + 1) / parts)
        .collect()
}

/// The items `0..weights.len()` cut into at most `parts` contiguous ranges of near-equal total weight, none
/// lighter than `min_weight` (one range when the total is below `2 * min_weight`).
pub(crate) fn split_weighted(
    weights: &[usize],
    parts: usize,
    min_weight: usize,
) -> Vec<Range<usize>> {
    let total: usize = weights.iter().sum();
    let parts = parts
        .min(total / min_weight.max(1))
        .min(weights.len())
        .max(1);
    let mut ranges = Vec::with_capacity(parts);
    let (mut start, mut acc) = (0, 0);
    for (i, w) in weights.iter().enumerate() {
        acc += w;
        // close a range once its share of the total is reached, or when only one item is left for each range
        // still to come
        let (p, left) = (ranges.len() + 1, weights.len() - (i + 1));
        if p < parts && left >= parts - p && (acc * parts >= total * p || left == parts - p) {
            ranges.push(start..i + 1);
            start = i + 1;
        }
    }
    ranges.push(start..weights.len());
    ranges
}

/// `f` of every item, the first on this thread and each other a task on the solve's pool; the results in the
/// items' order. A panic in any of them is resumed here.
///
/// The calling thread computes a part itself rather than hand all of them to the pool and wait: after the
/// caller has been busy elsewhere (a host running other models between two solves), a solve whose parts all
/// went to the pool took 18–23 ms instead of 12 (the default walk, 25 ms of other work before each solve), one
/// that keeps a part 12–14 ms.
pub(crate) fn map<I: Send, T: Send>(items: Vec<I>, f: impl Fn(I) -> T + Sync) -> Vec<T> {
    if items.len() <= 1 {
        return items.into_iter().map(f).collect();
    }
    let pool = match pool() {
        (process, Some(pool)) if *process == std::process::id() => pool,
        // forked from the process the pool runs in, or no pool
        _ => return map_scoped(items, f),
    };
    let f = &f;
    let mut out: Vec<Option<T>> = items.iter().map(|_| None).collect();
    pool.in_place_scope(|s| {
        let mut items = items.into_iter();
        let mut slots = out.iter_mut();
        let (first, first_slot) = (items.next(), slots.next());
        for (item, slot) in items.zip(slots) {
            s.spawn(move |_| *slot = Some(f(item)));
        }
        if let (Some(item), Some(slot)) = (first, first_slot) {
            *slot = Some(f(item));
        }
    });
    out.into_iter()
        .map(|t| t.expect("every part computed"))
        .collect()
}

/// [`map`] without the pool: the first item on this thread, each other on a thread started for it.
fn map_scoped<I: Send, T: Send>(items: Vec<I>, f: impl Fn(I) -> T + Sync) -> Vec<T> {
    let f = &f;
    std::thread::scope(|s| {
        let mut items = items.into_iter();
        let first = items.next();
        // the others started before this thread computes the first
        let others: Vec<_> = items.map(|i| s.spawn(move || f(i))).collect();
        let first = first.map(f);
        first
            .into_iter()
            .chain(others.into_iter().map(|h| match h.join() {
                Ok(t) => t,
                Err(e) => std::panic::resume_unwind(e),
            }))
            .collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_covers_the_range_in_order() {
        for (len, parts, min) in [
            (0, 2, 1),
            (1, 4, 1),
            (10, 3, 1),
            (3201, 2, 64),
            (100, 8, 64),
        ] {
            let r = split(len, parts, min);
            assert_eq!(r.first().unwrap().start, 0);
            assert_eq!(r.last().unwrap().end, len);
            assert!(r.windows(2).all(|w| w[0].end == w[1].start));
            assert!(r.len() <= parts.max(1));
            assert!(r.len() == 1 || r.iter().all(|x| x.len() >= min));
        }
        assert_eq!(split(100, 8, 64).len(), 1);
        assert_eq!(split(3201, 2, 64), vec![0..1600, 1600..3201]);
    }

    #[test]
    fn split_weighted_balances_and_keeps_every_item() {
        let w = [10, 10, 10, 10, 1, 1, 1, 37];
        let r = split_weighted(&w, 2, 1);
        assert_eq!(r, vec![0..4, 4..8]);
        let r = split_weighted(&w, 8, 1);
        assert_eq!(r.len(), 8);
        assert!(r.iter().all(|x| x.len() == 1));
        assert_eq!(split_weighted(&w, 3, 100), vec![0..8]);
        assert_eq!(split_weighted(&[], 2, 1), vec![0..0]);
        for parts in 1..6 {
            let r = split_weighted(&[5, 0, 0, 9, 2, 7, 7, 1, 3], parts, 2);
            assert_eq!(r[0].start, 0);
            assert_eq!(r.last().unwrap().end, 9);
            assert!(r
                .windows(2)
                .all(|w| w[0].end == w[1].start && !w[0].is_empty()));
        }
    }

    #[test]
    fn map_without_the_pool_keeps_the_order_and_resumes_panics() {
        assert_eq!(
            map_scoped((0..5).collect(), |i: usize| i * i),
            vec![0, 1, 4, 9, 16]
        );
        let caught = std::panic::catch_unwind(|| {
            map_scoped(vec![1, 2, 3], |i: i32| {
                assert!(i != 2, "item two");
                i
            })
        });
        assert!(caught.is_err());
    }

    #[test]
    fn map_keeps_the_order_and_resumes_panics() {
        let out = map((0..5).collect(), |i: usize| i * i);
        assert_eq!(out, vec![0, 1, 4, 9, 16]);
        let caught = std::panic::catch_unwind(|| {
            map(vec![1, 2, 3], |i: i32| {
                assert!(i != 3, "item three");
                i
            })
        });
        assert!(caught.is_err());
    }
}
