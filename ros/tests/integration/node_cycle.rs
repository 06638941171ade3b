//! The node's cycle against the library called directly on the same
//! geometry: frames (ENU, NED, leader-relative), heading from yaw and from
//! velocity, heights, and what is flagged; and its schedule: the ratios
//! every cycle whatever the optimiser does, its result reported with its
//! age, and the inline budget that spreads an optimisation over cycles.

use formation_drag::advice::advise;
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::TrimRotation;
use formation_drag_ros::node::config::{AltitudeSource, NodeConfig, PoseReference, PoseSource};
use formation_drag_ros::node::cycle::{CycleState, Optimizer, Recommendation, run};
use formation_drag_ros::node::inputs::Inputs;
use formation_drag_ros::node::msgs::{
    Header, Odometry, Point, Pose, PoseStamped, PoseWithCovariance, Quaternion, Range, Time, WingAdvice,
};

const NOW: Time = Time { sec: 100, nanosec: 0 };

/// The optimiser run inline to convergence within one cycle, so that a
/// cycle's recommendation is the library's advice.
const CONVERGED: Optimizer = Optimizer::Inline { iterations: usize::MAX };

/// A small, quick formation: three AR 10 wings of 12 strips.
fn config() -> NodeConfig {
    let mut c = NodeConfig {
        aircraft_ids: ["lead", "left1", "right1"].map(String::from).to_vec(),
        ..NodeConfig::default()
    };
    c.model.panels = 12;
    c
}

/// The offsets (aft, starboard, up) of the trailers, m.
const OFFSETS: [[f64; 3]; 2] = [[11.0, -8.5, -0.4], [11.5, 8.0, 0.3]];
const HEIGHT: f64 = 6.0;

fn stamped(frame: &str, p: [f64; 3], q: Quaternion, stamp: Time) -> PoseStamped {
    PoseStamped::new(frame, stamp, p, q)
}

fn range(h: f64, stamp: Time) -> Range {
    Range {
        header: Header {
            stamp,
            frame_id: "lead/altimeter".into(),
        },
        max_range: 100.0,
        range: h as f32,
        ..Range::default()
    }
}

/// World ENU poses of the V, the leader at (100, 200, 50) heading `yaw`
/// (from east, counter-clockwise).
fn enu_inputs(c: &NodeConfig, yaw: f64) -> Inputs {
    enu_at(c, yaw, &OFFSETS, HEIGHT)
}

/// The same with the trailers at `offsets` and the leader's range `height`.
fn enu_at(c: &NodeConfig, yaw: f64, offsets: &[[f64; 3]], height: f64) -> Inputs {
    let mut inputs = Inputs::new(c);
    let lead = [100.0, 200.0, 50.0];
    let (d, s) = ([yaw.cos(), yaw.sin()], [yaw.sin(), -yaw.cos()]);
    let q = Quaternion::from_yaw(yaw);
    inputs.tracks[0].on_pose(&stamped("world", lead, q, NOW), NOW, c);
    for (k, o) in offsets.iter().enumerate() {
        let p = [
            lead[0] - o[0] * d[0] + o[1] * s[0],
            lead[1] - o[0] * d[1] + o[1] * s[1],
            lead[2] + o[2],
        ];
        inputs.tracks[k + 1].on_pose(&stamped("world", p, q, NOW), NOW, c);
    }
    inputs.tracks[0].on_range(&range(height, NOW), NOW, c);
    inputs
}

/// One cycle on the ENU poses of the V heading `yaw`, the optimiser run to
/// convergence.
fn converged(c: &NodeConfig, yaw: f64) -> formation_drag_ros::node::cycle::CycleOutput {
    run(
        c,
        &c.advice_settings().unwrap(),
        &enu_inputs(c, yaw),
        NOW,
        None,
        CONVERGED,
    )
}

/// The library on the hand-built scene: the truth the cycle must equal.
fn direct(c: &NodeConfig, ground: Option<f64>) -> formation_drag::advice::Advice {
    let mut surfaces = vec![c.surface("lead", [0.0; 3])];
    for (k, id) in ["left1", "right1"].iter().enumerate() {
        surfaces.push(c.surface(id, OFFSETS[k]));
    }
    let scene = Scene {
        ground_height: ground,
        surfaces,
        ..scene(c)
    };
    advise(&scene, &c.advice_settings().unwrap()).unwrap()
}

