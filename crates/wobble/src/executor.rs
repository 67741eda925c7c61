//! The one analysis executor: a progress callback type and deterministic parallel maps.
//!
//! Every survey of the crate (stability sweeps and closed-form grids, basin maps, the two
//! directions of an amplitude sweep) runs its points through [`map_indexed`] or
//! [`for_each_chunk`]. Work is spread over rayon's threads (feature `parallel`), results are
//! placed by index, so the output is the same, byte for byte, for any number of threads
//! and any order of completion.
//!
//! ```
//! use wobble::executor::map_indexed;
//! let squares = map_indexed(5, Some(2), &|i| i * i)?;
//! assert_eq!(squares, [0, 1, 4, 9, 16]);
//! # Ok::<(), wobble::executor::ExecError>(())
//! ```

/// Progress callback: `(points done, points in total)`, called from whichever thread
/// finished the work, so possibly out of order (the counts only grow).
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// A progress callback that ignores everything.
pub fn no_progress(_done: usize, _total: usize) {}

/// The thread pool could not be set up.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field} = {}: {allowed}", wobble_fmt::value(value))]
pub struct ExecError {
    /// The option (`threads`).
    pub field: &'static str,
    /// Its value.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

/// How many worker threads per core a survey may ask for ([`max_threads`]).
pub const THREADS_PER_CORE: usize = 4;

/// The most worker threads a survey may use: [`THREADS_PER_CORE`] × the cores this
/// process may run on. More only adds start-up time and memory (10 000 threads took over
/// a minute to start for a 9-point map).
pub fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    THREADS_PER_CORE * cores
}

/// A `threads` option: `None` (rayon's global pool) or 1 ≤ t ≤ [`max_threads`].
///
/// ```
/// use wobble::executor::{check_threads, max_threads};
/// assert!(check_threads(Some(1)).is_ok() && check_threads(None).is_ok());
/// let e = check_threads(Some(max_threads() + 1)).unwrap_err();
/// assert_eq!(e.field, "threads");
/// assert!(check_threads(Some(0)).is_err());
/// ```
pub fn check_threads(threads: Option<usize>) -> Result<(), ExecError> {
    match threads {
        Some(0) => Err(ExecError {
            field: "threads",
            value: "0".into(),
            allowed: "at least 1 thread".into(),
        }),
        Some(t) if t > max_threads() => Err(ExecError {
            field: "threads",
            value: t.to_string(),
            allowed: format!(
                "at most {} ({THREADS_PER_CORE} per core, {} cores here)",
                max_threads(),
                max_threads() / THREADS_PER_CORE
            ),
        }),
        _ => Ok(()),
    }
}

/// The default limit on what one survey or analysis allocates for its results and working
/// matrices, estimated before anything is allocated: 2 GiB (the default of
/// [`crate::sweep::DEFAULT_MAX_BYTES`] too). The CLI's `--max-memory` raises it.
pub const DEFAULT_MAX_MEMORY: u64 = 2 << 30;

/// The reason to refuse work whose memory estimate `bytes` exceeds `limit`, naming both
/// and the option that raises the limit; `None` within the limit.
///
/// ```
/// use wobble::executor::memory_over;
/// assert_eq!(memory_over(1 << 20, 2 << 20), None);
/// assert_eq!(
///     memory_over(3 << 30, 2 << 30).unwrap(),
///     "needs about 3.0 GiB, more than the limit of 2.0 GiB (raise it: the CLI's --max-memory, Python's max_memory=)"
/// );
/// ```
pub fn memory_over(bytes: u128, limit: u64) -> Option<String> {
    (bytes > limit as u128).then(|| {
        format!(
            "needs about {}, more than the limit of {} (raise it: the CLI's --max-memory, Python's max_memory=)",
            crate::sweep::human_bytes(bytes),
            crate::sweep::human_bytes(limit as u128)
        )
    })
}

/// The size of rayon's global pool, `RAYON_NUM_THREADS`, checked like a `threads` option
/// (0 or unset means all cores, as rayon reads it).
pub fn check_env_threads() -> Result<(), ExecError> {
    let Ok(v) = std::env::var("RAYON_NUM_THREADS") else {
        return Ok(());
    };
    match v.trim().parse::<usize>() {
        Ok(0) => Ok(()),
        Ok(t) => check_threads(Some(t)).map_err(|e| ExecError {
            field: "RAYON_NUM_THREADS",
            ..e
        }),
        Err(_) => Err(ExecError {
            field: "RAYON_NUM_THREADS",
            value: crate::fmt::echo(&v),
            allowed: "a whole number of threads (0: all cores)".into(),
        }),
    }
}

