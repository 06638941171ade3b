//! The live node's optimiser beside the cycles: a task that takes the
//! newest cycle's formation, runs the next few SQP iterations on it from
//! its own state ([`advise_placed`] with a small iteration budget, from
//! the formation as the cycle placed and trimmed it for its ratios, so
//! that the step does not place it again), stores
//! the result for the next cycle to publish, and starts again on whatever
//! formation is newest then, with the sweet spots of what has settled
//! ([`super::sweet_spot`]). Cycles never wait for it; formations it had no
//! time for are passed over, not queued. Its steps run on a [`Worker`], so
//! that a step of a large formation does not hold the node's exit.

use std::sync::{Arc, Mutex};

use tokio::sync::watch;

use super::cycle::{Job, Recommendation};
use super::worker::Worker;
use formation_drag::advice::{ValidSettings, WarmStart, advise_from, advise_placed};

/// One step to run: the formation, the settings, the iteration budget.
#[derive(Clone)]
struct Step {
    job: Job,
    settings: ValidSettings,
    iterations: usize,
}

/// The handle of the optimiser task.
pub struct Background {
    steps: watch::Sender<Option<Step>>,
    latest: Arc<Mutex<Option<Recommendation>>>,
}

impl Background {
    /// Starts the task on `rt`, its steps on `worker`.
    pub fn spawn(rt: &tokio::runtime::Runtime, worker: Worker) -> Self {
        let (steps, mut rx) = watch::channel(None::<Step>);
        let latest = Arc::new(Mutex::new(None));
        let sink = latest.clone();
        rt.spawn(async move {
            let mut warm: Option<WarmStart> = None;
            let mut last: Option<Recommendation> = None;
            while rx.changed().await.is_ok() {
                let Some(step) = rx.borrow_and_update().clone() else {
                    continue;
                };
                let from = warm.take();
                let before = last.take();
                let Step {
                    job,
                    settings,
                    iterations,
                } = step;
                let run = move || {
                    // From the cycle's own placement of the formation, when it
                    // handed one on.
                    let step = settings.step(iterations);
                    let (advice, next) = match &job.placed {
                        Some(placed) => advise_placed(placed, &step, from.as_ref())?,
                        None => advise_from(&job.scene, &step, from.as_ref())?,
                    };
                    let r = Recommendation::new(job.stamp, advice, &job.scene, &settings, before.as_ref());
                    Ok::<_, formation_drag::advice::AdviceError>((r, next))
                };
                match worker.run(run).await {
                    Ok(Ok((recommendation, next))) => {
                        warm = Some(next);
                        last = Some(recommendation.clone());
                        *sink.lock().unwrap_or_else(|e| e.into_inner()) = Some(recommendation);
                    }
                    // The cycle reports the model's failure for the same
                    // formation; the optimiser starts cold on the next.
                    Ok(Err(e)) => tracing::debug!("the optimiser's step failed: {e}"),
                    Err(e) => tracing::error!("the optimiser's step failed: {e}"),
                }
            }
        });
        Background { steps, latest }
    }

    /// Hands the optimiser the newest formation, in place of any it has
    /// not started yet.
    pub fn submit(&self, job: Job, settings: &ValidSettings, iterations: usize) {
        self.steps.send_replace(Some(Step {
            job,
            settings: settings.clone(),
            iterations,
        }));
    }

    /// The optimiser's latest result.
    pub fn latest(&self) -> Option<Recommendation> {
        self.latest.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}
