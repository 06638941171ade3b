//! The node's parameters: the shipped file documents every parameter at its
//! default, files and `-p` are read as rcl reads them, and bad values are
//! refused naming the parameter.

use formation_drag_ros::node::config::{self as node_config, Range};
use formation_drag_ros::node::config::{NodeConfig, PoseSource};
use formation_drag_ros::node::params::{ParamError, Parameters, descriptor, node_matches};
use formation_drag_ros::node::{replay, topics};
use ros2_client::ParameterValue as P;
use ros2_client::parameters::NumericRange;

const FQN: &str = "/formation_drag_node";

fn shipped() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../config/formation_drag.yaml")).unwrap()
}

#[test]
fn the_shipped_file_lists_every_parameter_at_its_default() {
    let text = shipped();
    let defaults = Parameters::default();
    let mut loaded = Parameters::default();
    // Its keys are under `/**`, where an unknown one is only ignored: none is.
    let ignored = loaded.load_file("formation_drag.yaml", &text, FQN).unwrap();
    assert_eq!(ignored, Vec::<String>::new());
    assert_eq!(loaded, defaults);
    let c = loaded.config().unwrap();
    let d = NodeConfig::default();
    assert_eq!(
        NodeConfig {
            aircraft: d.aircraft.clone(),
            ..c.clone()
        },
        d
    );
    assert!(d.aircraft_ids.iter().all(|id| *c.wing_of(id) == d.wing));
    // Every parameter but the spelled-out aircraft appears in the file.
    for (name, _) in defaults.iter().filter(|(n, _)| !n.starts_with("aircraft.")) {
        let leaf = name.rsplit('.').next().unwrap();
        assert!(
            text.contains(&format!("{leaf}:")),
            "`{name}` is not documented in the file"
        );
    }
}

#[test]
fn node_keys_match_as_rcl_matches_them() {
    for (pattern, fqn, yes) in [
        ("/**", "/a/b/node", true),
        ("node", "/a/node", true),
        ("/a/node", "/a/node", true),
        ("/a/node", "/b/node", false),
        ("/*/node", "/a/node", true),
        ("/*/node", "/node", false),
        ("/**/node", "/node", true),
        ("/**/node", "/x/y/node", true),
        ("other", "/node", false),
    ] {
        assert_eq!(node_matches(pattern, fqn), yes, "{pattern} vs {fqn}");
    }
}

