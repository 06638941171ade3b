//! The messages of one cycle: [`messages`] maps the cycle's
//! [`CycleReport`] to `FormationAdvice` and its `WingAdvice`s, each
//! aircraft's drag ratio, recommended offset and setpoint, the flight-path
//! frame's transform, `/diagnostics` and the RViz markers.
//!
//! The wire's conventions live here and nowhere else: a wing's state as a
//! `WingAdvice::STATUS_*` code, and NaN for every number a wing does not
//! have (as WingAdvice.msg documents), so that the cycle itself reasons in
//! [`WingState`]s. Offsets are in the leader's flight-path frame, m (x aft,
//! y starboard, z up).

use formation_drag::advice::{AdviceStatus, Objective};

use super::config::NodeConfig;
use super::flight_path::{flight_path_frame, setpoint, world_frame};
use super::inputs::{Inputs, Track, age};
use super::msgs::{
    ColorRgba, DiagnosticArray, DiagnosticStatus, Float64, FormationAdvice, Header, KeyValue, Marker, MarkerArray,
    Point, Pose, PoseStamped, Quaternion, Time, TransformStamped, Vector3Stamped, WingAdvice,
};
use super::report::CycleReport;
use super::tf::flight_path_transform;
use super::wing::{Advised, Missing, Present, SpotShape, Wing, WingState};

/// The messages one cycle publishes (all of `super::cycle::CycleOutput`
/// but what the next cycle and the optimiser take from it).
pub(super) struct Messages {
    /// On `topics.advice`: the whole cycle, every aircraft, leader first.
    pub(super) advice: FormationAdvice,
    /// Per aircraft: `<id>/drag_ratio`.
    pub(super) drag_ratios: Vec<Float64>,
    /// Per aircraft: `<id>/recommended_offset`.
    pub(super) offsets: Vec<Vector3Stamped>,
    /// Per aircraft: `<id>/formation_setpoint`, once settled.
    pub(super) setpoints: Vec<Option<PoseStamped>>,
    /// `/tf`: the leader's flight-path frame in the world.
    pub(super) flight_path: Option<TransformStamped>,
    /// On `topics.diagnostics`.
    pub(super) diagnostics: DiagnosticArray,
    /// On `topics.markers`.
    pub(super) markers: MarkerArray,
}

/// The messages of the cycle `report`; `inputs` and `now` as the cycle had
/// them (the diagnostics' ages).
pub(super) fn messages(config: &NodeConfig, inputs: &Inputs, now: Time, report: &CycleReport) -> Messages {
    let frame = flight_path_frame(config);
    let header = Header {
        stamp: report.stamp,
        frame_id: frame.clone(),
    };
    let ids = &config.aircraft_ids;
    // The per-aircraft topics repeat their wing's fields.
    let wings: Vec<WingAdvice> = ids
        .iter()
        .zip(&report.wings)
        .map(|(id, w)| wing_advice(id, w))
        .collect();
    let setpoints = (report.wings.iter())
        .map(|w| (report.path.zip(w.settled_target())).map(|(p, target)| setpoint(&p, target, config)))
        .collect();
    let offsets = wings
        .iter()
        .map(|w| Vector3Stamped {
            header: header.clone(),
            vector: Point {
                x: w.dx,
                y: w.recommended_dy,
                z: w.recommended_dz,
            },
        })
        .collect();
    Messages {
        drag_ratios: wings.iter().map(|w| Float64 { data: w.drag_ratio }).collect(),
        offsets,
        setpoints,
        flight_path: report
            .path
            .map(|p| flight_path_transform(&p, world_frame(config), &frame)),
        diagnostics: diagnostics(config, inputs, report, &header, now),
        markers: markers(config, report, &header),
        advice: formation_advice(config, report, header, wings),
    }
}

/// The formation's advice message, its `wings` built.
fn formation_advice(
    config: &NodeConfig,
    report: &CycleReport,
    header: Header,
    wings: Vec<WingAdvice>,
) -> FormationAdvice {
    let totals = report.totals.as_ref();
    let predicted = totals.and_then(|t| t.recommended.as_ref());
    FormationAdvice {
        header,
        leader_id: config.leader.clone(),
        objective: match report.objective {
            Objective::Formation => FormationAdvice::OBJECTIVE_FORMATION,
            Objective::Own => FormationAdvice::OBJECTIVE_OWN,
        },
        wings,
        formation_drag_ratio: totals.and_then(|t| t.ratio).unwrap_or(f64::NAN),
        predicted_formation_drag_ratio: predicted.map_or(f64::NAN, |p| p.ratio),
        formation_total_drag_ratio: totals.and_then(|t| t.total_drag).unwrap_or(f64::NAN),
        predicted_formation_total_drag_ratio: predicted.and_then(|p| p.total_drag).unwrap_or(f64::NAN),
        evaluations: evaluations(report),
        cycle_time: 0.0,
        recommendation_stamp: report.recommendation.unwrap_or_default(),
        recommendation_age: recommendation_age(report),
        skipped_ticks: 0,
    }
}