fn assert_matches(out: &formation_drag_ros::node::cycle::CycleOutput, truth: &formation_drag::advice::Advice) {
    let w = &out.advice.wings;
    assert_eq!(w[0].status, WingAdvice::STATUS_LEADER, "{}", w[0].message);
    assert!((w[0].drag_ratio - truth.now.aircraft[0].cd_ratio.unwrap()).abs() < 1e-12);
    for (k, t) in truth.trailers.iter().enumerate() {
        let got = &w[k + 1];
        assert_eq!(got.id, t.id);
        for (a, b) in [got.dx, got.dy, got.dz].iter().zip(OFFSETS[k]) {
            assert!((a - b).abs() < 1e-9, "{}: offset {a} vs {b}", got.id);
        }
        // The offsets round-trip through the frames to ~1e-14 m, so the
        // numbers agree to the optimiser's tolerance, not bit for bit.
        assert!(
            (got.drag_ratio - t.cd_ratio).abs() < 1e-9,
            "{} {} {}",
            got.id,
            got.drag_ratio,
            t.cd_ratio
        );
        assert!((got.recommended_dy - t.recommended[0]).abs() < 1e-4);
        assert!((got.recommended_dz - t.recommended[1]).abs() < 1e-4);
        assert!((got.predicted_drag_ratio - t.cd_ratio_recommended).abs() < 1e-7);
        assert!((got.correction_dy - (got.recommended_dy - got.dy)).abs() < 1e-12);
        assert!((got.height - (HEIGHT + OFFSETS[k][2])).abs() < 1e-9);
    }
    assert!((out.advice.formation_drag_ratio - truth.total_cd_ratio).abs() < 1e-9);
}

#[test]
fn enu_world_poses_give_the_library_numbers_at_any_heading() {
    let c = config();
    let truth = direct(&c, Some(HEIGHT));
    for yaw in [0.0, 1.1, -2.5] {
        let out = run(
            &c,
            &c.advice_settings().unwrap(),
            &enu_inputs(&c, yaw),
            NOW,
            None,
            CONVERGED,
        );
        assert_matches(&out, &truth);
        assert_eq!(out.advice.header.stamp, NOW);
        assert_eq!(out.advice.header.frame_id, "lead/flight_path");
        assert_eq!(out.drag_ratios[1].data, out.advice.wings[1].drag_ratio);
        assert_eq!(out.offsets[2].vector.z, out.advice.wings[2].recommended_dz);
    }
}

#[test]
fn ned_world_poses_give_the_same_advice() {
    let c = config();
    let enu = enu_inputs(&c, 0.7);
    // The same poses written in NED: (x, y, z)ₙₑ𝒹 = (y, x, −z)ₑₙᵤ, yaw from north
    // clockwise = π/2 − yaw.
    let mut ned = Inputs::new(&c);
    for (i, t) in enu.tracks.iter().enumerate() {
        let p = t.pose.unwrap().position;
        let q = Quaternion::from_yaw(std::f64::consts::FRAC_PI_2 - 0.7);
        ned.tracks[i].on_pose(&stamped("world_ned", [p[1], p[0], -p[2]], q, NOW), NOW, &c);
    }
    ned.tracks[0].on_range(&range(HEIGHT, NOW), NOW, &c);
    let s = c.advice_settings().unwrap();
    assert_matches(&run(&c, &s, &ned, NOW, None, CONVERGED), &direct(&c, Some(HEIGHT)));
}

#[test]
fn leader_relative_poses_need_no_leader_pose() {
    let mut c = config();
    c.pose_reference = PoseReference::Leader;
    let mut inputs = Inputs::new(&c);
    for (k, o) in OFFSETS.iter().enumerate() {
        // FLU: forward = −aft, left = −starboard.
        let flu = [-o[0], -o[1], o[2]];
        inputs.tracks[k + 1].on_pose(&stamped("lead/base_link", flu, Quaternion::default(), NOW), NOW, &c);
    }
    inputs.tracks[0].on_range(&range(HEIGHT, NOW), NOW, &c);
    let s = c.advice_settings().unwrap();
    assert_matches(&run(&c, &s, &inputs, NOW, None, CONVERGED), &direct(&c, Some(HEIGHT)));
}

#[test]
fn odometry_heading_follows_the_velocity() {
    let mut c = config();
    c.pose_source = PoseSource::Odom;
    c.altitude_source = AltitudeSource::PoseZ;
    c.ground_elevation = 50.0 - HEIGHT;
    let enu = enu_inputs(&c, 0.4);
    let mut inputs = Inputs::new(&c);
    for (i, t) in enu.tracks.iter().enumerate() {
        let p = t.pose.unwrap().position;
        // Crabbing: the nose 0.3 rad off the track; the body-frame velocity
        // points along the track at 50 m/s.
        let q = Quaternion::from_yaw(0.4 + 0.3);
        let v = [50.0 * (-0.3f64).cos(), 50.0 * (-0.3f64).sin(), 0.0];
        let mut o = Odometry {
            header: Header {
                stamp: NOW,
                frame_id: "world".into(),
            },
            child_frame_id: "base_link".into(),
            pose: PoseWithCovariance {
                pose: Pose {
                    position: Point {
                        x: p[0],
                        y: p[1],
                        z: p[2],
                    },
                    orientation: q,
                },
                ..Default::default()
            },
            ..Default::default()
        };
        o.twist.twist.linear = Point {
            x: v[0],
            y: v[1],
            z: v[2],
        };
        inputs.tracks[i].on_odometry(&o, NOW, &c);
    }
    let s = c.advice_settings().unwrap();
    let out = run(&c, &s, &inputs, NOW, None, CONVERGED);
    for (k, o) in OFFSETS.iter().enumerate() {
        let w = &out.advice.wings[k + 1];
        assert!((w.dx - o[0]).abs() < 1e-9 && (w.dy - o[1]).abs() < 1e-9, "{w:?}");
    }
    assert!((out.advice.wings[0].height - HEIGHT).abs() < 1e-9);
}

