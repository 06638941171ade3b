//! The three wakes (`chord`, `freestream`, `rollup`) compared where the
//! advice puts a trailer: a two-ship F-16-like pair against the flight
//! tests' region of savings, and the paper's five-wing V; and the rolled-up
//! wake's optimum height against the descent of the leader's pair as the
//! trailer drops back.
//!
//! **The F-16-like wing.** A trapezoid of the F-16's published wing data
//! (Lockheed Martin / USAF fact sheets; Nguyen et al., NASA TP-1538, 1979,
//! the wing of the F-16 simulation model): area 27.87 m² (300 ft²), span
//! 9.45 m without the tip launchers (aspect ratio 3.2), taper ratio 0.2275,
//! leading-edge sweep 40°. Hence a root chord of 4.81 m, a tip chord of
//! 1.09 m and a quarter-chord sweep of 32.7°. No strakes, no fuselage, no
//! camber (the NACA 64A204's is small), one chordwise panel: the lifting
//! line of the wing alone, as the vortex-lattice studies of the flight
//! tests modelled it. Both aircraft are trimmed to `C_L = 0.4` (cruise of
//! an F-16 of 11 t at Mach 0.6 and 7.6 km: 0.40).
//!
//! **The region of savings.** AFIT's flight test of two F-16s (Wagner,
//! Jacques, Blake and Pachter, AIAA 2002-4490, with the HASC95
//! vortex-lattice study trimmed in roll and yaw beside it): the best
//! position at 13.5 % span overlap in the vortex-lattice study, the savings
//! measured from 7.9 to 19.9 % overlap and from 3.2 to 7.3 % of the span
//! below the leader. The spacing was not given with those figures here;
//! the comparison is made at 2, 5 and 10 spans nose to nose.

use rayon::prelude::*;
use serde::Serialize;

use crate::advice::settings::{AdviceSettings, Objective};
use crate::advice::sweet_spot::{Check, SweetSpot, sweet_spots};
use crate::advice::{AdviceError, advise};
use crate::geometry::lattice::Wake;
use crate::geometry::spec::{Spacing, SurfaceSpec};
use crate::scene::Scene;
use crate::vortex::{MAX_DISTANCE, SPREITER_SACKS};

/// The F-16-like wing's span, m.
pub const F16_SPAN: f64 = 9.45;
/// Its area, m².
pub const F16_AREA: f64 = 27.87;
/// Its taper ratio.
pub const F16_TAPER: f64 = 0.2275;
/// Its leading-edge sweep, degrees.
pub const F16_LE_SWEEP_DEG: f64 = 40.0;
/// The lift coefficient both aircraft are trimmed to.
pub const F16_CL: f64 = 0.4;

/// The flight test's region of savings: tip overlap (fraction of the span)
/// and depth below the leader (fraction of the span), each `[from, to]`.
pub const FLIGHT_TEST_OVERLAP: [f64; 2] = [0.079, 0.199];
/// See [`FLIGHT_TEST_OVERLAP`].
pub const FLIGHT_TEST_BELOW: [f64; 2] = [0.032, 0.073];
/// The vortex-lattice study's best overlap.
pub const HASC95_OVERLAP: f64 = 0.135;

/// The F-16-like wing (see the module head), `panels` cosine strips, its
/// root quarter chord at `position`.
pub fn f16_wing(id: &str, panels: usize, position: [f64; 3]) -> SurfaceSpec {
    let root = 2.0 * F16_AREA / (F16_SPAN * (1.0 + F16_TAPER));
    let tan_le = F16_LE_SWEEP_DEG.to_radians().tan();
    // Quarter-chord sweep from the leading edge's: the quarter chord moves
    // aft by c/4 less at the tip than at the root.
    let tan_qc = tan_le - 0.25 * root * (1.0 - F16_TAPER) / (0.5 * F16_SPAN);
    let mut w = SurfaceSpec::rectangular(id, F16_SPAN, root, panels);
    w.taper = F16_TAPER;
    w.sweep_deg = tan_qc.atan().to_degrees();
    w.spacing = Spacing::Cosine;
    w.alpha_deg = 4.0;
    w.position = position;
    w
}