/// The trimmed solves the optimiser used for the recommendation reported
/// beside the ratios (0: none, or no model this cycle).
fn evaluations(report: &CycleReport) -> u32 {
    let predicted = report.totals.as_ref().and_then(|t| t.recommended.as_ref());
    predicted.map_or(0, |p| p.evaluations as u32)
}

/// How old the recommendation is at the cycle's stamp, s (NaN: none yet).
fn recommendation_age(report: &CycleReport) -> f64 {
    report.recommendation.map_or(f64::NAN, |r| age(report.stamp, r))
}

/// Wing `id`'s message: its status and message, and its numbers (NaN
/// those it does not have).
fn wing_advice(id: &str, wing: &Wing) -> WingAdvice {
    let mut w = unknown(id);
    w.status = status(&wing.state);
    w.message = wing.message();
    w.input_age = wing.input_age.unwrap_or(f64::NAN);
    if let Some(now) = wing.present() {
        fill_present(&mut w, now);
    }
    match &wing.state {
        WingState::Leader { now: Some(_), .. } => fill_leader(&mut w),
        WingState::Trailer { now, advice: Some(a) } => fill_advised(&mut w, now, a),
        _ => {}
    }
    w
}

/// Wing `id` with no numbers: every one NaN.
fn unknown(id: &str) -> WingAdvice {
    let n = f64::NAN;
    WingAdvice {
        id: id.into(),
        status: 0,
        message: String::new(),
        drag_ratio: n,
        cl: n,
        alpha_deg: n,
        roll_moment: n,
        height: n,
        input_age: n,
        dx: n,
        dy: n,
        dz: n,
        recommended_dy: n,
        recommended_dz: n,
        correction_dy: n,
        correction_dz: n,
        predicted_drag_ratio: n,
        aileron_deg: n,
        total_drag_ratio: n,
        predicted_total_drag_ratio: n,
        predicted_fuel_saving: n,
        sweet_spot_angle: n,
        sweet_spot_90_long: n,
        sweet_spot_90_short: n,
        sweet_spot_50_long: n,
        sweet_spot_50_short: n,
    }
}

/// The status a wing in `state` is published with.
fn status(state: &WingState) -> u8 {
    match state {
        WingState::Excluded(why) => missing_status(why),
        WingState::Leader { .. } => WingAdvice::STATUS_LEADER,
        WingState::Trailer { advice: None, .. } => WingAdvice::STATUS_WAITING,
        WingState::Trailer { advice: Some(a), .. } => advice_status(a.status),
    }
}

/// The status of a wing whose numbers are missing for the reason `why`.
fn missing_status(why: &Missing) -> u8 {
    match why {
        Missing::NoData(_) => WingAdvice::STATUS_NO_DATA,
        Missing::Stale { .. } => WingAdvice::STATUS_STALE,
        Missing::InvalidInput(_) => WingAdvice::STATUS_INVALID_INPUT,
        Missing::ModelFailed(_) => WingAdvice::STATUS_MODEL_FAILED,
        Missing::Waiting { .. } => WingAdvice::STATUS_WAITING,
    }
}

/// The status of a trailer whose recommendation has the optimiser's status
/// `s`.
fn advice_status(s: AdviceStatus) -> u8 {
    match s {
        AdviceStatus::Converged => WingAdvice::STATUS_OK,
        AdviceStatus::AtBound => WingAdvice::STATUS_AT_BOUND,
        AdviceStatus::TrustRegion => WingAdvice::STATUS_TRUST_REGION,
        AdviceStatus::Infeasible => WingAdvice::STATUS_INFEASIBLE,
        // The node's optimiser runs a few iterations per step: stopping at
        // that budget is its anytime state, not a failure.
        AdviceStatus::NotConverged => WingAdvice::STATUS_SETTLING,
        AdviceStatus::Stalled | AdviceStatus::NumericalFailure => WingAdvice::STATUS_NOT_CONVERGED,
        // A status this node does not know yet (the enum is non-exhaustive):
        // its recommendation is no optimum it can vouch for.
        _ => WingAdvice::STATUS_NOT_CONVERGED,
    }
}

