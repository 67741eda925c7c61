//! Long calls: run the work on a worker thread with the GIL released, and keep the calling
//! thread responsive — every [`POLL`] it takes the GIL for a moment to run Python's signal
//! handlers (Ctrl-C → `KeyboardInterrupt`) and to report progress.
//!
//! Cancelling: the library's sweep and basin report progress through a callback but have
//! no way to be stopped, so [`Control::tick`] (called from that callback) unwinds the
//! worker with the private payload [`Interrupted`] once the call was cancelled; rayon
//! propagates it, each busy row finishes first. The calling thread does not wait for
//! that: it raises `KeyboardInterrupt` at once and the worker ends on its own. A
//! simulation with a built-in history has no callback at all and runs to its end in the
//! background (bounded by its step limit); one with a Python history or a previous
//! simulation as history is stopped by a terminal event that watches the same flag.

use crate::errors;
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::{Arc, Once};
use std::time::Duration;

/// How often the waiting thread checks signals and reports progress.
pub const POLL: Duration = Duration::from_millis(50);

/// The panic payload that stops a cancelled worker (never shown).
pub struct Interrupted;

/// Keep the default panic message for real panics, print nothing for [`Interrupted`].
pub fn install_panic_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if info.payload().is::<Interrupted>() {
                return;
            }
            previous(info)
        }));
    });
}

/// Shared between the waiting thread and the worker.
#[derive(Clone, Default)]
pub struct Control {
    /// Points (or other units of work) done.
    pub done: Arc<AtomicUsize>,
    /// Set when the call was cancelled.
    pub cancel: Arc<AtomicBool>,
}

impl Control {
    /// Record progress; stop the worker if the call was cancelled.
    pub fn tick(&self, done: usize) {
        self.done.fetch_max(done, Ordering::Relaxed);
        if self.cancelled() {
            std::panic::panic_any(Interrupted);
        }
    }
    /// Whether the call was cancelled.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// Run `work` on a worker thread; wait with the GIL released, checking signals and calling
/// `progress(done, total)` every [`POLL`]. A Python exception from a signal handler or from
/// `progress` cancels the work and is raised here at once.
pub fn run_watched<T: Send + 'static>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    total: usize,
    work: impl FnOnce(Control) -> T + Send + 'static,
) -> PyResult<T> {
    run_watched_by(py, progress, total, Control::default(), work)
}

/// [`run_watched`] with the control `ctl` made beforehand (a Python law that must stop
/// with the call holds its cancel flag).
pub fn run_watched_by<T: Send + 'static>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    total: usize,
    ctl: Control,
    work: impl FnOnce(Control) -> T + Send + 'static,
) -> PyResult<T> {
    let worker_ctl = ctl.clone();
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("wobble-worker".into())
        .spawn(move || {
            let r = catch_unwind(AssertUnwindSafe(|| work(worker_ctl)));
            let _ = tx.send(r);
        })
        .map_err(|e| errors::InternalError::new_err(format!("cannot start a thread: {e}")))?;
    let mut rx = rx;
    loop {
        let (back, got) = py.detach(move || {
            let g = rx.recv_timeout(POLL);
            (rx, g)
        });
        rx = back;
        match got {
            Ok(Ok(v)) => {
                if let Some(cb) = progress {
                    cb.call1((total, total))?;
                }
                return Ok(v);
            }
            Ok(Err(payload)) => {
                if payload.is::<Interrupted>() {
                    return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(()));
                }
                return Err(errors::internal(&*payload));
            }
            Err(RecvTimeoutError::Timeout) => {
                let step = py.check_signals().and_then(|()| match progress {
                    Some(cb) => cb
                        .call1((ctl.done.load(Ordering::Relaxed).min(total), total))
                        .map(|_| ()),
                    None => Ok(()),
                });
                if let Err(e) = step {
                    ctl.cancel.store(true, Ordering::Relaxed);
                    return Err(e);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(errors::InternalError::new_err(
                    "the worker thread ended without a result",
                ))
            }
        }
    }
}