/// The sheets' core of the comparison on the F-16-like pair, in its root
/// chords (the advice's unit): 5 % of the span, the rolled-up pair's.
fn f16_core() -> f64 {
    0.05 * F16_SPAN / f16_wing("core", 2, [0.0; 3]).root_chord
}

/// Two F-16-like aircraft, the trailer `dx` spans behind (root quarter
/// chord to root quarter chord) at `(dy, dz)` spans, both trimmed to
/// [`F16_CL`], with the given wake.
pub fn f16_pair(wake: Wake, dx: f64, dy: f64, dz: f64) -> Scene {
    let b = F16_SPAN;
    let mut lead = f16_wing("lead", 40, [0.0; 3]);
    lead.cl_target = Some(F16_CL);
    Scene {
        wake,
        ..Scene::from_surfaces(vec![lead, f16_wing("wing", 40, [dx * b, dy * b, dz * b])])
    }
}

/// The advice's optimum of one trailer of a case with one wake, relative
/// to the aircraft ahead of it that is nearest in span.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WakeOptimum {
    /// The case and the trailer.
    pub case: String,
    /// The wake.
    pub wake: Wake,
    /// Streamwise spacing from the aircraft ahead, leader spans.
    pub dx: f64,
    /// The optimum's tip overlap with the aircraft ahead, fraction of the
    /// span: `(b − |Δy|)/b` for equal spans.
    pub overlap: f64,
    /// The optimum's height above the aircraft ahead, leader spans
    /// (negative below).
    pub dz: f64,
    /// The trailer's `C_D/C_D,s` there.
    pub ratio: f64,
}

/// The optimiser's settings for the comparison: each trailer its own drag,
/// Δy and Δz free, the cores of every model 5 % of the span (the rolled-up
/// pair's default).
pub(crate) fn own_settings(core_chords: f64) -> AdviceSettings {
    AdviceSettings {
        objective: Objective::Own,
        dy_range: [-2.5, 2.5],
        dz_range: [-1.0, 0.3],
        trust_radius: 0.3,
        core_radius: core_chords,
        ..Default::default()
    }
}

/// The advice flown until it stands: each round moves every trailer to
/// its recommendation (a round moves at most the trust radius), until none
/// moves by more than 1e-6 span, at most 40 rounds.
pub(crate) fn flown(
    scene: &Scene,
    settings: &crate::advice::settings::ValidSettings,
) -> Result<crate::advice::Advice, AdviceError> {
    let mut s = scene.clone();
    let b = s.surfaces[0].span;
    for _ in 0..40 {
        let a = advise(&s, settings)?;
        let still = (a.trailers.iter()).all(|t| t.correction.iter().all(|c| c.abs() <= 1e-6 * b));
        if still {
            return Ok(a);
        }
        for t in &a.trailers {
            for w in s.surfaces.iter_mut().filter(|w| w.aircraft_id() == t.id) {
                w.position[1] += t.correction[0];
                w.position[2] += t.correction[1];
            }
        }
    }
    advise(&s, settings)
}

/// The optimum of each trailer of `scene` with `wake`, started from
/// `scene`'s positions.
fn optima(case: &str, scene: &Scene, wake: Wake, core_chords: f64) -> Result<Vec<WakeOptimum>, AdviceError> {
    let s = Scene { wake, ..scene.clone() };
    let a = flown(&s, &own_settings(core_chords).validated()?)?;
    let b = s.surfaces[0].span;
    let x = |id: &str| s.main_surface(id).map_or(0.0, |w| w.position[0]);
    // Every aircraft where the advice puts it, relative to the leader.
    let placed: Vec<[f64; 3]> = std::iter::once([x(&a.leader), 0.0, 0.0])
        .chain((a.trailers.iter()).map(|t| [x(&t.id), t.recommended[0], t.recommended[1]]))
        .collect();
    Ok((a.trailers.iter().zip(&placed[1..]))
        .map(|(t, p)| {
            let ahead = (placed.iter().filter(|q| q[0] < p[0] - 0.5 * b))
                .min_by(|q, r| (p[1] - q[1]).abs().total_cmp(&(p[1] - r[1]).abs()))
                .copied()
                .unwrap_or([0.0; 3]);
            WakeOptimum {
                case: format!("{case}, {}", t.id),
                wake,
                dx: (p[0] - ahead[0]) / b,
                overlap: 1.0 - (p[1] - ahead[1]).abs() / b,
                dz: (p[2] - ahead[2]) / b,
                ratio: t.cd_ratio_recommended,
            }
        })
        .collect())
}