/// A modelled wing's figures where it is now.
fn fill_present(w: &mut WingAdvice, now: &Present) {
    w.drag_ratio = now.drag_ratio.unwrap_or(f64::NAN);
    w.cl = now.cl;
    w.alpha_deg = now.alpha_deg;
    w.roll_moment = now.roll_moment;
    w.aileron_deg = now.aileron_deg;
    w.total_drag_ratio = now.total_drag_ratio.unwrap_or(f64::NAN);
    w.height = now.height.unwrap_or(f64::NAN);
    [w.dx, w.dy, w.dz] = now.offset;
}

/// The modelled leader's advice: to fly where it is, as it does now.
fn fill_leader(w: &mut WingAdvice) {
    [w.recommended_dy, w.recommended_dz, w.correction_dy, w.correction_dz] = [0.0; 4];
    w.predicted_drag_ratio = w.drag_ratio;
    w.predicted_total_drag_ratio = w.total_drag_ratio;
    w.predicted_fuel_saving = 1.0 - w.total_drag_ratio;
}

/// A trailer's recommendation `a`, from where it is `now`, with its sweet
/// spot once it has settled.
fn fill_advised(w: &mut WingAdvice, now: &Present, a: &Advised) {
    [w.recommended_dy, w.recommended_dz] = a.recommended;
    [w.correction_dy, w.correction_dz] = [a.recommended[0] - now.offset[1], a.recommended[1] - now.offset[2]];
    w.predicted_drag_ratio = a.drag_ratio;
    w.predicted_total_drag_ratio = a.total_drag_ratio.unwrap_or(f64::NAN);
    w.predicted_fuel_saving = 1.0 - w.predicted_total_drag_ratio;
    if let Some(s) = &a.sweet {
        w.sweet_spot_angle = s.angle;
        if let Some(semi) = s.semi[0] {
            [w.sweet_spot_90_long, w.sweet_spot_90_short] = semi;
        }
        if let Some(semi) = s.semi[1] {
            [w.sweet_spot_50_long, w.sweet_spot_50_short] = semi;
        }
    }
}

fn kv(key: &str, value: impl std::fmt::Display) -> KeyValue {
    KeyValue {
        key: key.into(),
        value: value.to_string(),
    }
}

/// `/diagnostics`: the cycle, then one status per aircraft's inputs, named
/// by task ([`super::diagnostics::Updater`] prefixes the node's name), the
/// hardware the aircraft (the cycle's: the leader, whose formation it is).
fn diagnostics(
    config: &NodeConfig,
    inputs: &Inputs,
    report: &CycleReport,
    header: &Header,
    now: Time,
) -> DiagnosticArray {
    let mut status = vec![cycle_status(config, report, header)];
    let aircraft = config.aircraft_ids.iter().zip(&inputs.tracks).zip(&report.wings);
    status.extend(aircraft.map(|((id, t), w)| inputs_status(id, t, w, now)));
    DiagnosticArray {
        header: header.clone(),
        status,
    }
}

/// The cycle's own status: how many aircraft it modelled, what the model
/// warns of, and its figures.
fn cycle_status(config: &NodeConfig, report: &CycleReport, header: &Header) -> DiagnosticStatus {
    let wings = &report.wings;
    let modelled = (wings.iter())
        .filter(|w| w.present().and_then(|p| p.drag_ratio).is_some_and(f64::is_finite))
        .count();
    let failed = (wings.iter()).any(|w| matches!(w.state, WingState::Excluded(Missing::ModelFailed(_))));
    let level = if report.totals.is_none() || failed {
        DiagnosticStatus::ERROR
    } else if modelled < wings.len() || !report.warnings.is_empty() {
        DiagnosticStatus::WARN
    } else {
        DiagnosticStatus::OK
    };
    let ratio = report.totals.as_ref().and_then(|t| t.ratio).unwrap_or(f64::NAN);
    let mut values = vec![
        kv("cycle_time_s", "0"),
        kv("aircraft_modelled", modelled),
        kv("skipped_ticks", 0),
        kv("evaluations", evaluations(report)),
        kv("formation_drag_ratio", ratio),
        kv("recommendation_age_s", recommendation_age(report)),
        kv("newest_input_stamp_s", header.stamp.to_nanos() as f64 * 1e-9),
    ];
    values.extend(report.warnings.iter().map(|w| kv("model_warning", w)));
    DiagnosticStatus {
        level,
        name: "cycle".into(),
        message: match level {
            DiagnosticStatus::OK => "every aircraft modelled".into(),
            DiagnosticStatus::WARN if modelled < wings.len() => {
                format!("{modelled} of {} aircraft modelled", wings.len())
            }
            DiagnosticStatus::WARN => format!(
                "every aircraft modelled; the model warns: {}",
                report.warnings.join("; ")
            ),
            _ => "no advice this cycle".into(),
        },
        hardware_id: config.leader.clone(),
        values,
    }
}

