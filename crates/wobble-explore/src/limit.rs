//! Limits of the server: request sizes and the number of heavy computations at a time.

use crate::error::ApiError;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

/// Bounds on what one request may ask for and on the work in flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Most points along one chart axis.
    pub max_axis_points: usize,
    /// Most points of a chart (nx · ny).
    pub max_grid_points: usize,
    /// Longest simulation \[s\].
    pub max_t_end: f64,
    /// Most samples of a simulation's trajectory.
    pub max_samples: usize,
    /// Most integrator steps stored in a simulation (a diverging run stops there).
    pub max_stored_steps: usize,
    /// Largest request body \[bytes\] (the API has only GET endpoints).
    pub max_body_bytes: usize,
    /// Longest query string \[bytes\].
    pub max_query_bytes: usize,
    /// Heavy requests (stability, chart, simulate) computed at the same time.
    pub workers: usize,
    /// Heavy requests that may wait for a worker; beyond them the answer is 503.
    pub queue: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_axis_points: 1000,
            max_grid_points: 250_000,
            max_t_end: 300.0,
            max_samples: 20_000,
            max_stored_steps: 500_000,
            max_body_bytes: 16 * 1024,
            max_query_bytes: 8 * 1024,
            workers: 2,
            queue: 64,
        }
    }
}

impl Limits {
    /// Check the limits a server starts with: `workers` within 1 ≤ workers ≤
    /// [`wobble::executor::max_threads`] (each worker computes on a thread of its own, so
    /// workers are capped like any survey's threads; a semaphore of 2⁶⁴ − 1 permits does not
    /// exist).
    pub fn validate(&self) -> Result<(), wobble::ExecError> {
        wobble::executor::check_threads(Some(self.workers)).map_err(|e| wobble::ExecError {
            field: "workers",
            ..e
        })
    }
}

/// Admission of heavy requests: `workers` run, `queue` wait, the rest get 503.
#[derive(Debug)]
pub struct Limiter {
    permits: Arc<Semaphore>,
    waiting: AtomicUsize,
    workers: usize,
    queue: usize,
}

/// Decrements the waiting count when a queued request leaves the queue (also when its
/// client goes away and the request future is dropped).
struct Waiting<'a>(&'a AtomicUsize);

impl Drop for Waiting<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

impl Limiter {
    /// `workers` (at least 1) concurrent heavy requests and `queue` waiting ones.
    pub fn new(workers: usize, queue: usize) -> Self {
        Limiter {
            permits: Arc::new(Semaphore::new(workers.max(1))),
            waiting: AtomicUsize::new(0),
            workers: workers.max(1),
            queue,
        }
    }

    /// A worker slot: at once if one is free, else after waiting in the queue; 503 when
    /// the queue is full. The permit is held until the computation ends, also when the
    /// client has gone away meanwhile.
    pub async fn acquire(&self) -> Result<OwnedSemaphorePermit, ApiError> {
        if let Ok(p) = self.permits.clone().try_acquire_owned() {
            return Ok(p);
        }
        let before = self.waiting.fetch_add(1, Ordering::SeqCst);
        let guard = Waiting(&self.waiting);
        if before >= self.queue {
            drop(guard);
            return Err(ApiError::Busy(format!(
                "the server is busy: {} heavy requests running and {} waiting (the limit); retry in a moment",
                self.running(),
                self.queue
            )));
        }
        let p = self
            .permits
            .clone()
            .acquire_owned()
            .await
            .map_err(|_| ApiError::Internal("the worker pool is closed".into()))?;
        drop(guard);
        Ok(p)
    }

    /// Heavy requests waiting for a worker now.
    pub fn waiting(&self) -> usize {
        self.waiting.load(Ordering::SeqCst)
    }

    /// Heavy requests being computed now.
    pub fn running(&self) -> usize {
        self.workers - self.permits.available_permits()
    }
}
