use formation_drag::geometry::lattice::Wake;
use formation_drag::geometry::spec::{Planform, Spacing, SurfaceSpec};
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::solve;
use std::f64::consts::PI;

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
    // elliptic AR10
    for n in [60, 120, 240, 480] {
        let b = 10.0;
        let c0 = 4.0 * b / (10.0 * PI);
        let mut s = SurfaceSpec::rectangular("e", b, c0, n);
        s.planform = Planform::Elliptic;
        s.spacing = Spacing::Cosine;
        s.alpha_deg = 0.01;
        let r = solve(&sc(vec![s.clone()], Wake::Chord, Trim::None, None)).unwrap();
        let w = &r.surfaces[0];
        let e = w.cl * w.cl / (PI * 10.0 * w.cdi);
        let cla = w.cl / 0.01f64.to_radians();
        let mut emax: f64 = 0.0;
        for (y, l) in w.station_y.iter().zip(&w.loading) {
            let eta = 2.0 * y / b;
            emax = emax.max((l - 4.0 / PI * (1.0 - eta * eta).sqrt()).abs());
        }
        s.alpha_deg = 5.0;
        let r5 = solve(&sc(vec![s], Wake::Freestream, Trim::None, None)).unwrap();
        println!(
            "elliptic N={n}: e={e:.5} CLa={cla:.4} loading maxdev {emax:.2e}  fs-wake 5deg e={:.5} trefftz {:.6} near {:.6}",
            r5.surfaces[0].cl.powi(2) / (PI * 10.0 * r5.surfaces[0].cdi),
            r5.total_cdi_trefftz,
            r5.total_cdi
        );
    }
    // convergence rect
    for sp in [Spacing::Uniform, Spacing::Cosine] {
        for n in [30, 60, 120, 240, 480] {
            let mut s = SurfaceSpec::rectangular("w", 10.0, 1.0, n);
            s.spacing = sp;
            s.alpha_deg = 5.0;
            let r = solve(&sc(vec![s], Wake::Chord, Trim::None, None)).unwrap();
            println!(
                "rect {sp:?} N={n}: CL={:.7} CDi={:.8} trefftz {:.8}",
                r.surfaces[0].cl, r.surfaces[0].cdi, r.total_cdi_trefftz
            );
        }
    }
    // ground effect
    for wake in [Wake::Chord, Wake::Freestream] {
        for h in [0.25, 0.5, 1.0, 2.0, 5.0, 20.0, 100.0] {
            let mut s = SurfaceSpec::rectangular("w", 10.0, 1.0, 120);
            s.alpha_deg = 5.0;
            s.spacing = Spacing::Uniform;
            let r = solve(&sc(vec![s], wake, Trim::None, Some(h))).unwrap();
            let w = &r.surfaces[0];
            println!(
                "{wake:?} h={h}: cl={:.5} cdi={:.6} ratio(eq CL)={:?} trefftz_ratio={:.4}",
                w.cl,
                w.cdi,
                w.cd_ratio,
                r.total_cdi_trefftz / w.cd_solo.unwrap()
            );
        }
    }
    // flat lattice ground: alpha 0 geometry, zero-lift -5
    for h in [1.0] {
        let mut s = SurfaceSpec::rectangular("w", 10.0, 1.0, 120);
        s.zero_lift_alpha_deg = -5.0;
        s.spacing = Spacing::Uniform;
        let r = solve(&sc(vec![s], Wake::Chord, Trim::None, Some(h))).unwrap();
        println!(
            "flat lattice h={h}: ratio {:?} trefftz {:.4}",
            r.surfaces[0].cd_ratio,
            r.total_cdi_trefftz / r.surfaces[0].cd_solo.unwrap()
        );
    }
    // fig 11 baseline
    for wake in [Wake::Chord, Wake::Freestream] {
        let mk = |id: &str, x: f64, y: f64, a: f64| {
            let mut s = SurfaceSpec::rectangular(id, 10.0, 1.0, 120);
            s.alpha_deg = a;
            s.position = [x, y, 0.0];
            s
        };
        let t0 = std::time::Instant::now();
        let r = solve(&sc(
            vec![
                mk("lead", 0.0, 0.0, 5.0),
                mk("left", 31.0, -5.0, 5.0),
                mk("right", 31.0, 5.0, 5.0),
            ],
            wake,
            Trim::ConstantLift,
            None,
        ))
        .unwrap();
        println!(
            "fig11 {wake:?}: total {:?}  {:?} iters {} solver {} {:?}",
            r.total_cd_ratio,
            r.surfaces
                .iter()
                .map(|s| (s.alpha_deg, s.cl, s.cd_ratio, s.cl_roll))
                .collect::<Vec<_>>(),
            r.trim_iterations,
            r.solver,
            t0.elapsed()
        );
    }
}
