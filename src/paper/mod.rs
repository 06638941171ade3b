//! The paper's results recomputed: Table 1, the ground-effect figures
//! (11, 16), the delta wing (Fig. 7) and the F/A-18 pair (Fig. 8), each
//! beside the paper's numbers, for `formation-drag paper`.
//!
//! Table 1 is computed with three models: the paper's (wake along the
//! chord, singular vortex, N = 120 uniform strips), the same at N = 60 and
//! 240 to show how much of the answer is the mesh, and the cored model the
//! advice uses (core 0.1 chord, cosine spacing). Each optimum is found by a
//! scan of Δz with both trailers moved together, refined by a parabola.
//! [`wakes`] compares the three wakes where the advice puts a trailer,
//! [`flight_tests`] the model with four formation flight tests.

pub mod flight_tests;
pub mod wakes;

use rayon::prelude::*;
use serde::Serialize;

use crate::geometry::lattice::Wake;
use crate::geometry::spec::{Spacing, SurfaceSpec};
use crate::scene::{Scene, Trim};
use crate::solve::trim_rotation::TrimRotation;
use crate::solve::{SolveError, solve};

/// A lattice-and-core choice of the comparison.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModelVariant {
    /// Strips per wing.
    pub panels: usize,
    /// How they are spaced along the span.
    pub spacing: Spacing,
    /// Core radius, root chords.
    pub core: f64,
    /// Where the trailing legs run.
    pub wake: Wake,
}

impl ModelVariant {
    /// The paper's model: `panels` uniform strips, singular vortices, the
    /// wake along the chord.
    pub fn paper(panels: usize) -> Self {
        ModelVariant {
            panels,
            spacing: Spacing::Uniform,
            core: 0.0,
            wake: Wake::Chord,
        }
    }
    /// The cored model of the comparison: 120 cosine strips, a core of
    /// 0.1 chord, the wake along the chord.
    pub fn cored() -> Self {
        ModelVariant {
            panels: 120,
            spacing: Spacing::Cosine,
            core: 0.1,
            wake: Wake::Chord,
        }
    }
    /// A one-line description for tables: wake, core and strips.
    pub fn label(&self) -> String {
        let spacing = match self.spacing {
            Spacing::Uniform => "uniform",
            Spacing::Cosine => "cosine",
            Spacing::CosineMidspan => "cosine-midspan",
        };
        let wake = match self.wake {
            Wake::Chord => "chord wake",
            Wake::Freestream => "freestream wake",
            Wake::Rollup => "rolled-up wake",
        };
        if self.core > 0.0 {
            format!("{wake}, core {} c, N = {} {spacing}", self.core, self.panels)
        } else {
            format!("{wake}, singular, N = {} {spacing}", self.panels)
        }
    }
}

/// The three-wing V of Figs 2–6 and Table 1: AR 10 rectangular wings,
/// trailers at Δx (trailing edge to leading edge, so quarter chords Δx + 1
/// apart), ±Δy, Δz.
pub fn three_wings(m: ModelVariant, alpha_deg: f64, dx: f64, dy: f64, dz: f64, ground: Option<f64>) -> Scene {
    let wing = |id: &str, p: [f64; 3]| {
        let mut s = SurfaceSpec::rectangular(id, 10.0, 1.0, m.panels);
        s.spacing = m.spacing;
        s.alpha_deg = alpha_deg;
        s.position = p;
        s
    };
    Scene {
        wake: m.wake,
        rollup: Default::default(),
        core_radius: m.core,
        core_model: Default::default(),
        ground_height: ground,
        trim: Trim::ConstantLift,
        trim_rotation: Default::default(),
        near_field: Default::default(),
        leader: None,
        surfaces: vec![
            wing("lead", [0.0; 3]),
            wing("left", [dx + 1.0, -dy, dz]),
            wing("right", [dx + 1.0, dy, dz]),
        ],
    }
}

/// One row of Table 1 for one model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table1Row {
    /// The leader's incidence α₁, degrees.
    pub alpha_deg: f64,
    /// Gap from the leader's trailing edge to the trailers' leading edges,
    /// root chords.
    pub dx: f64,
    /// The model's [`ModelVariant::label`].
    pub model: String,
    /// The trailers' Δz of least trailer drag, root chords.
    pub dz_opt: f64,
    /// A trailer's drag ratio `C_D/C_D,s` there.
    pub trailer_ratio: f64,
    /// The formation's `Σ D / Σ D_s` there.
    pub total_ratio: f64,
    /// The paper's Δz_opt.
    pub paper_dz_opt: f64,
    /// The paper's least trailer ratio.
    pub paper_ratio: f64,
    /// `−(Δx + 1) tan α₁`: where the leader's chord-wake legs are at the
    /// trailers' quarter chord.
    pub wake_dz: f64,
}

