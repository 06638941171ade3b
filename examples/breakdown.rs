use formation_drag::geometry::lattice::{Lattice, Pose, Wake};
use formation_drag::geometry::planform::BodyStrips;
use formation_drag::geometry::spec::{Spacing, SurfaceSpec};
use formation_drag::solve::assembly::VortexSystem;
use formation_drag::solve::forces::loads;
use formation_drag::solve::linear::BlockSolver;
use formation_drag::vortex::core::Core;
use std::time::Instant;
fn wing(id: &str, x: f64, y: f64, n: usize) -> SurfaceSpec {
    let mut s = SurfaceSpec::rectangular(id, 10.0, 1.0, n);
    s.spacing = Spacing::Cosine;
    s.alpha_deg = 5.0;
    s.position = [x, y, 0.0];
    s
}
fn t<R, F: FnMut() -> R>(label: &str, mut f: F) -> R {
    let n = 100;
    for _ in 0..5 {
        f();
    }
    let t0 = Instant::now();
    for _ in 0..n - 1 {
        std::hint::black_box(f());
    }
    let r = f();
    println!("  {label}: {:.3} ms", t0.elapsed().as_secs_f64() * 1e3 / n as f64);
    r
}
fn main() {
    for (label, specs, g) in [
        ("1x120", vec![wing("a", 0.0, 0.0, 120)], None),
        (
            "5x120 ground",
            vec![
                wing("a", 0.0, 0.0, 120),
                wing("b", 11.0, -8.0, 120),
                wing("c", 11.0, 8.0, 120),
                wing("d", 22.0, -16.0, 120),
                wing("e", 22.0, 16.0, 120),
            ],
            Some(-2.0),
        ),
    ] {
        println!("{label}");
        for wake in [Wake::Chord, Wake::Freestream] {
            let lats: Vec<Lattice> = t("lattices", || {
                specs
                    .iter()
                    .map(|s| {
                        Lattice::new(
                            &BodyStrips::new(s),
                            &Pose {
                                position: s.position,
                                alpha: 0.087,
                                pivot: s.position,
                                delta: 0.0,
                            },
                        )
                    })
                    .collect()
            });
            let sys = VortexSystem::new(lats.iter().map(|l| l.sheet(wake)).collect(), g, Core::Singular);
            let a = t(&format!("{wake:?} influence"), || sys.influence_matrix(&lats));
            let n = sys.unknowns();
            let blocks: Vec<Vec<usize>> = (0..lats.len()).map(|k| (k * 120..(k + 1) * 120).collect()).collect();
            let _ = n;
            let rhs: Vec<f64> = lats.iter().flat_map(|l| l.normals.iter().map(|n| -n[0])).collect();
            let ac = t("clone", || a.clone());
            let mut solver = t("factor", || BlockSolver::new(ac.clone(), blocks.clone()));
            let gamma = t("solve", || solver.solve(&rhs).unwrap());
            println!("  method {:?}", solver.method());
            let mp: Vec<[f64; 3]> = lats.iter().map(|_| [0.0; 3]).collect();
            t("loads", || loads(&sys, &lats, &gamma, &mp));
        }
    }
}
#[allow(dead_code)]
fn _unused() {}
