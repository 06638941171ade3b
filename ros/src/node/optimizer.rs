//! The live node's optimiser beside the cycles: a task that takes the
//! newest cycle's formation, runs the next few SQP iterations on it from
//! its own state ([`advise_placed`] with a small iteration budget, from
//! the formation as the cycle placed and trimmed it for its ratios, so
//! that the step does not place it again), stores
//! the result for the next cycle to publish, and starts again on whatever
//! formation is newest then, with the sweet spots of what has settled
//! ([`super::sweet_spot`]). Cycles never wait for it; formations it had no
//! time for are passed over, not queued. Its steps run on a [`Worker`], so
//! that a step of a large formation does not hold the node's exit. The
//! task takes each step out of its slot: a formation placed for it (a
//! frame of several `n × n` matrices) is not kept once run, however long
//! the next one takes to come.

use std::sync::{Arc, Mutex};

use tokio::sync::watch;

use super::cycle::{Job, Recommendation};
use super::worker::Worker;
use formation_drag::advice::{ValidSettings, WarmStart, advise_from, advise_placed};

/// One step to run: the formation, the settings, the iteration budget.
struct Step {
    job: Job,
    settings: ValidSettings,
    iterations: usize,
}

/// The newest step not started yet, if any.
type Slot = Arc<Mutex<Option<Step>>>;

/// The handle of the optimiser task.
pub struct Background {
    /// Wakes the task for a new step; dropped, it ends the task.
    wake: watch::Sender<()>,
    newest: Slot,
    latest: Arc<Mutex<Option<Recommendation>>>,
}

impl Background {
    /// Starts the task on `rt`, its steps on `worker`.
    pub fn spawn(rt: &tokio::runtime::Runtime, worker: Worker) -> Self {
        let (wake, mut rx) = watch::channel(());
        let (newest, latest) = (Slot::default(), Arc::new(Mutex::new(None)));
        let (slot, sink) = (newest.clone(), latest.clone());
        rt.spawn(async move {
            let mut warm: Option<WarmStart> = None;
            let mut last: Option<Recommendation> = None;
            while rx.changed().await.is_ok() {
                let Some(step) = slot.lock().unwrap_or_else(|e| e.into_inner()).take() else {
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
        Background { wake, newest, latest }
    }

    /// Hands the optimiser the newest formation, in place of any it has
    /// not started yet.
    pub fn submit(&self, job: Job, settings: &ValidSettings, iterations: usize) {
        let step = Step {
            job,
            settings: settings.clone(),
            iterations,
        };
        *self.newest.lock().unwrap_or_else(|e| e.into_inner()) = Some(step);
        self.wake.send_replace(());
    }

    /// The optimiser's latest result.
    pub fn latest(&self) -> Option<Recommendation> {
        self.latest.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::msgs::Time;
    use crate::node::worker::Share;
    use formation_drag::advice::ratios_from;
    use formation_drag::scene::Scene;
    use std::time::{Duration, Instant};

    /// Once its step has run, the optimiser holds nothing of the formation
    /// placed for it: the test's own handle is the last. (Kept in the
    /// slot, a 50 × 40 formation's frame holds a quarter of a GiB.)
    #[test]
    fn a_step_run_keeps_nothing_of_its_formation() {
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .enable_all()
            .build()
            .unwrap();
        let background = Background::spawn(&rt, Worker::spawn("fd test", Share::Full).unwrap());
        let yaml = "surfaces:\n  \
            - {id: lead, span: 10, root_chord: 1, panels: 12, alpha_deg: 5}\n  \
            - {id: right, span: 10, root_chord: 1, panels: 12, alpha_deg: 5, position: [5, 9.5, 0]}\n";
        let scene = Scene::from_yaml(yaml).unwrap();
        let settings = ValidSettings::default();
        let placed = Arc::new(ratios_from(&scene, &settings, None).unwrap().0);
        let job = Job {
            scene,
            stamp: Time::default(),
            placed: Some(placed.clone()),
        };
        background.submit(job, &settings, 2);
        let until = Instant::now() + Duration::from_secs(60);
        while background.latest().is_none() && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(10));
        }
        assert!(background.latest().is_some(), "the step ran");
        assert_eq!(Arc::strong_count(&placed), 1);
    }
}