#[test]
fn files_and_overrides_set_nested_and_per_aircraft_values() {
    let mut p = Parameters::default();
    let file = "
/**:
  ros__parameters:
    rate_hz: 10            # an integer for a double
    aircraft_ids: [a, b]
    leader: a
    wing: {span: 12.0}
    aircraft:
      b: {root_chord: 1.5}
other_node:
  ros__parameters: {rate_hz: 99.0}
";
    p.load_file("f.yaml", file, FQN).unwrap();
    p.apply_override("advice.trust_radius:=0.1").unwrap();
    p.apply_override("pose_source:=odom").unwrap();
    p.apply_override("advice.dz_range:=[-1, 0.5]").unwrap();
    let c = p.config().unwrap();
    assert_eq!(c.rate_hz, 10.0);
    assert_eq!(c.aircraft_ids, ["a", "b"]);
    assert_eq!(c.wing_of("a").span, 12.0);
    assert_eq!(c.wing_of("b").span, 12.0);
    assert_eq!(c.wing_of("b").root_chord, 1.5);
    assert_eq!(c.wing_of("a").root_chord, 1.0);
    assert_eq!(c.advice.trust_radius, 0.1);
    assert_eq!(c.advice.dz_range, [-1.0, 0.5]);
    assert_eq!(c.pose_source, PoseSource::Odom);
    assert_eq!(p.get("aircraft.b.span"), Some(&P::Double(12.0)));
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let load = |text: &str| {
        let mut p = Parameters::default();
        p.load_file("f.yaml", text, FQN).and_then(|_| p.config())
    };
    let wrap = |body: &str| format!("/**:\n  ros__parameters:\n{body}");
    let named = |body: &str| format!("formation_drag_node:\n  ros__parameters:\n{body}");
    assert_eq!(load(&named("    rate: 3.0\n")), Err(ParamError::Unknown("rate".into())));
    assert!(matches!(load(&wrap("    rate_hz: fast\n")), Err(ParamError::Type { name, .. }) if name == "rate_hz"));
    let e = load(&wrap("    rate_hz: -1.0\n")).unwrap_err().to_string();
    assert!(e.contains("rate_hz") && e.contains("between 0.01 and 1000"), "{e}");
    // Rates whose period no timer keeps (these once stopped the node at
    // start: "period must be non-zero", "cannot convert float seconds to
    // Duration"), and timeouts likewise.
    for rate in ["1e10", "1e308", "1e-30", "5e-324", "5e-20", "1e-19"] {
        let e = load(&wrap(&format!("    rate_hz: {rate}\n"))).unwrap_err().to_string();
        assert!(e.contains("rate_hz") && e.contains("between"), "{rate}: {e}");
    }
    for timeout in ["0.0", "1e-9", "1e300"] {
        let e = load(&wrap(&format!("    stale_timeout_s: {timeout}\n")))
            .unwrap_err()
            .to_string();
        assert!(e.contains("stale_timeout_s") && e.contains("between"), "{timeout}: {e}");
    }
    assert_eq!(load(&wrap("    rate_hz: 1000.0\n")).unwrap().rate_hz, 1000.0);
    assert_eq!(load(&wrap("    rate_hz: 0.01\n")).unwrap().rate_hz, 0.01);
    let e = load(&wrap("    pose_source: gps\n")).unwrap_err().to_string();
    assert!(e.contains("pose_source") && e.contains("gps"), "{e}");
    let e = load(&wrap("    leader: nobody\n")).unwrap_err().to_string();
    assert!(e.contains("leader") && e.contains("nobody"), "{e}");
    // The floor tests/model/panel_floor.rs sets (8 strips once published -0.15,
    // status ok, for a trailer at tip overlap).
    for panels in [1, 8, 11] {
        let e = load(&wrap(&format!("    model: {{panels: {panels}}}\n")))
            .unwrap_err()
            .to_string();
        assert!(e.contains("model.panels") && e.contains("at least 12"), "{e}");
    }
    assert_eq!(load(&wrap("    model: {panels: 12}\n")).unwrap().model.panels, 12);
    // The rolled-up wake and its settings.
    let c = load(&wrap(
        "    model: {wake: rollup, rollup_distance: 4.0, rollup_core: 0.03}\n",
    ))
    .unwrap();
    let r = c.model.rollup().unwrap();
    assert_eq!((r.distance, r.core), (Some(4.0), 0.03));
    assert_eq!(
        load(&wrap("    model: {wake: rollup}\n"))
            .unwrap()
            .model
            .rollup()
            .unwrap()
            .distance,
        None
    );
    for (yaml, key) in [
        ("model: {rollup_distance: -1.0}", "model.rollup_distance"),
        ("model: {rollup_core: 0.7}", "model.rollup_core"),
    ] {
        let e = load(&wrap(&format!("    {yaml}\n"))).unwrap_err().to_string();
        assert!(e.contains(key), "{yaml}: {e}");
    }
    let e = load(&wrap("    advice: {dy_range: [1.0, -1.0]}\n"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("advice.dy_range"), "{e}");
    let e = load(&wrap("    advice: {dz_range: [-1.0, 0.0, 1.0]}\n"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("advice.dz_range") && e.contains("must be [min, max], got [-1.0, 0.0, 1.0]"),
        "{e}"
    );
    let e = load(&wrap("    aircraft: {left1: {span: -3.0}}\n"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("aircraft.left1"), "{e}");
    // An aircraft not listed is a typo under the node's name (under `/**`,
    // another node's: shared_keys_leave_other_nodes_parameters_and_own_keys_refuse_typos).
    let e = load(&named("    aircraft: {ghost: {span: 3.0}}\n"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("aircraft.ghost"), "{e}");
    // An output on an input's topic (this once published the advice on the
    // leader's pose topic): refused once the names are resolved, as the
    // node and the replay resolve them.
    let collides = |body: &str| {
        let config = load(&wrap(body)).unwrap();
        topics::check(&config, &replay::naming()).unwrap_err().to_string()
    };
    let e = collides("    topics: {advice: lead/pose}\n");
    assert!(
        e.contains("topics.advice") && e.contains("lead's input (topics.pose)"),
        "{e}"
    );
    let e = collides("    topics: {drag_ratio: altitude}\n");
    assert!(e.contains("topics.drag_ratio") && e.contains("topics.altitude"), "{e}");
    assert!(matches!(load("- not a mapping\n"), Err(ParamError::File { .. })));
    assert!(matches!(load("/**: {rate_hz: 3}\n"), Err(ParamError::File { .. })));
    let mut p = Parameters::default();
    assert_eq!(p.apply_override("rate_hz"), Err(ParamError::Override("rate_hz".into())));
    // A number no integer holds is out of range, not a syntax error.
    let e = p
        .apply_override("model.panels:=99999999999999999999")
        .unwrap_err()
        .to_string();
    assert!(e.contains("model.panels") && e.contains("out of range"), "{e}");
}

/// A string or array parameter longer than the node takes is refused, and
/// the refusal echoes at most a prefix of it (a 200 kB value once lost the
/// SetParameters reply, and its refusal echoed it whole).
#[test]
fn long_values_are_refused_with_a_prefix() {
    let p = Parameters::default();
    let long = "x".repeat(200_000);
    let e = p
        .with_runtime_change("leader", &P::String(long.clone()))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("leader") && e.contains("200000 bytes") && e.len() < 300,
        "{}",
        &e[..e.len().min(400)]
    );
    let e = p
        .with_runtime_change("rate_hz", &P::String(long))
        .unwrap_err()
        .to_string();
    assert!(e.contains("rate_hz") && e.len() < 300, "{}", &e[..e.len().min(400)]);
    let many = vec![1.0; 5000];
    let e = p
        .with_runtime_change("advice.dy_range", &P::DoubleArray(many))
        .unwrap_err()
        .to_string();
    assert!(e.contains("advice.dy_range") && e.contains("5000 elements"), "{e}");
}

#[test]
fn runtime_changes_are_validated_before_they_apply() {
    let p = Parameters::default();
    let (next, c) = p.with_runtime_change("advice.trust_radius", &P::Double(0.05)).unwrap();
    assert_eq!(c.advice.trust_radius, 0.05);
    assert_eq!(next.get("advice.trust_radius"), Some(&P::Double(0.05)));
    let (_, c) = p.with_runtime_change("aircraft.left2.span", &P::Double(8.0)).unwrap();
    assert_eq!(c.wing_of("left2").span, 8.0);
    assert_eq!(c.wing_of("left1").span, 10.0);
    assert_eq!(
        p.with_runtime_change("aircraft_ids", &P::StringArray(vec!["x".into()])),
        Err(ParamError::ReadOnly("aircraft_ids".into()))
    );
    assert_eq!(
        p.with_runtime_change("topics.advice", &P::String("x".into())),
        Err(ParamError::ReadOnly("topics.advice".into()))
    );
    let e = p
        .with_runtime_change("advice.trust_radius", &P::Double(-1.0))
        .unwrap_err();
    assert!(
        matches!(&e, ParamError::Config(c) if c.0.key == "advice.trust_radius"),
        "{e}"
    );
    assert!(p.with_runtime_change("rate_hz", &P::Double(0.0)).is_err());
    assert!(p.with_runtime_change("rate_hz", &P::Double(f64::NAN)).is_err());
    // At run time too (where `SetParameters` once answered success and the
    // node then died).
    for rate in [1e10, 1e-30, 5e-324] {
        let e = p
            .with_runtime_change("rate_hz", &P::Double(rate))
            .unwrap_err()
            .to_string();
        assert!(e.contains("rate_hz") && e.contains("between"), "{rate}: {e}");
    }
    assert!(p.with_runtime_change("leader", &P::String("ghost".into())).is_err());
    assert!(matches!(
        p.with_runtime_change("stale_timeout_s", &P::String("1".into())),
        Err(ParamError::Type { .. })
    ));
    assert_eq!(
        p.with_runtime_change("nope", &P::Boolean(true)),
        Err(ParamError::Unknown("nope".into()))
    );
}

/// `--params-file /dev/zero` (or a pipe, a directory) is refused naming
/// the file, before it is read; the node loads its files with this.
#[test]
fn a_params_file_that_is_no_regular_file_is_refused_unread() {
    for path in ["/dev/zero", "/tmp"] {
        let e = Parameters::load(&[path], &[], FQN).unwrap_err().to_string();
        assert!(e.contains(path) && e.contains("not a regular file"), "{e}");
    }
}

/// A parameters file nested 100 000 deep is refused before it is parsed
/// (it parsed in quadratic time), naming the file and the line.
#[test]
fn a_deeply_nested_params_file_is_refused_unparsed() {
    let text = format!(
        "/**:\n  ros__parameters:\n    aircraft_ids: {}{}\n",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let e = Parameters::default()
        .load_file("deep.yaml", &text, FQN)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("deep.yaml") && e.contains("line 3") && e.contains("nested deeper"),
        "{e}"
    );
}

/// A file shared by a whole launch: keys under a wildcard that no parameter
/// of this node has are other nodes', ignored and listed; under the node's
/// own name they are typos, refused naming the key, wherever they stand.
#[test]
fn shared_keys_leave_other_nodes_parameters_and_own_keys_refuse_typos() {
    let mut p = Parameters::default();
    let shared = "
/**:
  ros__parameters:
    rate_hz: 5.0
    robot_description: '<robot/>'
    controller: {gains: [1, 2]}
/fleet/*:
  ros__parameters: {frequency: 30.0}
";
    let ignored = p
        .load_file("launch.yaml", shared, "/fleet/formation_drag_node")
        .unwrap();
    // In file order.
    assert_eq!(ignored, ["robot_description", "controller.gains", "frequency"]);
    assert_eq!(p.config().unwrap().rate_hz, 5.0);
    for own in [
        "formation_drag_node",
        "/fleet/formation_drag_node",
        "/**/formation_drag_node",
    ] {
        let text =
            format!("/**:\n  ros__parameters: {{frequency: 30.0}}\n{own}:\n  ros__parameters: {{rate_hzz: 5.0}}\n");
        assert_eq!(
            Parameters::default().load_file("f.yaml", &text, "/fleet/formation_drag_node"),
            Err(ParamError::Unknown("rate_hzz".into())),
            "{own}"
        );
    }
    // A known name with a wrong type is refused under a shared key too.
    let bad = "/**:\n  ros__parameters: {rate_hz: fast}\n";
    assert!(matches!(
        Parameters::default().load_file("f.yaml", bad, FQN),
        Err(ParamError::Type { name, .. }) if name == "rate_hz"
    ));
}