/// `NOW` less `ms` milliseconds.
fn before(ms: u32) -> Time {
    Time {
        sec: NOW.sec - 1,
        nanosec: (1000 - ms) * 1_000_000,
    }
}

/// The V flying east at 50 m/s, each aircraft's two poses published at its
/// own instants (50 ms apart, the trailers' 30 and 20 ms after the
/// leader's): aligned to the newest stamp, the offsets are the V's to 1e-9 m
/// and the advice the library's; not aligned, each trailer's Δx is off by
/// the 50 m/s times its lead over the leader's stamp.
#[test]
fn poses_of_different_instants_are_aligned_along_the_track() {
    let mut c = config();
    let speed = 50.0;
    let lags = [0, 30, 20];
    let mut inputs = Inputs::new(&c);
    let lead = [100.0, 200.0, 50.0];
    for (i, lag) in lags.iter().enumerate() {
        let o = if i == 0 { [0.0; 3] } else { OFFSETS[i - 1] };
        for ms in [100 - lag, 50 - lag] {
            // East at `speed`, so the position at `NOW − ms` is `ms` behind.
            let x = lead[0] - o[0] - speed * f64::from(ms) * 1e-3;
            let p = [x, lead[1] - o[1], lead[2] + o[2]];
            let stamp = before(ms);
            inputs.tracks[i].on_pose(&stamped("world", p, Quaternion::from_yaw(0.0), stamp), stamp, &c);
        }
    }
    inputs.tracks[0].on_range(&range(HEIGHT, NOW), NOW, &c);
    let s = c.advice_settings().unwrap();
    let out = run(&c, &s, &inputs, NOW, None, CONVERGED);
    assert_matches(&out, &direct(&c, Some(HEIGHT)));
    // The speed that aligned them is in each aircraft's diagnostics.
    for status in &out.diagnostics.status[1..] {
        let speed = status.values.iter().find(|kv| kv.key == "track_speed_mps");
        assert_eq!(speed.map(|kv| kv.value.as_str()), Some("50.000"), "{}", status.name);
    }
    c.time_align = false;
    let out = run(&c, &s, &inputs, NOW, None, CONVERGED);
    for (k, o) in OFFSETS.iter().enumerate() {
        let w = &out.advice.wings[k + 1];
        let expect = o[0] - speed * f64::from(lags[k + 1]) * 1e-3;
        assert!((w.dx - expect).abs() < 1e-9, "{}: dx {} vs {expect}", w.id, w.dx);
    }
}

/// Leader-relative poses drifting aft at 2 m/s (each trailer's two poses
/// 50 ms apart, right1's 30 ms after left1's): aligned, both are taken at
/// right1's newest instant, where left1's Δx has grown by 2 m/s × 30 ms.
#[test]
fn relative_poses_are_aligned_by_their_own_drift() {
    let mut c = config();
    c.pose_reference = PoseReference::Leader;
    let drift = 2.0;
    let mut inputs = Inputs::new(&c);
    for (k, o) in OFFSETS.iter().enumerate() {
        let lag = if k == 0 { 30 } else { 0 };
        for ms in [50 + lag, lag] {
            // FLU: forward = −aft; aft grows at `drift` up to `NOW`.
            let aft = o[0] - drift * f64::from(ms) * 1e-3;
            let stamp = before(ms);
            let flu = [-aft, -o[1], o[2]];
            inputs.tracks[k + 1].on_pose(&stamped("lead/base_link", flu, Quaternion::default(), stamp), stamp, &c);
        }
    }
    inputs.tracks[0].on_range(&range(HEIGHT, NOW), NOW, &c);
    let out = run(&c, &c.advice_settings().unwrap(), &inputs, NOW, None, CONVERGED);
    for (k, o) in OFFSETS.iter().enumerate() {
        let w = &out.advice.wings[k + 1];
        assert!((w.dx - o[0]).abs() < 1e-9, "{}: dx {} vs {}", w.id, w.dx, o[0]);
    }
}