/// Aircraft `id`'s inputs (`t`) and what the cycle made of its wing `w`.
fn inputs_status(id: &str, t: &Track, w: &Wing, now: Time) -> DiagnosticStatus {
    // A height from a −inf range, clamped to the sensor's minimum.
    let clamped = t
        .height
        .filter(|h| h.clamped && t.height_rejected.is_none())
        .and_then(|h| h.height);
    let message = w.message();
    let ages = |s: Option<Time>| s.map_or("none".to_string(), |s| format!("{:.3}", age(now, s)));
    // The speed from the last two poses: what aligns them unless an
    // odometry twist does (see `aligned` in the cycle).
    let speed = t.pose.and_then(|p| p.track_velocity).map_or("none".to_string(), |v| {
        format!("{:.3}", v.iter().map(|c| c * c).sum::<f64>().sqrt())
    });
    let mut values = vec![
        kv("pose_age_s", ages(t.pose.map(|p| p.stamp))),
        kv("altitude_age_s", ages(t.height.map(|h| h.stamp))),
        kv("track_speed_mps", speed),
        kv("inputs_refused", t.rejections),
    ];
    if let Some(r) = t.pose_rejected.as_ref().or(t.height_rejected.as_ref()) {
        values.push(kv("last_refusal", &r.why));
    }
    let clamp_note = clamped.map(|h| {
        values.push(kv("altitude_clamped_m", h));
        format!("the altitude reads -inf (closer than its sensor measures): height clamped to min_range {h} m")
    });
    DiagnosticStatus {
        level: inputs_level(w, t, clamped.is_some(), &message),
        name: format!("{id} inputs"),
        message: match (message.is_empty(), clamp_note) {
            (true, None) => "ok".into(),
            (true, Some(note)) => note,
            (false, None) => message,
            (false, Some(note)) => format!("{message}; {note}"),
        },
        hardware_id: id.into(),
        values,
    }
}

/// The level of an aircraft's inputs status: its wing `w` (whose message
/// is `message`), its track `t`, and whether its height was clamped.
fn inputs_level(w: &Wing, t: &Track, clamped: bool, message: &str) -> u8 {
    match &w.state {
        WingState::Excluded(Missing::Stale { .. } | Missing::NoData(_)) => DiagnosticStatus::STALE,
        WingState::Excluded(Missing::InvalidInput(_) | Missing::ModelFailed(_)) => DiagnosticStatus::ERROR,
        // A refused sample the aircraft goes on without (an out-of-order
        // pose, a refused height) is a warning.
        _ if t.pose_rejected.is_some() || t.height_rejected.is_some() || clamped => DiagnosticStatus::WARN,
        // The optimiser's normal states, whose message says how it is
        // getting on.
        WingState::Excluded(Missing::Waiting { .. }) | WingState::Trailer { advice: None, .. } => DiagnosticStatus::OK,
        WingState::Trailer { advice: Some(a), .. } if a.settling() => DiagnosticStatus::OK,
        _ if !message.is_empty() => DiagnosticStatus::WARN,
        _ => DiagnosticStatus::OK,
    }
}

