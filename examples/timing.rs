use formation_drag::geometry::lattice::Wake;
use formation_drag::geometry::spec::{Spacing, SurfaceSpec};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::model::Formation;
use std::time::Instant;
fn sc(surfaces: Vec<SurfaceSpec>, wake: Wake, g: Option<f64>) -> Scene {
    Scene {
        wake,
        core_radius: 0.0,
        core_model: Default::default(),
        ground_height: g,
        trim: Trim::None,
        leader: None,
        surfaces,
    }
}
fn wing(id: &str, x: f64, y: f64, n: usize) -> SurfaceSpec {
    let mut s = SurfaceSpec::rectangular(id, 10.0, 1.0, n);
    s.spacing = Spacing::Cosine;
    s.alpha_deg = 5.0;
    s.position = [x, y, 0.0];
    s
}
fn time<F: FnMut()>(label: &str, mut f: F) {
    for _ in 0..20 {
        f();
    }
    let n = 200;
    let t = Instant::now();
    for _ in 0..n {
        f();
    }
    println!("{label}: {:.3} ms", t.elapsed().as_secs_f64() * 1e3 / n as f64);
}
fn main() {
    for wake in [Wake::Chord, Wake::Freestream] {
        let one = sc(vec![wing("w", 0.0, 0.0, 120)], wake, None);
        time(&format!("{wake:?} 1x120 cold"), || {
            let f = Formation::new(&one);
            let e = f.evaluate(&[0.0]).unwrap();
            std::hint::black_box(e.loads);
        });
        let v = sc(
            vec![
                wing("a", 0.0, 0.0, 120),
                wing("b", 11.0, -8.0, 120),
                wing("c", 11.0, 8.0, 120),
                wing("d", 22.0, -16.0, 120),
                wing("e", 22.0, 16.0, 120),
            ],
            wake,
            Some(2.0),
        );
        time(&format!("{wake:?} 5x120 ground cold"), || {
            let f = Formation::new(&v);
            let e = f.evaluate(&[0.0; 5]).unwrap();
            std::hint::black_box(e.loads);
        });
    }
}

#[allow(dead_code)]
pub fn breakdown() {}