#[test]
fn stale_and_invalid_inputs_are_left_out_and_flagged() {
    let c = config();
    let s = c.advice_settings().unwrap();
    let mut inputs = enu_inputs(&c, 0.0);
    // right1's pose is 0.6 s old at the cycle, over the 0.5 s timeout.
    let later = Time {
        sec: 100,
        nanosec: 600_000_000,
    };
    let refreshed = enu_inputs(&c, 0.0);
    inputs.tracks[0].pose = refreshed.tracks[0].pose.map(|mut p| {
        p.stamp = later;
        p
    });
    inputs.tracks[0].on_range(&range(HEIGHT, later), later, &c);
    inputs.tracks[1].on_pose(
        &stamped("world", [f64::NAN, 0.0, 0.0], Quaternion::default(), later),
        later,
        &c,
    );
    let out = run(&c, &s, &inputs, later, None, CONVERGED);
    let w = &out.advice.wings;
    assert_eq!(w[1].status, WingAdvice::STATUS_INVALID_INPUT);
    assert!(w[1].message.contains("position is not finite"), "{}", w[1].message);
    assert_eq!(w[2].status, WingAdvice::STATUS_STALE);
    assert!(w[2].drag_ratio.is_nan() && w[1].drag_ratio.is_nan());
    // The leader alone in ground effect: below 1, and what the library
    // gives for the wing alone at that height.
    // (The advice's model has a core of 0.25 chord on the ground images,
    // and its solo flight is trimmed by turning the normals.)
    let alone = formation_drag::solve::solve(&Scene {
        surfaces: vec![c.surface("lead", [0.0; 3])],
        ground_height: Some(HEIGHT),
        core_radius: 0.25,
        trim_rotation: TrimRotation::Normals,
        ..scene(&c)
    })
    .unwrap();
    assert!((w[0].drag_ratio - alone.aircraft[0].cd_ratio.unwrap()).abs() < 1e-12);
    assert!(w[0].drag_ratio < 1.0);
    let d = &out.diagnostics.status;
    assert_eq!(d[0].level, 1, "the cycle warns: {d:?}");
    assert!(d[2].values.iter().any(|kv| kv.key == "last_refusal"));
}

/// The configuration's scene with no surfaces yet (its leader `lead`).
fn scene(c: &NodeConfig) -> Scene {
    c.scene(&[], None)
}

#[test]
fn no_leader_no_model() {
    let c = config();
    let s = c.advice_settings().unwrap();
    let mut inputs = enu_inputs(&c, 0.0);
    inputs.tracks[0].pose = None;
    let out = run(&c, &s, &inputs, NOW, None, CONVERGED);
    assert_eq!(out.advice.wings[0].status, WingAdvice::STATUS_NO_DATA);
    // Nothing failed: the trailers wait for their leader (they once said
    // `model_failed`).
    assert!(out.advice.wings[1..].iter().all(
        |w| w.status == WingAdvice::STATUS_WAITING && w.message == "waiting for the leader lead: no pose received"
    ));
    assert!(out.advice.formation_drag_ratio.is_nan());
    assert_eq!(out.diagnostics.status[0].level, 2);
}

/// With the optimiser beside the cycle and no result from it yet, the
/// cycle still gives every ratio (the library's, where the aircraft are),
/// says the recommendation is not there yet, and hands on the formation,
/// placed as it published it, for the optimiser.
#[test]
fn ratios_do_not_wait_for_the_optimiser() {
    let c = config();
    let s = c.advice_settings().unwrap();
    let truth = direct(&c, Some(HEIGHT));
    let out = run(&c, &s, &enu_inputs(&c, 0.3), NOW, None, Optimizer::Beside(None));
    let w = &out.advice.wings;
    assert!((w[0].drag_ratio - truth.now.aircraft[0].cd_ratio.unwrap()).abs() < 1e-9);
    for (k, t) in truth.trailers.iter().enumerate() {
        assert!((w[k + 1].drag_ratio - t.cd_ratio).abs() < 1e-9, "{:?}", w[k + 1]);
        assert_eq!(w[k + 1].status, WingAdvice::STATUS_WAITING);
        assert!(
            w[k + 1]
                .message
                .contains("waiting for the optimiser's first recommendation"),
            "{}",
            w[k + 1].message
        );
        assert!(w[k + 1].recommended_dy.is_nan());
    }
    assert!((out.advice.formation_drag_ratio - truth.total_cd_ratio).abs() < 1e-9);
    assert!(out.advice.recommendation_age.is_nan());
    assert_eq!(out.advice.recommendation_stamp, Time::default());
    let job = out.job.expect("the formation for the optimiser");
    assert_eq!(job.stamp, NOW);
    assert_eq!(job.scene.surfaces.len(), 3);
    // Placed as the cycle published it, for the optimiser to start from.
    let placed = job.placed.expect("the cycle's placement of the formation");
    for (wing, a) in w.iter().zip(&placed.solution().aircraft) {
        assert_eq!(Some(wing.drag_ratio), a.cd_ratio, "{}", wing.id);
    }
}