/// The three wakes on the F-16-like pair at 2, 5 and 10 spans.
pub fn f16_optima() -> Result<Vec<WakeOptimum>, AdviceError> {
    let core = f16_core();
    let jobs: Vec<(f64, Wake)> = [2.0, 5.0, 10.0]
        .into_iter()
        .flat_map(|dx| [Wake::Chord, Wake::Freestream, Wake::Rollup].map(|w| (dx, w)))
        .collect();
    let rows = (jobs.par_iter())
        .map(|&(dx, wake)| optima("F-16 pair", &f16_pair(wake, dx, 0.85, -0.05), wake, core))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(rows.into_iter().flatten().collect())
}

/// The F-16-like trailer's optimum `dx` spans behind in `wake` (its own
/// drag, flown until it stands) and its sweet spot there: the quadratic
/// model's ellipses keeping 90 % and 50 % of its saving. The optimum's
/// (Δy, Δz) in metres.
pub fn f16_sweet_spot(wake: Wake, dx: f64) -> Result<([f64; 2], SweetSpot), AdviceError> {
    let s = f16_pair(wake, dx, 0.86, -0.05);
    let settings = own_settings(f16_core()).validated()?;
    let a = flown(&s, &settings)?;
    let mut spots = sweet_spots(&s, &settings, &a, None, &[0.9, 0.5], Check::Ellipse)?;
    Ok((a.trailers[0].recommended, spots.remove(0)))
}

/// The paper's five-wing V (AR 10, span 10, Δx = 1.1 spans between rows,
/// α = 5°), the wings started at the paper's Δy = 5 per row, with each
/// wake; the cores 5 % of the span.
pub fn five_wing_optima() -> Result<Vec<WakeOptimum>, AdviceError> {
    let v = five_wing_v();
    let rows = ([Wake::Chord, Wake::Freestream, Wake::Rollup].par_iter())
        .map(|&wake| optima("five-wing V", &v, wake, 0.5))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(rows.into_iter().flatten().collect())
}

/// The five-wing V of [`five_wing_optima`], at its start.
pub fn five_wing_v() -> Scene {
    let wing = |id: &str, x: f64, y: f64| {
        let mut w = SurfaceSpec::rectangular(id, 10.0, 1.0, 40);
        w.spacing = Spacing::Cosine;
        w.alpha_deg = 5.0;
        w.position = [x, y, 0.0];
        w
    };
    Scene::from_surfaces(vec![
        wing("lead", 0.0, 0.0),
        wing("left1", 11.0, -8.5),
        wing("right1", 11.0, 8.5),
        wing("left2", 22.0, -17.0),
        wing("right2", 22.0, 17.0),
    ])
}

/// The leader's roll-up distance in `scene`, its spans: Spreiter and
/// Sacks's `0.28 · A/C_L`, the rolled-up wake's when the scene sets no
/// distance, with the leader's aspect ratio and its C_L alone in free air
/// (its design loading, by which its sheet rolls up).
pub fn rollup_spans(scene: &Scene) -> Result<f64, crate::SolveError> {
    let w = &scene.surfaces[0];
    let aspect = 2.0 * w.span / (w.root_chord * (1.0 + w.taper));
    let alone = Scene {
        wake: Wake::Freestream,
        ..Scene::from_surfaces(vec![w.clone()])
    };
    let cl = crate::solve::solve(&alone)?.surfaces[0].cl.abs();
    Ok((SPREITER_SACKS * aspect / cl).min(MAX_DISTANCE))
}