/// RViz markers in the flight-path frame: each modelled wing now (solid)
/// and where it is advised to fly (translucent), with its drag ratio as
/// text, and around the recommendation its sweet spot's 50 % and 90 %
/// ellipses.
fn markers(config: &NodeConfig, report: &CycleReport, header: &Header) -> MarkerArray {
    let mut out = vec![Marker {
        header: header.clone(),
        action: Marker::DELETEALL,
        ..Marker::default()
    }];
    for (k, (id, wing)) in config.aircraft_ids.iter().zip(&report.wings).enumerate() {
        let Some(now) = wing.present() else {
            continue;
        };
        let k = k as i32;
        out.push(wing_marker(config, header, id, 3 * k, now.offset, 1.0));
        if let WingState::Trailer { advice: Some(a), .. } = &wing.state {
            let advised = [now.offset[0], a.recommended[0], a.recommended[1]];
            if a.recommended[0].is_finite() {
                out.push(wing_marker(config, header, id, 3 * k + 1, advised, 0.35));
            }
            if let Some(s) = &a.sweet {
                out.extend(sweet_spot_markers(s, advised, 2 * k, header));
            }
        }
        out.push(label(header, id, 3 * k + 2, now));
    }
    MarkerArray { markers: out }
}

/// Wing `id` as a flat box of its root chord and span at `at`, `alpha`
/// opaque (marker `marker` of the `wings` namespace). The flight-path
/// frame's x is aft and y starboard; RViz draws it as a right-handed frame,
/// so the wings appear as they fly.
fn wing_marker(config: &NodeConfig, header: &Header, id: &str, marker: i32, at: [f64; 3], alpha: f32) -> Marker {
    let g = config.wing_of(id);
    Marker {
        header: header.clone(),
        ns: "wings".into(),
        id: marker,
        r#type: Marker::CUBE,
        action: Marker::ADD,
        pose: Pose {
            position: point(at),
            orientation: Quaternion::default(),
        },
        scale: Point {
            x: g.root_chord,
            y: g.span,
            z: 0.05 * g.root_chord,
        },
        color: ColorRgba {
            r: 0.2,
            g: 0.5,
            b: 1.0,
            a: alpha,
        },
        ..Marker::default()
    }
}

/// Wing `id`'s drag ratio now as text a metre above it (marker `marker` of
/// the `labels` namespace).
fn label(header: &Header, id: &str, marker: i32, now: &Present) -> Marker {
    Marker {
        header: header.clone(),
        ns: "labels".into(),
        id: marker,
        r#type: Marker::TEXT_VIEW_FACING,
        action: Marker::ADD,
        pose: Pose {
            position: Point {
                x: now.offset[0],
                y: now.offset[1],
                z: now.offset[2] + 1.0,
            },
            orientation: Quaternion::default(),
        },
        scale: Point { x: 0.0, y: 0.0, z: 0.8 },
        color: ColorRgba {
            r: 1.0,
            g: 1.0,
            b: 1.0,
            a: 1.0,
        },
        text: format!("{id} {:.3}", now.drag_ratio.unwrap_or(f64::NAN)),
        ..Marker::default()
    }
}

/// A trailer's sweet-spot ellipses `s` (ids `id` and `id + 1` of the
/// `sweet_spot` namespace), flat discs across the flight path around its
/// recommendation `at`: those the quadratic model has.
fn sweet_spot_markers(s: &SpotShape, at: [f64; 3], id: i32, header: &Header) -> Vec<Marker> {
    // A cylinder's axis is its z: turned a quarter about y onto the flight
    // path (x), then by the long axis's angle about x, so that its y is
    // the long axis.
    let (sin, cos) = (0.5 * s.angle).sin_cos();
    let r = std::f64::consts::FRAC_1_SQRT_2;
    let orientation = Quaternion {
        x: r * sin,
        y: r * cos,
        z: r * sin,
        w: r * cos,
    };
    let levels = [(s.semi[1], 0.2, 0), (s.semi[0], 0.45, 1)];
    let drawn = (levels.into_iter())
        .filter_map(|(semi, alpha, k)| Some((semi?, alpha, k)))
        .filter(|([long, short], ..)| long.is_finite() && short.is_finite());
    drawn
        .map(|([long, short], alpha, k)| Marker {
            header: header.clone(),
            ns: "sweet_spot".into(),
            id: id + k,
            r#type: Marker::CYLINDER,
            action: Marker::ADD,
            pose: Pose {
                position: point(at),
                orientation,
            },
            scale: Point {
                x: 2.0 * short,
                y: 2.0 * long,
                z: 0.02 * long,
            },
            color: ColorRgba {
                r: 0.1,
                g: 0.8,
                b: 0.3,
                a: alpha,
            },
            ..Marker::default()
        })
        .collect()
}

/// A point of the flight-path frame as a message, m.
fn point([x, y, z]: [f64; 3]) -> Point {
    Point { x, y, z }
}
