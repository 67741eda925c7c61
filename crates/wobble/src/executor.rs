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
#[error("{field} = {value}: {allowed}")]
pub struct ExecError {
    /// The option (`threads`).
    pub field: &'static str,
    /// Its value.
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

/// `f(0), …, f(n − 1)` in order, in parallel when the feature `parallel` is on, one index
/// per task (the points of a survey cost very different amounts), on a pool of `threads`
/// threads if given (else rayon's global pool: all cores or `RAYON_NUM_THREADS`).
/// `threads = Some(1)` runs on the calling thread, without a pool (what a task of a
/// distributed run wants: its worker already runs one task per core).
pub fn map_indexed<T: Send>(
    n: usize,
    threads: Option<usize>,
    f: &(dyn Fn(usize) -> T + Sync),
) -> Result<Vec<T>, ExecError> {
    if threads == Some(0) {
        return Err(ExecError {
            field: "threads",
            value: "0".into(),
            allowed: "at least 1 thread".into(),
        });
    }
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
pub fn map<T: Send>(n: usize, f: &(dyn Fn(usize) -> T + Sync)) -> Vec<T> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        (0..n).into_par_iter().with_max_len(1).map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    {
        (0..n).map(f).collect()
    }
}

/// Call `f(k, chunk)` for every `chunk`-long piece `k` of `out` (the rows of a grid, x
/// fastest), in parallel when the feature `parallel` is on. `f` fills its piece in place,
/// so where each result lands does not depend on the scheduling.
pub fn for_each_chunk<T: Send>(out: &mut [T], chunk: usize, f: impl Fn(usize, &mut [T]) + Sync) {
    if out.is_empty() || chunk == 0 {
        return;
    }
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(chunk)
            .enumerate()
            .for_each(|(k, row)| f(k, row));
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
