//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod hostile;

use formation_drag::geometry::{Spacing, SurfaceSpec, Wake};
use formation_drag::scene::{Scene, Trim};

/// A flat rectangular wing at an incidence.
pub fn wing(id: &str, span: f64, chord: f64, panels: usize, spacing: Spacing, alpha_deg: f64) -> SurfaceSpec {
    let mut s = SurfaceSpec::rectangular(id, span, chord, panels);
    s.spacing = spacing;
    s.alpha_deg = alpha_deg;
    s
}

/// A scene of the given surfaces.
pub fn scene(surfaces: Vec<SurfaceSpec>, wake: Wake, trim: Trim, ground_height: Option<f64>) -> Scene {
    Scene {
        rollup: Default::default(),
        wake,
        core_radius: 0.0,
        core_model: Default::default(),
        ground_height,
        trim,
        trim_rotation: Default::default(),
        near_field: Default::default(),
        leader: None,
        surfaces,
    }
}

/// Relative difference.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