/// The paper's Table 1: (α₁, Δx, Δz_opt, [C_D/C_D,s]_min).
pub const TABLE1: [(f64, f64, f64, f64); 4] = [
    (5.0, 30.0, -2.41, 0.27),
    (5.0, 3.0, -0.32, 0.45),
    (1.0, 30.0, -0.48, 0.27),
    (1.0, 3.0, 0.0, 0.40),
];

/// `(trailer ratio, total ratio)` at Δz.
fn ratios(m: ModelVariant, alpha: f64, dx: f64, dz: f64) -> Result<(f64, f64), SolveError> {
    let r = solve(&three_wings(m, alpha, dx, 5.0, dz, None))?;
    Ok((
        r.surfaces[1].cd_ratio.unwrap_or(f64::NAN),
        r.total_cd_ratio.unwrap_or(f64::NAN),
    ))
}

/// The minimum of the trailer's ratio over Δz ∈ [lo, hi] on a grid of
/// `step`, refined by a parabola through the best point and its neighbours.
pub fn scan_min(
    m: ModelVariant,
    alpha: f64,
    dx: f64,
    lo: f64,
    hi: f64,
    step: f64,
) -> Result<(f64, f64, f64), SolveError> {
    let n = ((hi - lo) / step).round() as usize;
    let grid: Vec<f64> = (0..=n).map(|k| lo + step * k as f64).collect();
    let values: Vec<(f64, f64)> = grid
        .par_iter()
        .map(|&dz| ratios(m, alpha, dx, dz))
        .collect::<Result<_, _>>()?;
    let k = (0..values.len())
        .min_by(|&a, &b| values[a].0.total_cmp(&values[b].0))
        .unwrap_or(0);
    let mut dz = grid[k];
    if k > 0 && k + 1 < grid.len() {
        let (a, b, c) = (values[k - 1].0, values[k].0, values[k + 1].0);
        let curvature = a - 2.0 * b + c;
        if curvature > 0.0 {
            dz += 0.5 * step * (a - c) / curvature;
        }
    }
    let (t, total) = ratios(m, alpha, dx, dz)?;
    Ok((dz, t, total))
}

/// Table 1 for each model.
pub fn table1(models: &[ModelVariant], step: f64) -> Result<Vec<Table1Row>, SolveError> {
    let mut rows = Vec::new();
    for &(alpha, dx, paper_dz, paper_ratio) in &TABLE1 {
        let wake_dz = -(dx + 1.0) * alpha.to_radians().tan();
        for &m in models {
            let (dz_opt, trailer_ratio, total_ratio) = scan_min(m, alpha, dx, wake_dz - 1.5, wake_dz + 1.5, step)?;
            rows.push(Table1Row {
                alpha_deg: alpha,
                dx,
                model: m.label(),
                dz_opt,
                trailer_ratio,
                total_ratio,
                paper_dz_opt: paper_dz,
                paper_ratio,
                wake_dz,
            });
        }
    }
    Ok(rows)
}

/// A Table 1 case optimised with Δy free as well: each trailer its own
/// drag, by the advice's SQP on its cored model, from the paper's Δy = 5 in
/// the wake plane.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FreeOptimum {
    /// The leader's incidence α₁, degrees.
    pub alpha_deg: f64,
    /// Gap from the leader's trailing edge to the trailers' leading edges,
    /// root chords.
    pub dx: f64,
    /// The starboard trailer's recommended Δy, root chords.
    pub dy: f64,
    /// Its recommended Δz, root chords.
    pub dz: f64,
    /// Its drag ratio `C_D/C_D,s` there, in the advice's cored model.
    pub ratio: f64,
    /// The paper's least trailer ratio (with Δy = 5 held).
    pub paper_ratio: f64,
}

/// [`FreeOptimum`] for every Table 1 case, `panels` cosine strips a wing, the
/// optimiser's trim turning `trim_rotation`.
pub fn table1_free(panels: usize, trim_rotation: TrimRotation) -> Result<Vec<FreeOptimum>, crate::advice::AdviceError> {
    use crate::advice::advise;
    use crate::advice::settings::{AdviceSettings, Objective};
    let settings = AdviceSettings {
        objective: Objective::Own,
        trust_radius: 0.8,
        dz_range: [-0.6, 0.3],
        trim_rotation,
        ..Default::default()
    }
    .validated()?;
    let m = ModelVariant {
        panels,
        spacing: Spacing::Cosine,
        core: 0.0,
        wake: Wake::Chord,
    };
    TABLE1
        .iter()
        .map(|&(alpha, dx, _, paper_ratio)| {
            let wake_dz = -(dx + 1.0) * alpha.to_radians().tan();
            let a = advise(&three_wings(m, alpha, dx, 5.0, wake_dz, None), &settings)?;
            let t = &a.trailers[1];
            Ok(FreeOptimum {
                alpha_deg: alpha,
                dx,
                dy: t.recommended[0],
                dz: t.recommended[1],
                ratio: t.cd_ratio_recommended,
                paper_ratio,
            })
        })
        .collect()
}