/// A file that is not a parameters file is refused, not read as one that
/// sets nothing: a scene (the CLI's input) named as such, and any key that
/// maps to no `ros__parameters`, this node's or another's.
#[test]
fn a_scene_or_a_file_of_other_keys_is_not_a_parameters_file() {
    let scene = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../config/scenes/fig11_three_wings.yaml"
    ))
    .unwrap();
    let e = Parameters::default().load_file("fig11.yaml", &scene, FQN).unwrap_err();
    assert!(
        e.to_string().contains("fig11.yaml") && e.to_string().contains("this is a scene"),
        "{e}"
    );
    for text in [
        "rate_hz: 5.0\n",
        "formation_drag_node:\n  rate_hz: 5.0\n",
        "other_node:\n  params: {a: 1}\nformation_drag_node:\n  ros__parameters: {rate_hz: 5.0}\n",
    ] {
        let e = Parameters::default().load_file("f.yaml", text, FQN).unwrap_err();
        assert!(
            e.to_string().contains("has no `ros__parameters` mapping"),
            "{text}: {e}"
        );
    }
    // Another node's file is a parameters file: nothing of it applies.
    let mut p = Parameters::default();
    let other = "other_node:\n  ros__parameters: {rate_hz: 5.0}\n";
    assert_eq!(p.load_file("f.yaml", other, FQN), Ok(vec![]));
    assert_eq!(
        p.config().unwrap().rate_hz,
        Parameters::default().config().unwrap().rate_hz
    );
}