/// `f(0), …, f(n − 1)` in order, in parallel when the feature `parallel` is on, one index
/// per task (the points of a survey cost very different amounts), on a pool of `threads`
/// threads if given (else rayon's global pool: all cores or `RAYON_NUM_THREADS`);
/// `threads` must pass [`check_threads`]. `threads = Some(1)` runs on the calling thread,
/// without a pool (what a task of a distributed run wants: its worker already runs one
/// task per core).
pub fn map_indexed<T: Send>(
    n: usize,
    threads: Option<usize>,
    f: &(dyn Fn(usize) -> T + Sync),
) -> Result<Vec<T>, ExecError> {
    check_threads(threads)?;
    if threads == Some(1) {
        return Ok((0..n).map(f).collect());
    }
    #[cfg(feature = "parallel")]
    {
        let go = || map(n, f);
        match threads {
            None => Ok(go()),
            Some(t) => {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .build()
                    .map_err(|e| ExecError {
                        field: "threads",
                        value: t.to_string(),
                        allowed: format!("cannot start the thread pool: {e}"),
                    })?;
                Ok(pool.install(go))
            }
        }
    }
    #[cfg(not(feature = "parallel"))]
    {
        let _ = threads;
        Ok((0..n).map(f).collect())
    }
}

/// `f(0), …, f(n − 1)` in order on rayon's global pool (in parallel when the feature
/// `parallel` is on), one index per task.
///
/// A panic in one index stops the others: the indices not yet started are skipped, and
/// the first panic is resumed once the running ones return. (Rayon alone runs every other
/// index to completion before it propagates a panic: a survey interrupted from its
/// progress callback — Python's Ctrl-C, which unwinds out of the callback — went on
/// computing all its points on the shared pool, and the next call waited for them.)
pub fn map<T: Send>(n: usize, f: &(dyn Fn(usize) -> T + Sync)) -> Vec<T> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
        use std::sync::atomic::{AtomicBool, Ordering};
        let failed = AtomicBool::new(false);
        let first = std::sync::Mutex::new(None);
        let out: Vec<Option<T>> = (0..n)
            .into_par_iter()
            .with_max_len(1)
            .map(|k| {
                if failed.load(Ordering::Relaxed) {
                    return None;
                }
                match catch_unwind(AssertUnwindSafe(|| f(k))) {
                    Ok(v) => Some(v),
                    Err(p) => {
                        failed.store(true, Ordering::Relaxed);
                        first
                            .lock()
                            .unwrap_or_else(std::sync::PoisonError::into_inner)
                            .get_or_insert(p);
                        None
                    }
                }
            })
            .collect();
        if let Some(p) = first
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
        {
            resume_unwind(p);
        }
        out.into_iter()
            .map(|v| v.expect("every index ran"))
            .collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..n).map(f).collect()
    }
}

/// Call `f(k, chunk)` for every `chunk`-long piece `k` of `out` (the rows of a grid, x
/// fastest), in parallel when the feature `parallel` is on. `f` fills its piece in place,
/// so where each result lands does not depend on the scheduling. A panic in one piece
/// stops the others, as in [`map`].
pub fn for_each_chunk<T: Send>(out: &mut [T], chunk: usize, f: impl Fn(usize, &mut [T]) + Sync) {
    if out.is_empty() || chunk == 0 {
        return;
    }
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
        use std::sync::atomic::{AtomicBool, Ordering};
        let failed = AtomicBool::new(false);
        let first = std::sync::Mutex::new(None);
        out.par_chunks_mut(chunk).enumerate().for_each(|(k, row)| {
            if failed.load(Ordering::Relaxed) {
                return;
            }
            if let Err(p) = catch_unwind(AssertUnwindSafe(|| f(k, row))) {
                failed.store(true, Ordering::Relaxed);
                first
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .get_or_insert(p);
            }
        });
        if let Some(p) = first
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
        {
            resume_unwind(p);
        }
    }
    #[cfg(not(feature = "parallel"))]
    for (k, row) in out.chunks_mut(chunk).enumerate() {
        f(k, row);
    }
}

/// `(a(), b())`, in parallel when the feature `parallel` is on.
pub fn join<A: Send, B: Send>(
    a: impl FnOnce() -> A + Send,
    b: impl FnOnce() -> B + Send,
) -> (A, B) {
    #[cfg(feature = "parallel")]
    {
        rayon::join(a, b)
    }
    #[cfg(not(feature = "parallel"))]
    {
        (a(), b())
    }
}
