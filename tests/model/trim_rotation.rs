//! The trim that turns only the normals (`trim_rotation: normals`) against
//! the geometric trim that pitches the lattices: the same lift, trim angles
//! within hundredths of a degree, and drag ratios that differ by less than
//! the geometric model's own mesh error (its change from N = 60 to
//! N = 120), on the advice's bench case (the cored freestream wake in
//! ground effect) and on the paper's three-wing V of Table 1 and Fig. 11
//! (the singular chord wake). Measured: 4.1e-4 against 6.9e-4 (bench V),
//! 2.9e-4, 2.2e-4 and 4.0e-5 against 3.7e-3 to 4.7e-3 (Table 1), 5.0e-4
//! against 2.7e-3 (Fig. 11 at h = 10).

use formation_drag::paper::{ModelVariant, three_wings};
use formation_drag::scene::Scene;
use formation_drag::solve::{Solution, TrimRotation, solve};

/// The five-wing V of the advice bench, `panels` strips, core 0.25 chord.
fn bench_v(panels: usize) -> Scene {
    let mut yaml = String::from("wake: freestream\nground_height: 2\ncore_radius: 0.25\nsurfaces:\n");
    for (id, x, y) in [("a", 0, 0), ("b", 11, -8), ("c", 11, 8), ("d", 22, -16), ("e", 22, 16)] {
        yaml += &format!(
            "  - {{id: {id}, span: 10, root_chord: 1, panels: {panels}, alpha_deg: 5, position: [{x}, {y}, 0]}}\n"
        );
    }
    Scene::from_yaml(&yaml).unwrap()
}

fn with(scene: &Scene, trim_rotation: TrimRotation) -> Solution {
    solve(&Scene {
        trim_rotation,
        ..scene.clone()
    })
    .unwrap()
}

/// Largest difference of any aircraft's drag ratio between two solutions.
fn ratio_gap(a: &Solution, b: &Solution) -> f64 {
    a.aircraft
        .iter()
        .zip(&b.aircraft)
        .map(|(p, q)| (p.cd_ratio.unwrap() - q.cd_ratio.unwrap()).abs())
        .fold(0.0, f64::max)
}

/// Checks a case at 60 and 120 strips: both trims hold every trailer's
/// lift at the leader's, their incidences agree to `alpha_tol` degrees, and their ratios
/// differ by less than the mesh error.
fn compare(case: &str, at: impl Fn(usize) -> Scene, alpha_tol: f64) {
    let (coarse, fine) = (at(60), at(120));
    let geometric = with(&coarse, TrimRotation::Geometry);
    let normals = with(&coarse, TrimRotation::Normals);
    let refined = with(&fine, TrimRotation::Geometry);
    for s in [&geometric, &normals] {
        let lead = s.aircraft[0].cl;
        assert!(
            s.aircraft.iter().all(|a| (a.cl - lead).abs() < 1e-10),
            "{case}: lift not held: {s:?}"
        );
    }
    for (g, n) in geometric.surfaces.iter().zip(&normals.surfaces) {
        assert!(
            (g.alpha_deg - n.alpha_deg).abs() < alpha_tol,
            "{case}: {} α {} vs {}",
            g.id,
            g.alpha_deg,
            n.alpha_deg
        );
    }
    let (gap, mesh) = (ratio_gap(&geometric, &normals), ratio_gap(&geometric, &refined));
    println!("{case}: ratios differ by {gap:.2e} between the trims, {mesh:.2e} from N = 60 to 120");
    assert!(gap < mesh, "{case}: trim gap {gap:.3e} against mesh error {mesh:.3e}");
}

#[test]
fn bench_v_in_ground_effect() {
    compare("bench V", bench_v, 0.01);
}

#[test]
fn table1_cases_of_the_paper() {
    for (alpha, dx, dz) in [(5.0, 30.0, -2.41), (5.0, 3.0, -0.32), (1.0, 30.0, -0.48)] {
        let case = format!("Table 1, α {alpha}, Δx {dx}");
        compare(
            &case,
            |n| three_wings(ModelVariant::paper(n), alpha, dx, 5.0, dz, None),
            0.01,
        );
    }
}

#[test]
fn fig11_at_ten_chords() {
    compare(
        "Fig. 11, h = 10",
        |n| three_wings(ModelVariant::paper(n), 5.0, 30.0, 5.0, 0.0, Some(10.0)),
        0.01,
    );
}
