//! Long computations off the async runtime, on a thread of their own that
//! the runtime's shutdown does not wait for: a cycle, or an optimiser step,
//! of a large formation runs for seconds (10 aircraft × 350 strips: 4–8 s,
//! one dense solve that cannot be cut between surfaces), and tokio's
//! blocking pool held the node's exit at a signal until it ended. The tick
//! loop stops awaiting the job instead, and the process exits without it.

use std::panic::AssertUnwindSafe;
use std::sync::mpsc;

use tokio::sync::oneshot;

type Task = Box<dyn FnOnce() + Send>;

/// A job did not return a result.
#[derive(Debug, thiserror::Error)]
pub enum WorkerError {
    /// The job panicked; the field is its panic message (empty when not a
    /// string).
    #[error("it panicked: {0}")]
    Panicked(String),
    /// The worker's thread has ended: the job was not run, or its result was
    /// lost.
    #[error("its thread is gone")]
    Gone,
}

/// One thread running the jobs handed to it, one after the other.
pub struct Worker {
    tasks: mpsc::Sender<Task>,
}

impl Worker {
    /// The thread, named `name`.
    pub fn spawn(name: &str) -> std::io::Result<Self> {
        let (tasks, rx) = mpsc::channel::<Task>();
        std::thread::Builder::new().name(name.into()).spawn(move || {
            for task in rx {
                task();
            }
        })?;
        Ok(Worker { tasks })
    }

    /// Runs `f` on the thread; the result, or why there is none. Dropping
    /// the future abandons the result, not the job.
    pub fn run<T, F>(&self, f: F) -> impl Future<Output = Result<T, WorkerError>> + use<T, F>
    where
        T: Send + 'static,
        F: FnOnce() -> T + Send + 'static,
    {
        let (tx, rx) = oneshot::channel();
        let task: Task = Box::new(move || {
            let out = std::panic::catch_unwind(AssertUnwindSafe(f)).map_err(|p| {
                WorkerError::Panicked(
                    p.downcast_ref::<&str>()
                        .map(|s| s.to_string())
                        .or_else(|| p.downcast_ref::<String>().cloned())
                        .unwrap_or_default(),
                )
            });
            let _ = tx.send(out);
        });
        let sent = self.tasks.send(task).is_ok();
        async move {
            if !sent {
                return Err(WorkerError::Gone);
            }
            rx.await.unwrap_or(Err(WorkerError::Gone))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Results come back in order; a panic is reported and the thread
    /// goes on with the next job.
    #[test]
    fn runs_reports_panics_and_goes_on() {
        let rt = tokio::runtime::Builder::new_current_thread().build().unwrap();
        let w = Worker::spawn("test worker").unwrap();
        assert_eq!(rt.block_on(w.run(|| 6 * 7)).unwrap(), 42);
        let e = rt.block_on(w.run(|| -> u8 { panic!("boom") })).unwrap_err();
        assert!(matches!(e, WorkerError::Panicked(ref m) if m == "boom"), "{e:?}");
        assert_eq!(rt.block_on(w.run(|| "after")).unwrap(), "after");
    }

    /// A job abandoned (its future dropped) does not hold the next.
    #[test]
    fn abandoned_job_is_dropped_quietly() {
        let rt = tokio::runtime::Builder::new_current_thread().build().unwrap();
        let w = Worker::spawn("test worker").unwrap();
        drop(w.run(|| std::thread::sleep(std::time::Duration::from_millis(50))));
        assert_eq!(rt.block_on(w.run(|| 1)).unwrap(), 1);
    }
}