/// A result of the optimiser for poses half a second older is reported
/// with that age, its recommendation as it was, and the correction from
/// where each trailer is now.
#[test]
fn a_recommendation_of_earlier_poses_comes_with_its_age() {
    let c = config();
    let s = c.advice_settings().unwrap();
    let earlier = Recommendation {
        stamp: Time {
            sec: NOW.sec - 1,
            nanosec: 500_000_000,
        },
        advice: direct(&c, Some(HEIGHT)),
        sweet: Vec::new(),
        moved: Vec::new(),
    };
    let out = run(
        &c,
        &s,
        &enu_inputs(&c, 0.3),
        NOW,
        None,
        Optimizer::Beside(Some(&earlier)),
    );
    assert!((out.advice.recommendation_age - 0.5).abs() < 1e-12);
    assert_eq!(out.advice.recommendation_stamp, earlier.stamp);
    for (k, t) in earlier.advice.trailers.iter().enumerate() {
        let w = &out.advice.wings[k + 1];
        assert_eq!([w.recommended_dy, w.recommended_dz], t.recommended);
        assert!((w.correction_dy - (t.recommended[0] - OFFSETS[k][1])).abs() < 1e-9);
        assert!((w.correction_dz - (t.recommended[1] - OFFSETS[k][2])).abs() < 1e-9);
        assert_eq!(w.predicted_drag_ratio, t.cd_ratio_recommended);
    }
}

/// Inline, two SQP iterations a cycle from the previous cycle's state: the
/// first cycles say the optimiser has not converged, and within a few
/// cycles the recommendation is the library's converged advice, the same
/// bit for bit on a second run.
#[test]
fn an_inline_budget_spreads_the_optimisation_over_cycles() {
    let c = config();
    let s = c.advice_settings().unwrap();
    let truth = direct(&c, Some(HEIGHT));
    let inputs = enu_inputs(&c, 0.3);
    let budgeted = |n: usize, iterations: usize| {
        let mut state: Option<CycleState> = None;
        let mut outs = Vec::new();
        for _ in 0..n {
            let mut out = run(&c, &s, &inputs, NOW, state.as_ref(), Optimizer::Inline { iterations });
            state = Some(std::mem::take(&mut out.state));
            outs.push(out);
        }
        outs
    };
    let cycles = |n| budgeted(n, 2);
    let outs = cycles(12);
    // Stopped at the step's budget: settling, its message the step.
    assert_eq!(outs[0].advice.wings[1].status, WingAdvice::STATUS_SETTLING);
    assert_eq!(
        outs[0].advice.wings[1].message,
        "settling: the optimiser's first steps for this trailer"
    );
    // One iteration a cycle: the second cycle's message is how far its
    // step moved the recommendation, what separates the two cycles'
    // recommended offsets.
    let slow = budgeted(2, 1);
    let w = [&slow[0].advice.wings[1], &slow[1].advice.wings[1]];
    assert_eq!(w[1].status, WingAdvice::STATUS_SETTLING);
    let moved = (w[1].recommended_dy - w[0].recommended_dy).hypot(w[1].recommended_dz - w[0].recommended_dz);
    assert!(moved > 0.005, "{moved}");
    assert_eq!(
        w[1].message,
        format!("settling: the optimiser's last step moved the recommendation {moved:.2} m")
    );
    assert!(
        outs[0].advice.evaluations < truth.evaluations as u32,
        "{}",
        outs[0].advice.evaluations
    );
    let last = outs.last().unwrap();
    assert_matches(last, &truth);
    assert!(last.advice.wings[1..].iter().all(|w| w.status == WingAdvice::STATUS_OK));
    assert_eq!(last.advice.recommendation_age, 0.0);
    let again = cycles(12);
    // Bit for bit (by their Debug text: NaN fields compare unequal).
    let text = |o: &[formation_drag_ros::node::cycle::CycleOutput]| {
        format!("{:?}", o.iter().map(|o| &o.advice).collect::<Vec<_>>())
    };
    assert_eq!(text(&outs), text(&again));
}