/// The rolled-up wake's optimum height as the trailer drops back: one row
/// per spacing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DescentRow {
    /// Streamwise spacing, leader spans.
    pub dx: f64,
    /// The optimum's tip overlap, fraction of the span.
    pub overlap: f64,
    /// The optimum's Δz, spans.
    pub dz: f64,
    /// The height of the leader's rolled-up vortex at the trailer's root
    /// quarter chord, relative to the leader's, spans.
    pub vortex_dz: f64,
    /// Elliptic lifting-line theory's: the leader's trailing-edge centroid
    /// height less `w = Γ₀/(2π b′)` times the distance behind it, with
    /// `Γ₀ = 2 C_L S/(π b)` and `b′ = (π/4) b`.
    pub theory_dz: f64,
    /// The trailer's `C_D/C_D,s` at its optimum.
    pub ratio: f64,
}

/// [`DescentRow`]s of the F-16-like pair with the rolled-up wake at the
/// spacings `dxs` (spans), each optimum started where the last one was.
pub fn descent(dxs: &[f64]) -> Result<Vec<DescentRow>, AdviceError> {
    use crate::solve::model::Formation;
    let b = F16_SPAN;
    let core = f16_core();
    let (mut dy, mut dz) = (0.85, -0.05);
    let mut rows = Vec::with_capacity(dxs.len());
    for &dx in dxs {
        let s = f16_pair(Wake::Rollup, dx, dy, dz);
        let a = flown(&s, &own_settings(core).validated()?)?;
        let t = &a.trailers[0];
        (dy, dz) = (t.recommended[0] / b, t.recommended[1] / b);
        let f = Formation::new(&s.validated().map_err(crate::SolveError::from)?);
        let x = dx * b;
        let v = f.rolled_vortices(0, x).map_err(AdviceError::from)?;
        let near = v.map(|v| v[1]).unwrap_or([x, 0.0, 0.0]);
        let start = f
            .rolled_vortices(0, 0.0)
            .map_err(AdviceError::from)?
            .map(|v| v[1])
            .unwrap_or(near);
        // Elliptic lifting-line theory: Γ₀ = 2 C_L S/(π b), b′ = π b/4.
        let w = 2.0 * F16_CL * F16_AREA
            / (std::f64::consts::PI * b)
            / (2.0 * std::f64::consts::PI * std::f64::consts::FRAC_PI_4 * b);
        rows.push(DescentRow {
            dx,
            overlap: 1.0 - dy,
            dz,
            vortex_dz: near[2] / b,
            theory_dz: (start[2] - w * (x - start[0])) / b,
            ratio: t.cd_ratio_recommended,
        });
    }
    Ok(rows)
}

/// The F-16-like pair's rolled-up optimum at 5 spans with each core
/// radius of the rolled-up pair in `cores` (spans): where the optimum is,
/// and what it saves, against the core.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CoreRow {
    /// The rolled-up pair's core radius, spans.
    pub core: f64,
    /// The optimum (relative to the leader).
    pub optimum: WakeOptimum,
    /// The trailer's rolling-moment coefficient there (not trimmed).
    pub roll: f64,
}

/// [`CoreRow`]s for `cores` (spans).
pub fn core_sensitivity(cores: &[f64]) -> Result<Vec<CoreRow>, AdviceError> {
    let core = f16_core();
    (cores.par_iter())
        .map(|&c| {
            let mut s = f16_pair(Wake::Rollup, 5.0, 0.86, -0.09);
            s.rollup.core = c;
            let a = flown(&s, &own_settings(core).validated()?)?;
            let t = &a.trailers[0];
            Ok(CoreRow {
                core: c,
                optimum: WakeOptimum {
                    case: "F-16 pair, wing".into(),
                    wake: Wake::Rollup,
                    dx: 5.0,
                    overlap: 1.0 - t.recommended[0] / F16_SPAN,
                    dz: t.recommended[1] / F16_SPAN,
                    ratio: t.cd_ratio_recommended,
                },
                roll: t.cl_roll_recommended,
            })
        })
        .collect()
}
