//! Sweeps: each point is the scene solved with the swept value, a
//! symmetric V stays symmetric, and impossible points leave holes.

use formation_drag::scene::Scene;
use formation_drag::solve::solve;
use formation_drag::sweep::{Axis, Param, sweep};

fn v() -> Scene {
    let yaml = "wake: freestream\nsurfaces:\n  - {id: lead, span: 10, root_chord: 1, panels: 20, alpha_deg: 5}\n  - {id: left, span: 10, root_chord: 1, panels: 20, alpha_deg: 5, position: [11, -8, 0]}\n  - {id: right, span: 10, root_chord: 1, panels: 20, alpha_deg: 5, position: [11, 8, 0]}\n";
    Scene::from_yaml(yaml).unwrap()
}

#[test]
fn points_equal_direct_solves_and_the_v_stays_symmetric() {
    let t = sweep(&v(), &[Axis::new(Param::Dy, 6.0, 10.0, 5, &[])], &|| {}).unwrap();
    assert_eq!(
        t.columns,
        [
            "dy",
            "lead_cd_ratio",
            "left_cd_ratio",
            "right_cd_ratio",
            "total_cd_ratio"
        ]
    );
    assert_eq!(t.rows.len(), 5);
    for r in &t.rows {
        let mut s = v();
        s.surfaces[1].position[1] = -r[0];
        s.surfaces[2].position[1] = r[0];
        let direct = solve(&s).unwrap();
        assert_eq!(r[2], direct.aircraft[1].cd_ratio.unwrap());
        assert_eq!(r[4], direct.total_cd_ratio.unwrap());
        assert!((r[2] - r[3]).abs() < 1e-12, "asymmetric at Δy = {}", r[0]);
    }
    assert!(t.failures.is_empty());
}

#[test]
fn overlapping_wings_leave_a_hole_not_a_failure() {
    // At Δy = 0 the two trailers coincide; at 4 their spans run 2 m
    // through each other, side by side at one Δx and Δz.
    let t = sweep(&v(), &[Axis::new(Param::Dy, 0.0, 8.0, 3, &[])], &|| {}).unwrap();
    for r in &t.rows[..2] {
        assert!(r[1..].iter().all(|x| x.is_nan()), "{r:?}");
    }
    assert!(t.rows[2][1..].iter().all(|x| x.is_finite()));
    assert_eq!(t.failures.len(), 2);
    assert!(t.failures[1].contains("`right` overlaps `left`"), "{}", t.failures[1]);
    assert!(t.csv().lines().nth(1).unwrap().contains("NaN"));
}

#[test]
fn each_axis_moves_its_own_aircraft_and_unknown_aircraft_are_errors() {
    let a = Axis::new(Param::Dz, -1.0, 1.0, 3, &["right"]);
    let b = Axis::new(Param::Dy, 7.0, 9.0, 2, &["left"]);
    let t = sweep(&v(), &[a, b], &|| {}).unwrap();
    assert_eq!(t.rows.len(), 6);
    assert_eq!((t.rows[1][0], t.rows[1][1]), (-1.0, 9.0));
    let mut s = v();
    s.surfaces[2].position[2] = -1.0;
    s.surfaces[1].position[1] = -9.0;
    // Two axis columns, then lead, left, right, total.
    assert_eq!(t.rows[1][5], solve(&s).unwrap().total_cd_ratio.unwrap());
    assert!(sweep(&v(), &[Axis::new(Param::Dz, 0.0, 1.0, 2, &["nobody"])], &|| {}).is_err());
}

/// An axis's current value is the scene's own, read as the sweep sets it:
/// the first moved aircraft's offset (|Δy| on its side), the ground height,
/// the leader's incidence; a sweep point at that value is the scene itself.
#[test]
fn an_axis_reads_the_scenes_own_value() {
    let mut s = v();
    s.surfaces[2].position = [12.0, 9.0, -0.4];
    let at = |p, movers: &[&str]| Axis::new(p, 0.0, 1.0, 2, movers).current(&s);
    assert_eq!(at(Param::Dy, &[]), Some(8.0));
    assert_eq!(at(Param::Dy, &["right"]), Some(9.0));
    assert_eq!(at(Param::Dz, &["right"]), Some(-0.4));
    assert_eq!(at(Param::Dx, &["right"]), Some(12.0));
    assert_eq!(at(Param::Alpha, &[]), Some(5.0));
    assert_eq!(at(Param::H, &[]), None);
    let now = at(Param::Dy, &["right"]).unwrap();
    let t = sweep(&s, &[Axis::new(Param::Dy, now, now, 1, &["right"])], &|| {}).unwrap();
    assert_eq!(t.rows[0][4], solve(&s).unwrap().total_cd_ratio.unwrap());
}