/// One bad but finite aircraft never takes the others' advice down: a
/// trailer 1e6 m away (beyond any formation) and one 1e300 m away (beyond
/// what f64 resolves) are refused as inputs, one below the ground is
/// left out of the model, and a leader's height that puts it below the
/// ground leaves ground effect out; each says why, and the rest are
/// modelled and advised. (Each once marked every wing `model_failed`.)
#[test]
fn one_bad_aircraft_is_left_out_and_the_others_advised() {
    let c = config();
    let s = c.advice_settings().unwrap();
    let advised = |w: &WingAdvice| w.drag_ratio.is_finite() && w.recommended_dy.is_finite();
    for (y, why) in [(1e300, "f64 still resolves"), (1e6, "beyond 1000 spans")] {
        let inputs = enu_at(&c, 0.3, &[OFFSETS[0], [11.5, y, 0.3]], HEIGHT);
        let far = run(&c, &s, &inputs, NOW, None, CONVERGED);
        let w = &far.advice.wings;
        assert_eq!(w[2].status, WingAdvice::STATUS_INVALID_INPUT, "{}", w[2].message);
        assert!(w[2].message.contains(why), "{}", w[2].message);
        assert!(advised(&w[1]) && w[0].drag_ratio.is_finite(), "{w:?}");
    }

    let below = run(
        &c,
        &s,
        &enu_at(&c, 0.3, &[OFFSETS[0], [11.5, 8.0, -7.0]], HEIGHT),
        NOW,
        None,
        CONVERGED,
    );
    let w = &below.advice.wings;
    assert_eq!(w[2].status, WingAdvice::STATUS_MODEL_FAILED, "{}", w[2].message);
    assert!(
        w[2].message.contains("left out") && w[2].message.contains("below the ground"),
        "{}",
        w[2].message
    );
    assert!(advised(&w[1]) && w[0].drag_ratio.is_finite(), "{w:?}");

    let low = run(&c, &s, &enu_at(&c, 0.3, &OFFSETS, 1e-3), NOW, None, CONVERGED);
    let w = &low.advice.wings;
    assert_eq!(w[0].status, WingAdvice::STATUS_LEADER);
    assert!(w[0].message.contains("ground effect left out"), "{}", w[0].message);
    assert!(w[0].height.is_nan() && w[1..].iter().all(advised), "{w:?}");
    let alone = run(&c, &s, &enu_at(&c, 0.3, &OFFSETS, 1e6), NOW, None, CONVERGED);
    for (a, b) in w.iter().zip(&alone.advice.wings) {
        assert!(
            (a.drag_ratio - b.drag_ratio).abs() < 1e-9,
            "out of ground effect: {a:?} {b:?}"
        );
    }
}

/// A pose older than the last accepted is refused and never used: the
/// aircraft flies on with its newest pose, and its `/diagnostics` warn
/// with the refusal. A stamp before the epoch is refused and flagged.
#[test]
fn out_of_order_and_negative_stamps_are_refused_and_flagged() {
    let c = config();
    let s = c.advice_settings().unwrap();
    let mut inputs = enu_inputs(&c, 0.3);
    let older = Time {
        sec: NOW.sec - 1,
        nanosec: 0,
    };
    inputs.tracks[1].on_pose(
        &stamped("world", [0.0, 0.0, 50.0], Quaternion::from_yaw(0.3), older),
        NOW,
        &c,
    );
    let out = run(&c, &s, &inputs, NOW, None, CONVERGED);
    assert_matches(&out, &direct(&c, Some(HEIGHT)));
    let d = &out.diagnostics.status[2];
    assert_eq!(d.level, formation_drag_ros::node::msgs::DiagnosticStatus::WARN, "{d:?}");
    let refusal = d.values.iter().find(|kv| kv.key == "last_refusal").expect("a refusal");
    assert!(
        refusal.value.contains("older than the last accepted"),
        "{}",
        refusal.value
    );

    let mut inputs = enu_inputs(&c, 0.3);
    let before_epoch = Time { sec: -5, nanosec: 0 };
    inputs.tracks[2].on_pose(
        &stamped("world", [0.0, 0.0, 50.0], Quaternion::from_yaw(0.3), before_epoch),
        NOW,
        &c,
    );
    let out = run(&c, &s, &inputs, NOW, None, CONVERGED);
    let w = &out.advice.wings[2];
    assert_eq!(w.status, WingAdvice::STATUS_INVALID_INPUT, "{}", w.message);
    assert!(w.message.contains("before the epoch"), "{}", w.message);
    assert!(out.advice.wings[1].drag_ratio.is_finite());
}

/// The node flies the rolled-up wake (`model.wake: rollup`) as the library
/// does, its distance and core passed on, over the ground of the leader's
/// range.
#[test]
fn the_rolled_up_wake_gives_the_library_numbers() {
    let mut c = config();
    c.model.wake = formation_drag::geometry::Wake::Rollup;
    c.model.rollup_distance = Some(1.0);
    c.model.rollup_core = 0.04;
    let truth = direct(&c, Some(HEIGHT));
    let freestream = direct(&config(), Some(HEIGHT));
    let out = converged(&c, 0.7);
    assert_matches(&out, &truth);
    // And it is another model than the freestream sheet's.
    let (a, b) = (truth.trailers[0].cd_ratio, freestream.trailers[0].cd_ratio);
    assert!((a - b).abs() > 1e-4, "{a} vs {b}");
}