/// Every parameter the node declares, per-aircraft ones included, is
/// described by its config field's doc comment, and marked read-only where
/// a run-time change is refused.
#[test]
fn every_parameter_describes_itself() {
    let mut p = Parameters::default();
    p.apply_override("aircraft_ids:=[lead, wing_2]").unwrap();
    for (name, value) in p.iter() {
        let d = descriptor(name, value);
        assert!(
            d.description.len() > 10,
            "`{name}` has no description: {:?}",
            d.description
        );
        assert!(
            !d.description.contains('\n') && !d.description.contains("  "),
            "{name}: {:?}",
            d.description
        );
        let refused = matches!(p.with_runtime_change(name, value), Err(ParamError::ReadOnly(_)));
        assert_eq!(d.read_only, refused, "{name}");
    }
    assert_eq!(
        descriptor("rate_hz", &P::Double(20.0)).description,
        "Advice cycles per second."
    );
    assert!(
        descriptor("aircraft.wing_2.span", &P::Double(10.0))
            .description
            .starts_with("The wing of aircraft wing_2: Tip-to-tip span, m.")
    );
    assert!(descriptor("aircraft_ids", &P::StringArray(vec![])).read_only);
    assert!(descriptor("topics.pose", &P::String("pose".into())).read_only);
    assert!(!descriptor("advice.trust_radius", &P::Double(0.25)).read_only);
    assert_eq!(node_config::description("no_such"), None);
    assert_eq!(node_config::description("advice.no_such"), None);
}

