//! Every cycle of the golden replay (`tests/data/formation3_2s`, 40 cycles
//! of a drifting V of three) recomputed from scratch: each wing's published
//! drag ratio against a cold trim of that cycle's formation in the
//! optimiser's model (no warm start, no state carried), within 1e-5; each
//! settled trailer's recommended offset and predicted ratio against a cold
//! optimisation of the same formation, within 1e-4 leader span and 1e-5.
//! What a cycle carries from the one before (the trim, the optimiser's
//! iterate and curvature, the sweet spots) must not move what it publishes:
//! the check the speed work's reuse between cycles has to keep.

use std::path::Path;

use formation_drag::advice::{AdviceStatus, advise};
use formation_drag_ros::bag::{BagError, BagReader};
use formation_drag_ros::node::cycle::{Job, NODE_NAME};
use formation_drag_ros::node::msgs::{FormationAdvice, WingAdvice};
use formation_drag_ros::node::params::Parameters;
use formation_drag_ros::node::replay::replay;

/// The largest differences found, and how many figures were compared.
#[derive(Default)]
struct Worst {
    ratio: f64,
    offset: f64,
    predicted: f64,
    ratios: usize,
    offsets: usize,
}

#[test]
fn every_golden_cycle_recomputed_cold_agrees() {
    let top = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let params = top.join("tests/data/replay_params.yaml");
    let p = Parameters::load(&[params.display().to_string()], &[], &format!("/{NODE_NAME}")).unwrap();
    let config = p.config().unwrap();
    let settings = config.advice_settings().unwrap();
    let span = config.wing_of(&config.leader).span;
    let mut cycles: Vec<(FormationAdvice, Job)> = Vec::new();
    let mut bag = BagReader::open(&top.join("tests/data/formation3_2s")).unwrap();
    replay::<BagError>(
        &mut bag,
        &config,
        &settings,
        |_, out| {
            cycles.extend(out.job.clone().map(|job| (out.advice.clone(), job)));
            Ok(())
        },
        |_| {},
    )
    .unwrap();
    assert_eq!(cycles.len(), 40, "every cycle modelled the formation");
    let mut worst = Worst::default();
    for (advice, job) in &cycles {
        // A cold optimisation; its `now` is the cold trim where the
        // aircraft are (what `ratios_from` gives without a warm start).
        let cold = advise(&job.scene, &settings).unwrap();
        let now = &cold.now;
        for w in &advice.wings {
            let a = now.aircraft.iter().find(|a| a.id == w.id).unwrap();
            let d = (w.drag_ratio - a.cd_ratio.unwrap()).abs();
            assert!(
                d <= 1e-5,
                "{} at {:?}: ratio {} against {d:e} off",
                w.id,
                advice.header.stamp,
                w.drag_ratio
            );
            worst.ratio = worst.ratio.max(d);
            worst.ratios += 1;
            let Some(t) = cold.trailers.iter().find(|t| t.id == w.id) else {
                continue;
            };
            if w.status != WingAdvice::STATUS_OK || t.status != AdviceStatus::Converged {
                continue;
            }
            let off = (w.recommended_dy - t.recommended[0]).hypot(w.recommended_dz - t.recommended[1]) / span;
            let pd = (w.predicted_drag_ratio - t.cd_ratio_recommended).abs();
            assert!(
                off <= 1e-4,
                "{}: recommendation {off:e} spans from a cold optimisation's",
                w.id
            );
            assert!(
                pd <= 1e-5,
                "{}: predicted ratio {pd:e} from a cold optimisation's",
                w.id
            );
            worst.offset = worst.offset.max(off);
            worst.predicted = worst.predicted.max(pd);
            worst.offsets += 1;
        }
    }
    // Every wing's ratio and every trailer's recommendation were compared
    // (the golden parameters give the optimiser 40 iterations a cycle: it
    // settles in each).
    assert_eq!((worst.ratios, worst.offsets), (120, 80));
    eprintln!(
        "worst: ratio {:.1e}, offset {:.1e} span, predicted ratio {:.1e} ({} ratios, {} recommendations)",
        worst.ratio, worst.offset, worst.predicted, worst.ratios, worst.offsets
    );
}
