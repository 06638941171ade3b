//! Long computations off the async runtime, on a thread of their own that
//! the runtime's shutdown does not wait for: a cycle, or an optimiser step,
//! of a large formation runs for seconds (10 aircraft × 350 strips: 4–8 s,
//! one dense solve that cannot be cut between surfaces), and tokio's
//! blocking pool held the node's exit at a signal until it ended. The tick
//! loop stops awaiting the job instead, and the process exits without it.
//!
//! A worker either competes for the cores as any thread does
//! ([`Share::Full`]: the cycle, whose parallel parts run on rayon's global
//! pool) or takes what the others leave ([`Share::Leftover`]: the optimiser
//! beside the cycles). A leftover worker's thread, and the rayon pool of its
//! own that its jobs' parallel parts run on, run at [`LEFTOVER_NICE`]: on
//! a machine the cycle and the optimiser both keep busy, the kernel's
//! scheduler then gives the cycle's threads about nine tenths of the cores
//! (CFS weights 1024 against 110), so that the ratios do not wait for the
//! optimiser's kernels. Sharing rayon's global pool instead, the cycle's
//! parallel jobs queued behind the optimiser's. The OS priority is the
//! mechanism because rayon has none (a job queued is run in turn); nice is
//! Linux's per-thread attribute, set through rustix (a safe wrapper of the
//! system call); elsewhere the worker runs at the normal priority.

use std::panic::AssertUnwindSafe;
use std::sync::mpsc;

use tokio::sync::oneshot;

type Task = Box<dyn FnOnce() + Send>;

/// How much of the machine a worker's jobs get.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Share {
    /// As much as any thread; parallel parts on rayon's global pool.
    Full,
    /// What the other threads leave: its jobs run on a rayon pool of its
    /// own (as many threads as the global one), [`LEFTOVER_NICE`] below
    /// the process's priority.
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
    /// The thread, named `name` (a leftover worker's pool threads are
    /// `name` and their index: Linux shows a thread's first 15 bytes).
    pub fn spawn(name: &str, share: Share) -> std::io::Result<Self> {
        let (tasks, rx) = mpsc::channel::<Task>();
        let pool = match share {
            Share::Full => None,
            Share::Leftover => Some(leftover_pool(name)?),
        };
        // A leftover worker's jobs run on its pool: its own thread only waits.
        std::thread::Builder::new()
            .name(name.into())
            .spawn(move || match pool {
                None => rx.into_iter().for_each(|task| task()),
                Some(pool) => rx.into_iter().for_each(|task| pool.install(task)),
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

/// A rayon pool of as many threads as the global one, named `name` and
/// their index, each [`LEFTOVER_NICE`] below the process's priority.
fn leftover_pool(name: &str) -> std::io::Result<rayon::ThreadPool> {
    let name = name.to_string();
    rayon::ThreadPoolBuilder::new()
        .num_threads(rayon::current_num_threads())
        .thread_name(move |i| format!("{name} {i}"))
        .start_handler(|_| lower_priority())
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

    /// A leftover worker's job runs at the lowered priority, and so do its
    /// parallel parts, on its own pool's threads; a full worker's at the
    /// caller's.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_leftover_worker_runs_below_the_others() {
        let rt = tokio::runtime::Builder::new_current_thread().build().unwrap();
        let base = nice();
        let full = Worker::spawn("test full", Share::Full).unwrap();
        assert_eq!(rt.block_on(full.run(nice)).unwrap(), base);
        let low = Worker::spawn("test low", Share::Leftover).unwrap();
        let seen = rt.block_on(low.run(|| {
            use rayon::prelude::*;
            let parts: Vec<(i32, Option<String>)> = (0..64)
                .into_par_iter()
                .map(|_| (nice(), std::thread::current().name().map(str::to_string)))
                .collect();
            (nice(), parts)
        }));
        let (own, parts) = seen.unwrap();
        let expected = (base + LEFTOVER_NICE).min(19);
        assert_eq!(own, expected);
        for (n, name) in parts {
            assert_eq!(n, expected);
            assert!(
                name.is_some_and(|s| s.starts_with("test low")),
                "a part ran off the worker's pool"
            );
        }
    }
}
