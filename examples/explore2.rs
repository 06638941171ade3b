use formation_drag::geometry::lattice::Wake;
use formation_drag::geometry::spec::{Spacing, SurfaceSpec};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::solve;
fn sc(surfaces: Vec<SurfaceSpec>, wake: Wake, trim: Trim, g: Option<f64>) -> Scene {
    Scene {
        wake,
        core_radius: 0.0,
        core_model: Default::default(),
        ground_height: g,
        trim,
        leader: None,
        surfaces,
    }
}
fn main() {
    let mut s = SurfaceSpec::rectangular("w", 10.0, 1.0, 120);
    s.zero_lift_alpha_deg = -5.0;
    s.spacing = Spacing::Uniform;
    let r = solve(&sc(vec![s.clone()], Wake::Chord, Trim::None, Some(1.0))).unwrap();
    println!("image: cl {} cdi {}", r.surfaces[0].cl, r.surfaces[0].cdi);
    let mut m = s.clone();
    m.id = "mirror".into();
    m.zero_lift_alpha_deg = 5.0;
    m.position = [0.0, 0.0, -2.0];
    let r2 = solve(&sc(vec![s.clone(), m], Wake::Chord, Trim::None, None)).unwrap();
    println!(
        "explicit: cl {} cdi {}  mirror cl {} cdi {}",
        r2.surfaces[0].cl, r2.surfaces[0].cdi, r2.surfaces[1].cl, r2.surfaces[1].cdi
    );
    let r0 = solve(&sc(vec![s.clone()], Wake::Chord, Trim::None, None)).unwrap();
    println!(
        "oge: cl {} cdi {}  k = cdi/cl^2 ige {} oge {} ratio {}",
        r0.surfaces[0].cl,
        r0.surfaces[0].cdi,
        r.surfaces[0].cdi / r.surfaces[0].cl.powi(2),
        r0.surfaces[0].cdi / r0.surfaces[0].cl.powi(2),
        (r.surfaces[0].cdi / r.surfaces[0].cl.powi(2)) / (r0.surfaces[0].cdi / r0.surfaces[0].cl.powi(2))
    );
}
