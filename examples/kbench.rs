use formation_drag::geometry::lattice::{Lattice, Pose, Wake};
use formation_drag::geometry::planform::BodyStrips;
use formation_drag::geometry::spec::SurfaceSpec;
use formation_drag::vortex::core::Core;
use formation_drag::vortex::sheet::Scratch;
use std::time::Instant;
fn main() {
    let spec = SurfaceSpec::rectangular("w", 10.0, 1.0, 120);
    let l = Lattice::new(
        &BodyStrips::new(&spec),
        &Pose {
            position: [0.0; 3],
            alpha: 0.087,
            pivot: [0.0; 3],
            delta: 0.0,
        },
    );
    for wake in [Wake::Chord, Wake::Freestream] {
        let sh = l.sheet(wake);
        let mut s = Scratch::default();
        let mut out = vec![0.0; 120];
        let pts: Vec<[f64; 3]> = (0..20000)
            .map(|k| [3.0 + (k % 100) as f64 * 0.1, -6.0 + (k / 100) as f64 * 0.06, 0.3])
            .collect();
        let t = Instant::now();
        let mut acc = 0.0;
        for p in &pts {
            sh.normal_row(*p, [0.0, 0.0, 1.0], Core::Singular, &mut s, &mut out);
            acc += out[7];
        }
        let dt = t.elapsed().as_secs_f64();
        println!(
            "{wake:?}: {:.2} ns per node-eval ({acc:.3})",
            dt * 1e9 / (pts.len() as f64 * 121.0)
        );
    }
}
