//! Work off the window's thread: a scene load, a ray caster's build, a light analysis. The
//! window polls each job once a frame and stays responsive meanwhile; a finished job asks the
//! window for a frame so that its result shows at once.

use anyhow::{Context, Result};
use std::sync::mpsc::{channel, Receiver, TryRecvError};
use std::sync::Arc;
use std::time::Instant;
use winit::window::Window;

/// A job running on its own thread, giving one `T`.
#[derive(Debug)]
pub struct Background<T> {
    rx: Receiver<T>,
    /// When it started.
    pub started: Instant,
}

/// What [`Background::poll`] found.
#[derive(Debug)]
pub enum Poll<T> {
    /// Still running.
    Pending,
    /// Done.
    Ready(T),
    /// The thread ended without a result (it panicked).
    Lost,
}

impl<T: Send + 'static> Background<T> {
    /// Runs `work` on a new thread named `name`; when it is done, `wake` (the window) is asked
    /// for a redraw.
    pub fn spawn(name: &str, wake: Option<Arc<Window>>, work: impl FnOnce() -> T + Send + 'static) -> Result<Self> {
        let (tx, rx) = channel();
        std::thread::Builder::new()
            .name(name.to_string())
            .spawn(move || {
                let r = work();
                // The receiver may be gone (the job was dropped): nothing to do then.
                let _ = tx.send(r);
                if let Some(w) = wake {
                    w.request_redraw();
                }
            })
            .with_context(|| format!("starting the thread for {name}"))?;
        Ok(Background { rx, started: Instant::now() })
    }

    /// The result, once it is there (then the job is spent: later polls say [`Poll::Lost`]).
    pub fn poll(&self) -> Poll<T> {
        match self.rx.try_recv() {
            Ok(v) => Poll::Ready(v),
            Err(TryRecvError::Empty) => Poll::Pending,
            Err(TryRecvError::Disconnected) => Poll::Lost,
        }
    }

    /// Seconds since the start.
    pub fn elapsed_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    /// Polls until the job is no longer pending (at most 10 s).
    pub(crate) fn wait<T: Send + 'static>(job: &Background<T>) -> Poll<T> {
        let t = Instant::now();
        loop {
            match job.poll() {
                Poll::Pending if t.elapsed() < Duration::from_secs(10) => std::thread::sleep(Duration::from_millis(5)),
                p => return p,
            }
        }
    }

    #[test]
    fn gives_the_result_once_and_reports_a_panic() {
        let job = Background::spawn("test", None, || 6 * 7).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(wait(&job), Poll::Ready(42)));
        assert!(matches!(job.poll(), Poll::Lost), "spent");
        let bad =
            Background::spawn("test panic", None, || -> u32 { panic!("on purpose") }).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(wait(&bad), Poll::Lost));
    }
}
