//! Running library work from Python: without the GIL, on a worker thread,
//! with Ctrl-C checked and one stop flag per call.

use crate::errors::to_py;
use heliswim::app::Progress;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// One call's view of Ctrl-C: its own flag, so that concurrent calls (from
/// several Python threads) never stop each other.
pub(crate) struct Interrupt<'a>(&'a AtomicBool);
impl Progress for Interrupt<'_> {
    fn cancelled(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

/// Run `f` without the GIL on a worker thread while this (the caller's)
/// thread waits and checks for Ctrl-C every 50 ms; on Ctrl-C this call's
/// library work is asked to stop at its next check (between solves, between
/// sweep cases) and `KeyboardInterrupt` is raised. A panic becomes a
/// `RuntimeError`. Each call has its own stop flag.
pub(crate) fn compute<T: Send>(
    py: Python<'_>,
    f: impl FnOnce(&dyn Progress) -> heliswim::Result<T> + Send,
) -> PyResult<T> {
    use std::sync::mpsc;
    let stop = AtomicBool::new(false);
    let mut interrupted: Option<PyErr> = None;
    let joined = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel::<()>();
            let stop = &stop;
            let worker = scope.spawn(move || {
                let r =
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(&Interrupt(stop))));
                let _ = tx.send(());
                r
            });
            loop {
                match rx.recv_timeout(std::time::Duration::from_millis(50)) {
                    Ok(()) | Err(mpsc::RecvTimeoutError::Disconnected) => break,
                    Err(mpsc::RecvTimeoutError::Timeout) => {
                        if interrupted.is_none()
                            && let Err(e) = Python::attach(|py| py.check_signals())
                        {
                            stop.store(true, Ordering::SeqCst);
                            interrupted = Some(e);
                        }
                    }
                }
            }
            worker.join()
        })
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    match joined {
        Ok(Ok(v)) => v.map_err(to_py),
        Ok(Err(p)) | Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!(
                "heliswim internal error (please report): {msg}"
            )))
        }
    }
}
