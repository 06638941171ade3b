//! The `formation-drag` command line on the shipped scenes.

use std::process::Command;

/// The workspace's top, where `config/` is: paths below are relative to it.
const TOP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

fn run(args: &[&str]) -> (bool, String, String) {
    run_exe(env!("CARGO_BIN_EXE_formation-drag"), args)
}

/// Runs `exe` with `args` in [`TOP`]: success, stdout, stderr.
fn run_exe(exe: &str, args: &[&str]) -> (bool, String, String) {
    let out = Command::new(exe).current_dir(TOP).args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn solve_json_has_the_documented_keys_and_values() {
    let (ok, out, err) = run(&["solve", "config/scenes/fig11_three_wings.yaml", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let surfaces = v["surfaces"].as_array().unwrap();
    assert_eq!(surfaces.len(), 3);
    for s in surfaces {
        for key in ["id", "alpha_deg", "cl", "cdi", "cd_ratio", "cl_roll"] {
            assert!(!s[key].is_null(), "missing {key} in {s}");
        }
    }
    assert_eq!(surfaces[1]["id"], "left");
    let total = v["total_cd_ratio"].as_f64().unwrap();
    assert!((total - 0.8774).abs() < 1e-3, "total {total}");
    assert!((surfaces[0]["cl"].as_f64().unwrap() - surfaces[2]["cl"].as_f64().unwrap()).abs() < 1e-10);
}

#[test]
fn solve_table_lists_every_surface_and_the_total() {
    let (ok, out, _) = run(&["solve", "config/scenes/rectangular_ar10.yaml"]);
    assert!(ok);
    assert!(out.contains("wing") && out.contains("0.42140"), "{out}");
    assert!(out.contains("formation CD/CDs: 1.0000"), "{out}");
}

#[test]
fn bad_scenes_fail_with_the_key_named() {
    let dir = std::env::temp_dir().join(format!("fd-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, "surfaces:\n  - {id: w, span: -1, root_chord: 1, panels: 4}\n").unwrap();
    let (ok, _, err) = run(&["solve", bad.to_str().unwrap()]);
    assert!(!ok && err.contains("span") && err.contains("bad.yaml"), "{err}");
    let (ok, _, err) = run(&["solve", dir.join("missing.yaml").to_str().unwrap()]);
    assert!(!ok && err.contains("cannot read"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every shipped scene parses and solves, with trim converged and the
/// trimmed aircraft at their targets.
#[test]
fn every_shipped_scene_solves() {
    for entry in std::fs::read_dir(format!("{TOP}/config/scenes")).unwrap() {
        let path = entry.unwrap().path();
        let (ok, out, err) = run(&["solve", path.to_str().unwrap(), "--json"]);
        assert!(ok, "{}: {err}", path.display());
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        for s in v["surfaces"].as_array().unwrap() {
            assert!(s["cdi"].as_f64().unwrap().is_finite(), "{}: {s}", path.display());
        }
    }
}

/// A sweep of one point is drawn (as dots, a line of one point being no
/// line) without a warning: it once printed usvg's "Polyline has less than
/// 2 points" for each curve. Its title is the case, not the path.
#[test]
fn a_sweep_of_one_point_plots_without_a_warning() {
    let dir = std::env::temp_dir().join(format!("fd-sweep1-{}", std::process::id()));
    let (ok, out, err) = run(&[
        "sweep",
        "config/scenes/fig11_three_wings.yaml",
        "--param",
        "dz",
        "--from",
        "-1",
        "--to",
        "1",
        "--steps",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert_eq!(err, "", "nothing on stderr");
    assert!(out.starts_with("1 points: wrote sweep.csv"), "{out}");
    let svg = std::fs::read_to_string(dir.join("sweep.svg")).unwrap();
    assert!(svg.contains("fig11_three_wings: α₁ = 5°, Δx = 30, chord wake, N = 120, singular vortex"));
    assert!(
        svg.contains("left = right C_D/C_D,s"),
        "the symmetric trailers are one curve"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sweep_writes_csv_svg_and_png() {
    let dir = std::env::temp_dir().join(format!("fd-sweep-{}", std::process::id()));
    let (ok, out, err) = run(&[
        "sweep",
        "config/scenes/five_wing_v.yaml",
        "--param",
        "dz",
        "--from",
        "-1",
        "--to",
        "0.5",
        "--steps",
        "4",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("4 points: wrote sweep.csv, sweep.svg and sweep.png in /"),
        "{out}"
    );
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5);
    assert!(csv.starts_with("dz,lead_cd_ratio,"));
    let svg = std::fs::read_to_string(dir.join("sweep.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("formation C_D/C_D,s") && svg.contains("Δz/c"));
    let png = std::fs::read(dir.join("sweep.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// No file the command reads is read without bound: a device given as a
/// scene, as the replay's parameters, as a bag's metadata, is refused
/// naming it, before anything is read (today each is read until memory
/// runs out).
#[test]
fn devices_and_oversized_files_are_refused_by_name() {
    let dir = std::env::temp_dir().join(format!("fd-cli-dev-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (ok, _, err) = run(&["solve", "/dev/zero"]);
    assert!(
        !ok && err.contains("/dev/zero") && err.contains("not a regular file"),
        "{err}"
    );
    let out = dir.join("out");
    let (ok, _, err) = run(&[
        "replay",
        "tests/data/formation3_2s",
        "--out",
        out.to_str().unwrap(),
        "--params",
        "/dev/zero",
    ]);
    assert!(
        !ok && err.contains("/dev/zero") && err.contains("not a regular file"),
        "{err}"
    );
    assert!(!out.exists());
    let bag = dir.join("bag");
    std::fs::create_dir_all(&bag).unwrap();
    std::os::unix::fs::symlink("/dev/zero", bag.join("metadata.yaml")).unwrap();
    let (ok, _, err) = run(&["replay", bag.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(
        !ok && err.contains("metadata.yaml") && err.contains("not a regular file"),
        "{err}"
    );
    // A scene over the size limit, sparse: refused by its size, unread.
    let big = dir.join("big.yaml");
    std::fs::File::create(&big).unwrap().set_len(1 << 30).unwrap();
    let (ok, _, err) = run(&["solve", big.to_str().unwrap()]);
    assert!(
        !ok && err.contains("big.yaml") && err.contains("bytes this reader takes"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every output path is claimed before the replay starts and a failed
/// replay leaves nothing that looks whole: an unwritable `--csv` (once
/// found only after the bag was written, and the bag left behind), and a
/// foreign file in `OUT.partial` (once deleted) is refused and kept.
#[test]
fn replay_outputs_are_claimed_first_and_foreign_files_kept() {
    let dir = std::env::temp_dir().join(format!("fd-cli-out-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    let replay = |extra: &[&str]| {
        let mut args = vec![
            "replay",
            "tests/data/formation3_2s",
            "--params",
            "tests/data/replay_params.yaml",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        run(&args)
    };
    let (ok, _, err) = replay(&["--csv", "/nonexistent/dir/x.csv"]);
    assert!(!ok && err.contains("/nonexistent/dir/x.csv.partial"), "{err}");
    assert!(!out.exists() && !dir.join("out.partial").exists());
    std::fs::create_dir_all(dir.join("out.partial")).unwrap();
    std::fs::write(dir.join("out.partial/notes.txt"), "mine").unwrap();
    let (ok, _, err) = replay(&[]);
    assert!(!ok && err.contains("not a bag this writer left"), "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("out.partial/notes.txt")).unwrap(),
        "mine"
    );
    std::fs::remove_dir_all(dir.join("out.partial")).unwrap();
    let csv = dir.join("x.csv");
    let (ok, out_text, err) = replay(&["--csv", csv.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(out_text.contains("into 40 cycles"), "{out_text}");
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 1 + 40 * 3);
    assert!(out.join("out_0.mcap").is_file() && !dir.join("x.csv.partial").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Replay says what a user would otherwise miss: a scene given as its
/// parameters is refused (it once ran on the defaults), and aircraft of
/// `aircraft_ids` the bag holds no pose of are named.
#[test]
fn replay_names_a_scene_given_as_params_and_the_aircraft_the_bag_lacks() {
    let dir = std::env::temp_dir().join(format!("fd-cli-traps-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let replay = |out: &str, params: &str, extra: &[&str]| {
        let out = dir.join(out);
        let mut args = vec![
            "replay",
            "tests/data/formation3_2s",
            "--params",
            params,
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        run(&args)
    };
    let (ok, _, err) = replay("scene", "config/scenes/fig11_three_wings.yaml", &[]);
    assert!(
        !ok && err.contains("fig11_three_wings.yaml") && err.contains("this is a scene"),
        "{err}"
    );
    assert!(!dir.join("scene").exists());
    let (ok, text, err) = replay(
        "ghost",
        "tests/data/replay_params.yaml",
        &["-p", "aircraft_ids:=[lead, left1, right1, ghost]"],
    );
    assert!(ok, "{err}");
    assert!(
        text.contains("the bag holds no pose of ghost: its row said no_data"),
        "{text}"
    );
    let (ok, text, err) = replay("all", "tests/data/replay_params.yaml", &[]);
    assert!(ok && !text.contains("holds no pose"), "{text}{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The node prints its usage for `--help` and refuses a ROS argument put
/// before `--ros-args` (it once ran on the defaults): both before it joins
/// any DDS domain.
#[test]
fn the_node_answers_help_and_refuses_a_misplaced_params_file() {
    let node = |args: &[&str]| run_exe(env!("CARGO_BIN_EXE_formation_drag_node"), args);
    let (ok, out, _) = node(&["--help"]);
    assert!(
        ok && out.starts_with("formation_drag_node:") && out.contains("--params-file FILE"),
        "{out}"
    );
    let (ok, _, err) = node(&["--params-file", "config/formation_drag.yaml"]);
    assert!(
        !ok && err.contains("`--params-file` is a ROS argument: give it after `--ros-args`"),
        "{err}"
    );
    let (ok, _, err) = node(&["--rate", "3", "--ros-args"]);
    assert!(!ok && err.contains("unexpected argument `--rate`"), "{err}");
}