/// A trailer rolled 180° or banked 90° was modelled upright, with the
/// same ratio and status ok: it is left out, saying its bank and the
/// limit, and the other trailer is advised as before.
#[test]
fn a_trailer_whose_wing_cannot_carry_its_lift_is_left_out() {
    let c = config();
    let s = c.advice_settings().unwrap();
    let h = std::f64::consts::FRAC_PI_4;
    for q in [
        Quaternion {
            x: 1.0,
            y: 0.0,
            z: 0.0,
            w: 0.0,
        },
        Quaternion {
            x: h.sin(),
            y: 0.0,
            z: 0.0,
            w: h.cos(),
        },
    ] {
        let mut inputs = enu_at(&c, 0.0, &OFFSETS, HEIGHT);
        let at = inputs.tracks[2].pose.unwrap().position;
        inputs.tracks[2] = Default::default();
        inputs.tracks[2].on_pose(&stamped("world", at, q, NOW), NOW, &c);
        let out = run(&c, &s, &inputs, NOW, None, CONVERGED);
        let w = &out.advice.wings;
        assert_eq!(w[2].status, WingAdvice::STATUS_INVALID_INPUT, "{}", w[2].message);
        assert!(w[2].message.contains("beyond max_bank_deg 60"), "{}", w[2].message);
        assert!(w[2].drag_ratio.is_nan());
        assert!(w[1].drag_ratio.is_finite() && w[1].recommended_dy.is_finite(), "{w:?}");
    }
}

/// A kinked wing (30° of dihedral) under the paper's near field: the
/// solution's kink warning reaches `/diagnostics` with its size; under the
/// node's default, the lifting line's, with legs along the chord, there is
/// nothing to flag, and the cycle still equals the library.
#[test]
fn a_kinked_wing_is_flagged_in_diagnostics() {
    let mut c = config();
    c.wing.dihedral_deg = 30.0;
    c.model.wake = formation_drag::geometry::Wake::Chord;
    let out = converged(&c, 0.3);
    assert_matches(&out, &direct(&c, Some(HEIGHT)));
    let quiet = &out.diagnostics.status[0];
    assert!(!quiet.values.iter().any(|kv| kv.key == "model_warning"), "{quiet:?}");
    c.model.near_field = formation_drag::scene::NearField::AllVortices;
    let out = converged(&c, 0.3);
    let status = &out.diagnostics.status[0];
    let warnings: Vec<_> = status.values.iter().filter(|kv| kv.key == "model_warning").collect();
    assert_eq!(warnings.len(), 3, "one per wing: {status:?}");
    assert!(
        warnings
            .iter()
            .all(|kv| kv.value.contains("is kinked") && kv.value.contains(" % above"))
    );
    assert_eq!(status.level, 1, "a warning: {status:?}");
    assert!(status.message.contains("the model warns"), "{}", status.message);
}

/// `model.trim: lift_and_roll`: the trailers are held level by their
/// ailerons (their rolling moment nil), at a drag the library gives for the
/// same scene, which is more than the constant-lift trim's; and
/// `advice.max_roll` is refused with it.
#[test]
fn the_roll_trim_holds_the_trailers_level() {
    let mut c = config();
    let lift_only = converged(&c, 0.4);
    c.model.trim = Trim::LiftAndRoll;
    c.validate().unwrap();
    let truth = direct(&c, Some(HEIGHT));
    let out = converged(&c, 0.4);
    assert_matches(&out, &truth);
    for (w, u) in out.advice.wings.iter().zip(&lift_only.advice.wings).skip(1) {
        assert!(
            w.roll_moment.abs() < 1e-9 && u.roll_moment.abs() > 1e-4,
            "{} {}",
            w.roll_moment,
            u.roll_moment
        );
        assert!(w.drag_ratio > u.drag_ratio, "{} {}", w.drag_ratio, u.drag_ratio);
    }
    c.advice.max_roll = Some(0.01);
    let e = c.validate().unwrap_err().to_string();
    assert!(e.contains("advice.max_roll"), "{e}");
}

/// Two trailers 1 cm apart vertically with their spans through each other
/// are no formation the model resolves: the later is left out, naming the
/// other, and the rest are modelled and advised.
#[test]
fn a_trailer_through_another_is_left_out() {
    let c = config();
    let s = c.advice_settings().unwrap();
    let [a, _] = OFFSETS;
    let through = [a[0] + 0.2, a[1] + 3.0, a[2] + 0.01];
    let out = run(&c, &s, &enu_at(&c, 0.3, &[a, through], HEIGHT), NOW, None, CONVERGED);
    let w = &out.advice.wings;
    assert_eq!(w[2].status, WingAdvice::STATUS_MODEL_FAILED, "{}", w[2].message);
    assert!(
        w[2].message.contains("left out") && w[2].message.contains("overlaps `left1`"),
        "{}",
        w[2].message
    );
    assert!(w[1].drag_ratio.is_finite() && w[1].recommended_dy.is_finite(), "{w:?}");
}

