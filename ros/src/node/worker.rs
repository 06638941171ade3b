//! Long computations off the async runtime, on a thread of their own that
//! the runtime's shutdown does not wait for: a cycle, or an optimiser step,
//! of a large formation runs for seconds (10 aircraft × 350 strips: 4–8 s,
//! one dense solve that cannot be cut between surfaces), and tokio's
//! blocking pool held the node's exit at a signal until it ended. The tick
//! loop stops awaiting the job instead, and the process exits without it.
//!
//! Each worker runs its jobs on a rayon pool of its own, a thread per core,
//! so that a job's parallel parts run where the job does: on rayon's global
//! pool, a job called from outside it slept on a latch at every parallel
//! loop while the pool's threads worked (three threads for two cores, and a
//! wake-up each time), and the cycle's loops queued behind the optimiser's
//! (a job queued is run in turn). A worker either competes for the cores
//! as any thread does ([`Share::Full`]: the cycle) or takes what the others
//! leave ([`Share::Leftover`]: the optimiser beside the cycles), its pool's
//! threads [`LEFTOVER_NICE`] below the process: while both want the cores,
//! the kernel's scheduler gives the cycle about nine tenths of them (by
//! CFS's weights, 1024 against 110; the cycle idles between ticks, so over
//! a run it uses less), so that the ratios do not wait for the optimiser's
//! kernels. The OS priority is the mechanism because
//! rayon has none; nice is Linux's per-thread attribute, set through rustix
//! (a safe wrapper of the system call); elsewhere both run at the normal
//! priority.

use std::panic::AssertUnwindSafe;
use std::sync::mpsc;

use tokio::sync::oneshot;

type Task = Box<dyn FnOnce() + Send>;

/// How much of the machine a worker's jobs get.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Share {
    /// As much as any thread.
    Full,
    /// What the other threads leave: its pool's threads [`LEFTOVER_NICE`]
    /// below the process's priority.
    Leftover,
}

/// How much a [`Share::Leftover`] worker's threads' nice is above the
/// process's (nice runs from -20 to 19, the lowest priority; an
/// unprivileged process may always raise its threads' nice).
pub const LEFTOVER_NICE: i32 = 10;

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
    /// The worker named `name`: its thread, which hands each job to its
    /// pool and waits, and its pool's threads, `name` and their index
    /// (Linux shows a thread's first 15 bytes).
    pub fn spawn(name: &str, share: Share) -> std::io::Result<Self> {
        let (tasks, rx) = mpsc::channel::<Task>();
        let pool = pool(name, share)?;
        std::thread::Builder::new()
            .name(name.into())
            .spawn(move || rx.into_iter().for_each(|task| pool.install(task)))?;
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

/// A rayon pool of a thread per core, named `name` and their index, each
/// [`LEFTOVER_NICE`] below the process's priority when `share` says so.
fn pool(name: &str, share: Share) -> std::io::Result<rayon::ThreadPool> {
    let name = name.to_string();
    let builder = rayon::ThreadPoolBuilder::new().thread_name(move |i| format!("{name} {i}"));
    match share {
        Share::Full => builder,
        Share::Leftover => builder.start_handler(|_| lower_priority()),
    }
    .build()
    .map_err(std::io::Error::other)
}

/// Raises the calling thread's nice by [`LEFTOVER_NICE`], to 19 at most
/// (Linux; elsewhere nothing). A refusal is logged, not an error: the
/// thread then competes as any thread does.
fn lower_priority() {
    #[cfg(target_os = "linux")]
    {
        use rustix::process::{getpriority_process, setpriority_process};
        let me = Some(rustix::thread::gettid());
        let lowered = getpriority_process(me).and_then(|n| setpriority_process(me, (n + LEFTOVER_NICE).min(19)));
        if let Err(e) = lowered {
            tracing::warn!("could not lower a background thread's priority: {e}");
        }
    }
}

/// The calling thread's nice value (Linux).
#[cfg(all(test, target_os = "linux"))]
fn nice() -> i32 {
    rustix::process::getpriority_process(Some(rustix::thread::gettid())).unwrap()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Results come back in order; a panic is reported and the thread
    /// goes on with the next job.
    #[test]
    fn runs_reports_panics_and_goes_on() {
        let rt = tokio::runtime::Builder::new_current_thread().build().unwrap();
        let w = Worker::spawn("test worker", Share::Full).unwrap();
        assert_eq!(rt.block_on(w.run(|| 6 * 7)).unwrap(), 42);
        let e = rt.block_on(w.run(|| -> u8 { panic!("boom") })).unwrap_err();
        assert!(matches!(e, WorkerError::Panicked(ref m) if m == "boom"), "{e:?}");
        assert_eq!(rt.block_on(w.run(|| "after")).unwrap(), "after");
    }

    /// A job abandoned (its future dropped) does not hold the next.
    #[test]
    fn abandoned_job_is_dropped_quietly() {
        let rt = tokio::runtime::Builder::new_current_thread().build().unwrap();
        let w = Worker::spawn("test worker", Share::Full).unwrap();
        drop(w.run(|| std::thread::sleep(std::time::Duration::from_millis(50))));
        assert_eq!(rt.block_on(w.run(|| 1)).unwrap(), 1);
    }

    /// A job runs on its worker's pool, parallel parts included: a leftover
    /// worker's at the lowered priority, a full worker's at the caller's.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_leftover_worker_runs_below_the_others() {
        let rt = tokio::runtime::Builder::new_current_thread().build().unwrap();
        let base = nice();
        let seen = |name: &str, share| {
            let w = Worker::spawn(name, share).unwrap();
            let prefix = format!("{name} ");
            rt.block_on(w.run(move || {
                use rayon::prelude::*;
                let on_pool = |_| {
                    let named = std::thread::current().name().is_some_and(|s| s.starts_with(&prefix));
                    (nice(), named)
                };
                (0..64)
                    .into_par_iter()
                    .map(on_pool)
                    .chain([on_pool(0)])
                    .collect::<Vec<_>>()
            }))
            .unwrap()
        };
        for (name, share, expected) in [
            ("test full", Share::Full, base),
            ("test low", Share::Leftover, (base + LEFTOVER_NICE).min(19)),
        ] {
            for (n, named) in seen(name, share) {
                assert_eq!(n, expected, "{name}");
                assert!(named, "{name}: a part ran off the worker's pool");
            }
        }
    }
}