/// A described range is the one the node enforces: its ends are accepted
/// and values just outside refused, at start-up and at run time.
/// The dotted names of the shipped file's parameters (and groups) whose
/// comment begins with "(fixed)", read by indentation.
fn fixed_in_shipped_file() -> Vec<String> {
    let mut path: Vec<(usize, String)> = Vec::new();
    let mut fixed = Vec::new();
    for line in shipped().lines().filter(|l| !l.trim_start().starts_with('#')) {
        let Some((key, rest)) = line.split_once(':') else {
            continue;
        };
        let indent = key.len() - key.trim_start().len();
        path.retain(|(i, _)| *i < indent);
        path.push((indent, key.trim().to_owned()));
        if rest
            .split_once('#')
            .is_some_and(|(_, c)| c.trim_start().starts_with("(fixed)"))
        {
            // Below `/**` and `ros__parameters`.
            fixed.push(path[2..].iter().map(|(_, k)| k.as_str()).collect::<Vec<_>>().join("."));
        }
    }
    fixed
}

#[test]
fn the_fixed_parameters_are_those_the_shipped_file_marks() {
    let marked = fixed_in_shipped_file();
    assert_eq!(marked.len(), 10, "{marked:?}");
    let p = Parameters::default();
    for (name, _) in p.iter() {
        let in_marked = marked.iter().any(|m| name == m || name.starts_with(&format!("{m}.")));
        assert_eq!(node_config::is_fixed(name), in_marked, "{name}");
    }
    assert!(node_config::is_fixed("optimizer.background") && !node_config::is_fixed("optimizer.iterations_per_cycle"));
}

#[test]
fn described_ranges_are_the_enforced_ones() {
    let p = Parameters::default();
    let mut ranged = 0;
    for (name, value) in p.iter() {
        let d = descriptor(name, value);
        let (inside, outside) = match (node_config::range(name), d.range) {
            (None, NumericRange::NotSpecified) => continue,
            (
                Some(Range::Float([lo, hi])),
                NumericRange::FloatingPointRange {
                    from_value,
                    to_value,
                    step,
                },
            ) => {
                assert_eq!((from_value, to_value, step), (lo, hi, 0.0), "{name}");
                (
                    [P::Double(lo), P::Double(hi)],
                    [P::Double(lo * 0.999), P::Double(hi * 1.001)],
                )
            }
            (
                Some(Range::Integer([lo, hi])),
                NumericRange::IntegerRange {
                    from_value,
                    to_value,
                    step,
                },
            ) => {
                assert_eq!((from_value, to_value, step), (lo, hi, 0), "{name}");
                (
                    [P::Integer(lo), P::Integer(hi)],
                    [P::Integer(lo - 1), P::Integer(hi + 1)],
                )
            }
            (r, d) => panic!("{name}: range {r:?}, described {d:?}"),
        };
        ranged += 1;
        for v in inside {
            assert!(p.with_runtime_change(name, &v).is_ok(), "{name} = {v:?} refused");
        }
        for v in outside {
            let e = p.with_runtime_change(name, &v).unwrap_err().to_string();
            assert!(
                e.contains(name.as_str()) && e.contains("between"),
                "{name} = {v:?}: {e}"
            );
        }
    }
    assert_eq!(ranged, 6);
}