/// A drag polar (`wing.cd0`, `wing.k_viscous`) gives every aircraft its
/// total-drag ratio, which is the polar's arithmetic on the published C_L
/// and induced ratio, and the library's; once a trailer's recommendation
/// settles it comes with its sweet spot, the library's ellipses at the
/// recommendation. Without a polar the total-drag fields are NaN.
#[test]
fn the_total_drag_and_the_sweet_spot_are_published() {
    use formation_drag::advice::{Check, sweet_spots};
    use formation_drag_ros::node::sweet_spot::KEEP;
    let plain = converged(&config(), 0.4);
    assert!(
        plain
            .advice
            .wings
            .iter()
            .all(|w| w.total_drag_ratio.is_nan() && w.predicted_fuel_saving.is_nan())
    );
    assert!(plain.advice.formation_total_drag_ratio.is_nan());
    let mut c = config();
    c.wing.cd0 = 0.02;
    c.wing.k_viscous = 0.01;
    c.validate().unwrap();
    let truth = direct(&c, Some(HEIGHT));
    let out = converged(&c, 0.4);
    assert_matches(&out, &truth);
    for (k, w) in out.advice.wings.iter().enumerate() {
        // cd0 + k C_L² + C_Di over the same with the solo C_Di = C_Di/r.
        let a = &truth.now.aircraft[k];
        let viscous = 0.02 + 0.01 * w.cl * w.cl;
        let solo = a.cdi / w.drag_ratio;
        let want = (viscous + a.cdi) / (viscous + solo);
        assert!(
            (w.total_drag_ratio - want).abs() < 1e-9,
            "{}: {} against {want}",
            w.id,
            w.total_drag_ratio
        );
        assert_eq!(w.predicted_fuel_saving, 1.0 - w.predicted_total_drag_ratio);
        if k > 0 {
            let t = &truth.trailers[k - 1];
            assert!((w.total_drag_ratio - t.total_drag_ratio.unwrap()).abs() < 1e-9);
            assert!((w.predicted_total_drag_ratio - t.total_drag_ratio_recommended.unwrap()).abs() < 1e-7);
            // A trailer saves total drag, less than induced drag.
            assert!(w.predicted_total_drag_ratio < 1.0 && w.predicted_total_drag_ratio > w.predicted_drag_ratio);
        }
    }
    assert!((out.advice.formation_total_drag_ratio - truth.total_drag_ratio.unwrap()).abs() < 1e-9);
    let mut surfaces = vec![c.surface("lead", [0.0; 3])];
    for (k, id) in ["left1", "right1"].iter().enumerate() {
        surfaces.push(c.surface(id, OFFSETS[k]));
    }
    let s = Scene {
        ground_height: Some(HEIGHT),
        surfaces,
        ..scene(&c)
    };
    let settings = c.advice_settings().unwrap();
    let spots = sweet_spots(&s, &settings, &truth, None, &KEEP, Check::Ellipse).unwrap();
    for (w, spot) in out.advice.wings[1..].iter().zip(&spots) {
        assert_eq!(w.status, WingAdvice::STATUS_OK);
        let long = spot.levels[0].axes[1];
        let angle = long[1].atan2(long[0]);
        // The axes' sign is arbitrary: the angle is modulo π.
        let turn = (w.sweet_spot_angle - angle).rem_euclid(std::f64::consts::PI);
        assert!(
            turn.min(std::f64::consts::PI - turn) < 1e-3,
            "{} {angle}",
            w.sweet_spot_angle
        );
        let [l90, l50] = [&spot.levels[0], &spot.levels[1]];
        for (got, want) in [
            (w.sweet_spot_90_long, l90.ellipse[1]),
            (w.sweet_spot_90_short, l90.ellipse[0]),
            (w.sweet_spot_50_long, l50.ellipse[1]),
            (w.sweet_spot_50_short, l50.ellipse[0]),
        ] {
            assert!((got / want - 1.0).abs() < 1e-3, "{}: {got} against {want}", w.id);
        }
        // Half the saving reaches √5 as far as 90 % of it (a quadratic bowl).
        assert!((w.sweet_spot_50_long / w.sweet_spot_90_long - 5f64.sqrt()).abs() < 1e-9);
        assert!(w.sweet_spot_90_short < w.sweet_spot_90_long);
    }
    assert!(out.markers.markers.iter().filter(|m| m.ns == "sweet_spot").count() == 4);
}
