use formation_drag::geometry::lattice::Wake;
use formation_drag::geometry::spec::{Planform, Spacing, SurfaceSpec};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::solve;
use std::f64::consts::PI;
fn main() {
    let b = 10.0;
    let mut s = SurfaceSpec::rectangular("e", b, 4.0 * b / (10.0 * PI), 40);
    s.planform = Planform::Elliptic;
    s.spacing = Spacing::Cosine;
    s.alpha_deg = 0.01;
    let r = solve(&Scene {
        wake: Wake::Chord,
        core_radius: 0.0,
        core_model: Default::default(),
        ground_height: None,
        trim: Trim::None,
        leader: None,
        surfaces: vec![s],
    })
    .unwrap();
    let w = &r.surfaces[0];
    for (y, l) in w.station_y.iter().zip(&w.loading) {
        let eta: f64 = y / 5.0;
        println!(
            "{eta:+.4} {l:.5} {:.5} {:.5}",
            4.0 / PI * (1.0 - eta * eta).sqrt(),
            l / (4.0 / PI * (1.0 - eta * eta).sqrt())
        );
    }
}
