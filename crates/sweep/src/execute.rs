//! Parallel execution of cases on a local rayon pool.
//!
//! Each case runs alone on one worker (`with_max_len(1)`: no two cases share a task), and its
//! result is handed to the calling thread as soon as it finishes, in completion order, with
//! its position in the input; callers that need case order put it back by that position
//! ([`crate::evaluate`]) or keep rows by case number ([`crate::Sweep::run`]). The pool is the
//! caller's own, so the global rayon pool (and any other sweep in the process) is untouched.

use crate::error::SweepError;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// The cores of this machine (1 when the system cannot tell).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}

/// The worker threads that run `items` cases when `jobs` are asked for (0: one per core):
/// never more than the cores nor than the cases, at least 1. More threads than cores only
/// share the cores (and a huge `--jobs` would start that many threads); more than the cases
/// would idle.
pub fn workers(jobs: usize, items: usize) -> usize {
    let cores = cores();
    let asked = if jobs == 0 { cores } else { jobs };
    asked.min(cores).min(items).max(1)
}

/// A pool of worker threads for `items` cases with `jobs` asked for ([`workers`]).
pub(crate) fn pool(jobs: usize, items: usize) -> Result<rayon::ThreadPool, String> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(workers(jobs, items))
        .build()
        .map_err(|e| format!("cannot start the worker threads: {e}"))
}

/// Run `eval` on every item on `pool`; `on_done(position, result)` is called on this thread as
/// each finishes. When `on_done` fails, no further item starts (those running finish and are
/// dropped) and its error is returned.
pub(crate) fn for_each_parallel<T, R, F, D>(
    pool: &rayon::ThreadPool,
    items: &[T],
    eval: F,
    mut on_done: D,
) -> Result<(), SweepError>
where
    T: Sync,
    R: Send,
    F: Fn(&T) -> R + Sync,
    D: FnMut(usize, R) -> Result<(), SweepError>,
{
    if items.is_empty() {
        return Ok(());
    }
    let abort = AtomicBool::new(false);
    let (tx, rx) = std::sync::mpsc::channel::<(usize, R)>();
    let mut failure = None;
    std::thread::scope(|s| {
        let abort = &abort;
        let eval = &eval;
        s.spawn(move || {
            pool.install(|| {
                items
                    .par_iter()
                    .enumerate()
                    .with_max_len(1)
                    .for_each_with(tx, |tx, (k, item)| {
                        if abort.load(Ordering::Relaxed) {
                            return;
                        }
                        let _ = tx.send((k, eval(item)));
                    });
            });
        });
        for (k, r) in rx.iter() {
            if let Err(e) = on_done(k, r) {
                failure = Some(e);
                abort.store(true, Ordering::Relaxed);
                break;
            }
        }
    });
    failure.map_or(Ok(()), Err)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn every_item_once_with_its_position() {
        let items: Vec<u64> = (0..50).collect();
        for jobs in [1, 2, 3] {
            let p = pool(jobs, items.len()).unwrap();
            let mut seen = vec![None; items.len()];
            for_each_parallel(
                &p,
                &items,
                |x| x * x,
                |k, r| {
                    assert!(seen[k].is_none());
                    seen[k] = Some(r);
                    Ok(())
                },
            )
            .unwrap();
            let want: Vec<Option<u64>> = items.iter().map(|x| Some(x * x)).collect();
            assert_eq!(seen, want);
        }
    }

    /// `--jobs 99999999999` starts no more threads than cores or cases; 0 means the cores.
    #[test]
    fn workers_are_capped_at_cores_and_cases() {
        let c = cores();
        assert_eq!(workers(99_999_999_999, 3), c.min(3));
        assert_eq!(workers(10_000, 1_000_000), c);
        assert_eq!(workers(0, 1_000_000), c);
        assert_eq!(workers(0, 1), 1);
        assert_eq!(workers(5, 0), 1);
        assert_eq!(workers(1, 100), 1);
        let p = pool(99_999_999_999, 3).unwrap();
        assert_eq!(p.current_num_threads(), c.min(3));
    }

    #[test]
    fn a_failing_consumer_stops_the_rest() {
        let items: Vec<u64> = (0..1000).collect();
        let p = pool(1, items.len()).unwrap();
        let mut n = 0;
        let r = for_each_parallel(
            &p,
            &items,
            |x| *x,
            |_, _| {
                n += 1;
                Err(SweepError::Merge {
                    reason: "stop".into(),
                })
            },
        );
        assert!(r.is_err());
        assert_eq!(n, 1);
    }
}