/// Fig. 11's leader incidence α₁, degrees.
pub const FIG11_ALPHA_DEG: f64 = 5.0;
/// Fig. 11's Δx, root chords (trailing edge to leading edge).
pub const FIG11_DX: f64 = 30.0;

/// Fig. 11: the formation total of the three-wing V (Δx = [`FIG11_DX`],
/// Δy = 5, Δz = 0, α₁ = [`FIG11_ALPHA_DEG`]) against the height `h₁` (root
/// chords; `None` = ∞).
pub fn fig11(m: ModelVariant, heights: &[Option<f64>]) -> Result<Vec<(Option<f64>, f64)>, SolveError> {
    heights
        .par_iter()
        .map(|&h| {
            Ok((
                h,
                solve(&three_wings(m, FIG11_ALPHA_DEG, FIG11_DX, 5.0, 0.0, h))?
                    .total_cd_ratio
                    .unwrap_or(f64::NAN),
            ))
        })
        .collect()
}

/// Fig. 16: a cambered AR 10 wing at α = −1° and −5°, whose out-of-ground
/// C_L are the paper's −0.578 and −0.914 when its zero-lift angle is 5.84°
/// (this lattice's C_Lα, 4.84 /rad, fits both), against the height of its
/// quarter chord (chords): `C_L(h)/C_L(OGE)` for each α.
pub fn fig16(heights: &[f64]) -> Result<Vec<(f64, f64, f64)>, SolveError> {
    let [o1, o5] = fig16_oge()?;
    let [(a1, _), (a5, _)] = FIG16_PAPER_OGE;
    heights
        .par_iter()
        .map(|&h| Ok((h, fig16_cl(a1, Some(h))? / o1, fig16_cl(a5, Some(h))? / o5)))
        .collect()
}

/// The paper's out-of-ground C_L of the Fig. 16 wing: (α, C_L) at the two
/// incidences of [`fig16`].
pub const FIG16_PAPER_OGE: [(f64, f64); 2] = [(-1.0, -0.578), (-5.0, -0.914)];

/// This lattice's out-of-ground C_L of the Fig. 16 wing at the incidences
/// of [`FIG16_PAPER_OGE`]: what its zero-lift angle was chosen to match.
pub fn fig16_oge() -> Result<[f64; 2], SolveError> {
    Ok([
        fig16_cl(FIG16_PAPER_OGE[0].0, None)?,
        fig16_cl(FIG16_PAPER_OGE[1].0, None)?,
    ])
}

/// C_L of the Fig. 16 wing at `alpha` (degrees), its quarter chord `h`
/// chords above the ground (`None`: out of ground effect).
fn fig16_cl(alpha: f64, h: Option<f64>) -> Result<f64, SolveError> {
    let mut w = SurfaceSpec::rectangular("wing", 10.0, 1.0, 120);
    w.alpha_deg = alpha;
    w.zero_lift_alpha_deg = FIG16_ZERO_LIFT_DEG;
    Ok(solve(&alone(w, h))?.surfaces[0].cl)
}

/// One surface flying at its own incidence, chord wake, singular vortex.
fn alone(w: SurfaceSpec, ground_height: Option<f64>) -> Scene {
    Scene {
        wake: Wake::Chord,
        rollup: Default::default(),
        core_radius: 0.0,
        core_model: Default::default(),
        ground_height,
        trim: Trim::None,
        trim_rotation: Default::default(),
        near_field: Default::default(),
        leader: None,
        surfaces: vec![w],
    }
}

/// Zero-lift angle of the Fig. 16 wing, degrees (see [`fig16`]).
pub const FIG16_ZERO_LIFT_DEG: f64 = 5.84;

/// Fig. 7: C_L of the AR 2 delta against α, beside the potential term of
/// Polhamus' theory `K_p sin α cos² α` with `K_p` from the Helmbold–DATCOM
/// lift slope `2πA/(2 + √(A²(1 + tan² Λ_c/2) + 4))` (2.30 /rad here).
pub fn fig7(alphas: &[f64]) -> Result<Vec<(f64, f64, f64)>, SolveError> {
    let kp = {
        let a: f64 = 2.0;
        let tan_half: f64 = 1.0;
        2.0 * std::f64::consts::PI * a / (2.0 + (a * a * (1.0 + tan_half * tan_half) + 4.0).sqrt())
    };
    alphas
        .par_iter()
        .map(|&alpha| {
            let mut w = SurfaceSpec::rectangular("delta", 2.0, 2.0, 60);
            w.taper = 0.0;
            w.sweep_deg = 1.5f64.atan().to_degrees();
            w.alpha_deg = alpha;
            let a = alpha.to_radians();
            Ok((
                alpha,
                solve(&alone(w, None))?.surfaces[0].cl,
                kp * a.sin() * a.cos().powi(2),
            ))
        })
        .collect()
}
