//! Limits of the server: request sizes and the number of heavy computations at a time.

use crate::error::ApiError;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;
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
    /// Longest request target (path and query) \[bytes\]; beyond it 414.
    pub max_target_bytes: usize,
    /// Longest request head (request line and headers) \[bytes\]; beyond it 431.
    pub max_head_bytes: usize,
    /// Most header fields of a request; beyond them 431.
    pub max_headers: usize,
    /// Connections open at the same time; beyond them a new one gets 503 and is closed.
    pub max_connections: usize,
    /// Time a client has to send a whole request head (also the longest idle time of a
    /// kept-alive connection); then the connection is closed.
    pub header_read_timeout: Duration,
    /// At shutdown, time the requests in flight get to finish before every connection
    /// is dropped.
    pub shutdown_grace: Duration,
}

/// Most heavy requests waiting for a worker ([`Limits::check`]).
pub const MAX_QUEUE: usize = 100_000;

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
            max_target_bytes: 32 * 1024,
            max_head_bytes: 64 * 1024,
            max_headers: 100,
            max_connections: 512,
            header_read_timeout: Duration::from_secs(10),
            shutdown_grace: Duration::from_millis(500),
        }
    }
}

impl Limits {
    /// Heavy requests at a time: 1 to [`wobble::executor::max_threads`] (4 per core);
    /// the message says what is allowed.
    pub fn check_workers(workers: usize) -> Result<(), String> {
        let most = wobble::executor::max_threads();
        if workers == 0 {
            Err("need at least 1".into())
        } else if workers > most {
            Err(format!(
                "at most {most} ({} per core, {} cores here)",
                wobble::executor::THREADS_PER_CORE,
                most / wobble::executor::THREADS_PER_CORE
            ))
        } else {
            Ok(())
        }
    }

    /// Whether these limits can be served: workers as [`Limits::check_workers`], the
    /// queue at most [`MAX_QUEUE`], at least one connection, a head of at least 1 KiB
    /// holding the longest target, at least one header field.
    pub fn check(&self) -> Result<(), String> {
        Limits::check_workers(self.workers)
            .map_err(|e| format!("workers = {}: {e}", self.workers))?;
        if self.queue > MAX_QUEUE {
            return Err(format!("queue = {}: at most {MAX_QUEUE}", self.queue));
        }
        if self.max_connections == 0 || self.max_headers == 0 {
            return Err("max_connections and max_headers must be at least 1".into());
        }
        if self.max_head_bytes < 1024 || self.max_target_bytes >= self.max_head_bytes {
            return Err(format!(
                "max_head_bytes = {} must be at least 1024 and above max_target_bytes = {}",
                self.max_head_bytes, self.max_target_bytes
            ));
        }
        Ok(())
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

/// Decrements the waiting count when a queued request leaves the queue (also when the
/// request future is dropped: its connection failed — a client that only shut its side
/// is answered, `crate::server`).
struct Waiting<'a>(&'a AtomicUsize);

impl Drop for Waiting<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

impl Limiter {
    /// `workers` (at least 1) concurrent heavy requests and `queue` waiting ones.
    pub fn new(workers: usize, queue: usize) -> Self {
        // beyond tokio's bound the semaphore would panic ([`Limits::check`] is far lower)
        let workers = workers.clamp(1, Semaphore::MAX_PERMITS);
        Limiter {
            permits: Arc::new(Semaphore::new(workers)),
            waiting: AtomicUsize::new(0),
            workers,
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
