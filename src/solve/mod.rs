//! Solving a scene: boundary conditions, constant-lift trim, loads, and the
//! drag ratio to each aircraft flying alone.
//!
//! **Drag ratio.** As in the paper, `C_D/C_D,s` compares an aircraft's
//! induced drag in the formation with that of the *same aircraft alone, out
//! of ground effect, at the same lift coefficient* (its incidence re-trimmed
//! for that lift). A surface's ratio compares it with itself in that solo
//! flight. The formation total is `Σ D / Σ D_s` over the aircraft.

pub(crate) mod assembly;
pub(crate) mod field;
pub(crate) mod forces;
pub(crate) mod frame;
pub(crate) mod kink;
pub(crate) mod linear;
pub(crate) mod model;
pub(crate) mod self_block;
pub(crate) mod sensitivity;
pub(crate) mod target;
pub(crate) mod trefftz;
pub(crate) mod trim;
pub(crate) mod trim_rotation;

use std::collections::HashMap;

use serde::Serialize;

use crate::geometry::lattice::Wake;
use crate::geometry::spec::SurfaceSpec;
use crate::scene::{Scene, SceneError, Trim};
pub use field::{FlowSample, flow};
pub use forces::SurfaceLoads;
pub use linear::LinearError;
use linear::Method;
pub use model::{Evaluation, Formation};
pub use target::Target;
use trim::trim;
pub use trim::{TRIM_TOLERANCE, Trimmed};
pub use trim_rotation::TrimRotation;

/// A scene that could not be solved.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum SolveError {
    /// The scene is not valid (checked again before every solve).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The boundary conditions have no unique solution.
    #[error(transparent)]
    Linear(#[from] LinearError),
    /// A surface's lattice, placed for the trim rotations evaluated, has a
    /// node, trailing-edge point or control point at or below the ground
    /// plane.
    #[error("surface `{surface}` reaches {depth:.3e} below the ground plane")]
    BelowGround {
        /// The surface's id.
        surface: String,
        /// How far its lowest point is below the ground, scene length unit.
        depth: f64,
    },
    /// A surface's lowest point comes closer to the ground than a
    /// thousandth of its root chord: closer, its images' influence nearly
    /// cancels its own and the system loses its condition.
    #[error("surface `{surface}` comes within {gap:.3e} of the ground plane, closer than a thousandth of its chord")]
    AtTheGround {
        /// The surface's id.
        surface: String,
        /// Height of its lowest point above the ground, scene length unit.
        gap: f64,
    },
    /// The Jacobian of the trimmed aircraft's lift coefficients in their
    /// trim rotations is singular: the trim's Newton step (or the
    /// derivatives through the trim) cannot be solved for.
    #[error("the trim Jacobian is singular: some aircraft's lift does not depend on its incidence")]
    TrimSingular,
    /// A trimmed aircraft's main surface would pass ±45° of incidence on
    /// the way to its lift coefficient.
    #[error("aircraft `{aircraft}` would need an incidence of {alpha_deg:.1}° to reach its lift coefficient")]
    TrimOutOfRange {
        /// The aircraft's id.
        aircraft: String,
        /// The incidence its main surface's root chord would reach at the
        /// trim's next step, degrees.
        alpha_deg: f64,
    },
    /// A roll-trimmed aircraft's ailerons would pass ±30° on the way to
    /// holding its wings level.
    #[error("aircraft `{aircraft}` would need an aileron deflection of {aileron_deg:.1}° to hold its wings level")]
    AileronOutOfRange {
        /// The aircraft's id.
        aircraft: String,
        /// The deflection the trim's next step would reach, degrees.
        aileron_deg: f64,
    },
    /// The trim reached its limit of evaluations before every lift
    /// coefficient met its target within the tolerance.
    #[error("trim did not converge in {iterations} evaluations (lift-coefficient error {residual:.2e})")]
    TrimNotConverged {
        /// Full evaluations used.
        iterations: usize,
        /// Largest lift-coefficient error left.
        residual: f64,
    },
}

/// Results for one surface. Coefficients on the surface's reference area;
/// forces in the formation frame (drag along `x`, lift along `z`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SurfaceResult {
    /// The surface's id.
    pub id: String,
    /// The id of the aircraft it belongs to.
    pub aircraft: String,
    /// Incidence after trim, degrees.
    pub alpha_deg: f64,
    /// Lift coefficient (the force along `z`, normal to the free stream).
    pub cl: f64,
    /// Near-field induced drag coefficient.
    pub cdi: f64,
    /// Trefftz-plane induced drag coefficient: the surface's strips with
    /// the wash of every wake (AVL's strip sum). The surfaces' figures add
    /// up to the formation's, but split it between staggered surfaces as
    /// the far field does, not as the near field does (Munk's stagger
    /// theorem), so only a surface alone or the total compares with `cdi`.
    pub cdi_trefftz: f64,
    /// For a surface whose quarter-chord line bends (dihedral, sweep, a V,
    /// sections), how far its own near-field drag (its own vortices on it)
    /// departs from its own Trefftz-plane figure, as a fraction: the kink
    /// artefact of the near field (see docs/model.md, "Drag figures").
    /// Absent for a straight surface. Beyond 1 % a warning says so.
    pub kink_excess: Option<f64>,
    /// Side-force coefficient (positive to starboard).
    pub cy: f64,
    /// Rolling-moment coefficient about the aircraft's pivot, on the
    /// surface's area and span, positive starboard wing down.
    pub cl_roll: f64,
    /// Induced drag coefficient of this surface in its aircraft's solo
    /// flight (alone, out of ground effect, same lift coefficient).
    pub cd_solo: Option<f64>,
    /// `cdi / cd_solo`; absent without a solo flight (the aircraft carries
    /// no lift, or cannot reach its lift alone: a warning says which).
    pub cd_ratio: Option<f64>,
    /// `y` of each strip's station (its force point), formation frame.
    #[serde(skip)]
    pub station_y: Vec<f64>,
    /// Circulation of each strip (length units, V∞ = 1).
    #[serde(skip)]
    pub gamma: Vec<f64>,
    /// Span loading `c·c_l / (C_L·c̄) = b Γ / ∫Γ ds`, whose mean is 1.
    #[serde(skip)]
    pub loading: Vec<f64>,
}

/// Results for one aircraft: its surfaces summed, coefficients on its main
/// surface's reference area and span.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AircraftResult {
    /// The aircraft's id.
    pub id: String,
    /// Lift coefficient, its surfaces' lift summed.
    pub cl: f64,
    /// Near-field induced drag coefficient, its surfaces' drag summed.
    pub cdi: f64,
    /// Rolling-moment coefficient about its pivot, positive starboard wing
    /// down.
    pub cl_roll: f64,
    /// Aileron deflection the trim holds it level with, degrees, positive
    /// starboard trailing edge down (0 unless `trim: lift_and_roll`).
    pub aileron_deg: f64,
    /// Induced drag coefficient of the aircraft alone, out of ground
    /// effect, at the same lift coefficient (absent as [`Self::cd_ratio`]).
    pub cd_solo: Option<f64>,
    /// The paper's drag ratio `C_D/C_D,s`, `cdi / cd_solo`; absent without
    /// a solo flight (no lift, or a lift it cannot reach alone).
    pub cd_ratio: Option<f64>,
    /// Total drag coefficient from its drag polar, `C_D0 + k·C_L² + C_Di`
    /// (absent without a `cd0`).
    pub cd_total: Option<f64>,
    /// The same alone, out of ground effect, at the same lift: `C_D0 +
    /// k·C_L² + cd_solo`.
    pub cd_total_solo: Option<f64>,
    /// `cd_total / cd_total_solo`: at one speed thrust balances drag, so
    /// with a thrust-specific fuel consumption that does not change in the
    /// formation this is also its fuel-flow ratio (the saving is one less
    /// it). The ailerons' profile drag, engine and compressibility effects
    /// are left out.
    pub total_drag_ratio: Option<f64>,
}

/// The answer for a scene.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Solution {
    /// Every surface, in the scene's order.
    pub surfaces: Vec<SurfaceResult>,
    /// Every aircraft, in the order of their first surfaces in the scene.
    pub aircraft: Vec<AircraftResult>,
    /// `Σ D / Σ D_s` over the aircraft (absent when one has no solo
    /// flight).
    pub total_cd_ratio: Option<f64>,
    /// The formation's total-drag (fuel-flow) ratio, `Σ D_total / Σ
    /// D_total,s` over the aircraft (absent unless every aircraft has a
    /// drag polar and a solo flight).
    pub total_drag_ratio: Option<f64>,
    /// Near-field induced drag of the formation, `D/(q S_lead)`.
    pub total_cdi: f64,
    /// Trefftz-plane induced drag of the formation, `D/(q S_lead)`: the
    /// far-field check of `total_cdi`, as AVL's `CDff` (traces projected
    /// along the legs, normal wash at the stations). With the `rollup` wake
    /// it is of the flat sheet that rolls up (traces at the trailing
    /// edges): the far field of the loading shed, which a trailer's near
    /// field in a rolled-up vortex does not see, so no check then.
    pub total_cdi_trefftz: f64,
    /// Full evaluations the trim needed.
    pub trim_iterations: usize,
    /// How the linear system was solved: `single LU`, `block
    /// Gauss-Seidel, N sweeps` or `dense LU`.
    pub solver: String,
    /// Things the user should know about this result: aircraft without a
    /// drag ratio and why, a `chord` wake that crosses the ground upstream
    /// of another surface.
    pub warnings: Vec<String>,
}

/// Validates a scene, builds it and trims it: the formation and its
/// trimmed evaluation, for callers that want more than [`solve`] reports
/// (the flow field, the circulations).
pub fn trimmed(scene: &Scene) -> Result<(Formation, Trimmed), SolveError> {
    let f = Formation::new(&scene.clone().validated()?);
    let targets = targets(scene, &f);
    let t = trim(&f, &targets)?;
    Ok((f, t))
}

/// Solves a scene: validates it, trims it as [`Scene::trim`] says, and
/// gives every surface's and aircraft's coefficients with its drag ratio to
/// its solo flight (see the module's head), the formation's totals and the
/// warnings.
pub fn solve(scene: &Scene) -> Result<Solution, SolveError> {
    let (f, t) = trimmed(scene)?;
    solution(scene, &f, &t, FarField::Checked)
}

/// Whether a solution carries the far-field cross-checks: each surface's
/// Trefftz-plane drag and, from it, the kink check and its warnings (a
/// pass over every station and trace: about a tenth of a 20 × 40 node
/// cycle's CPU in a profile, before the pass ran on both cores).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FarField {
    /// Computed: what is published or printed.
    Checked,
    /// Left out (`cdi_trefftz` and `total_cdi_trefftz` NaN, no
    /// `kink_excess`): a solution of which only the ratios are read.
    Skipped,
}

/// The solution of a scene from its formation `f` trimmed to `t` (as
/// [`trimmed`] gives, or a trim warm-started from a nearby one): the
/// results of [`solve`], with the solo flights for the drag ratios, and the
/// far-field checks as `far` says.
pub(crate) fn solution(scene: &Scene, f: &Formation, t: &Trimmed, far: FarField) -> Result<Solution, SolveError> {
    let mut solo = SoloCache::default();
    let cl = f.aircraft_cl(&t.eval);
    // A trimmed aircraft flies alone at its target, which its trim met to
    // `TRIM_TOLERANCE`: aircraft of one shape trimmed to one lift then share
    // one solo flight.
    let solo_cl: Vec<f64> = targets(scene, f)
        .iter()
        .zip(&cl)
        .map(|(target, &own)| match *target {
            Target::Fixed(c) => c,
            Target::Leader => cl[f.leader],
            Target::Free => own,
        })
        .collect();
    let mut notes = Vec::new();
    let mut solo_of: Vec<Option<SoloFlight>> = Vec::new();
    for (a, &cl) in solo_cl.iter().enumerate() {
        if cl.abs() < SOLO_MIN_CL {
            notes.push(format!(
                "no drag ratio for `{}`: it carries no lift (C_L = {cl:.1e}), and a drag ratio compares drags at one lift",
                f.aircraft_ids[a]
            ));
        }
        // A lift the aircraft cannot reach alone (deep in ground effect, say)
        // leaves it without a drag ratio, and says why.
        solo_of.push(match solo.get(scene, f, a, cl) {
            Ok(flight) => flight,
            Err(
                e @ (SolveError::TrimOutOfRange { .. }
                | SolveError::AileronOutOfRange { .. }
                | SolveError::TrimNotConverged { .. }
                | SolveError::TrimSingular),
            ) => {
                let id = &f.aircraft_ids[a];
                notes.push(format!(
                    "no drag ratio for `{id}`: alone out of ground effect at C_L = {cl:.4}, {e}"
                ));
                None
            }
            Err(e) => return Err(e),
        });
    }
    let mut solution = assemble_solution(scene, f, t, (&cl, &solo_of), far);
    solution.warnings.extend(notes);
    Ok(solution)
}

/// Below this lift coefficient an aircraft has no solo flight to compare
/// with, and so no drag ratio.
const SOLO_MIN_CL: f64 = 1e-9;

/// What each aircraft of `f` is trimmed to under the scene's trim.
pub fn targets(scene: &Scene, f: &Formation) -> Vec<Target> {
    target::of(scene.trim, &f.main_cl_targets(), f.leader)
}

/// An aircraft flying alone out of ground effect at a lift coefficient.
#[derive(Clone, Debug)]
struct SoloFlight {
    /// Drag `D/(ρV²)` of each of its surfaces, in its surfaces' order.
    surface_drag: Vec<f64>,
}

/// Solo flights already computed, keyed by the aircraft's shape and lift.
#[derive(Default)]
struct SoloCache(HashMap<String, Option<SoloFlight>>);

impl SoloCache {
    fn get(&mut self, scene: &Scene, f: &Formation, a: usize, cl: f64) -> Result<Option<SoloFlight>, SolveError> {
        if cl.abs() < SOLO_MIN_CL {
            return Ok(None);
        }
        let pivot = f.pivot(a);
        let surfaces: Vec<_> = f
            .surfaces_of(a)
            .map(|s| {
                let mut spec = f.specs[s].clone();
                spec.position = std::array::from_fn(|d| spec.position[d] - pivot[d]);
                spec.cl_target = None;
                spec
            })
            .collect();
        // The shape, not the names: aircraft alike share their flight.
        let shapes: Vec<_> = surfaces
            .iter()
            .map(|s| SurfaceSpec {
                id: String::new(),
                aircraft: None,
                ..s.clone()
            })
            .collect();
        let key = format!(
            "{:?}|{:?}|{}|{:?}|{:?}",
            shapes,
            scene.wake,
            scene.core_radius,
            scene.core_model,
            cl.to_bits()
        );
        if let Some(hit) = self.0.get(&key) {
            return Ok(hit.clone());
        }
        let mut surfaces = surfaces;
        surfaces[0].cl_target = Some(cl);
        let alone = Scene {
            ground_height: None,
            trim: Trim::ConstantLift,
            leader: None,
            surfaces,
            ..scene.clone()
        };
        let fa = Formation::new(&alone.validated()?);
        let t = trim(&fa, &[Target::Fixed(cl)])?;
        let flight = Some(SoloFlight {
            surface_drag: t.eval.loads.iter().map(|l| l.force[0]).collect(),
        });
        self.0.insert(key, flight.clone());
        Ok(flight)
    }
}

fn ratio(d: f64, ds: f64) -> Option<f64> {
    (ds.abs() > 0.0).then(|| d / ds)
}

fn assemble_solution(
    scene: &Scene,
    f: &Formation,
    t: &Trimmed,
    (cl, solo): (&[f64], &[Option<SoloFlight>]),
    far: FarField,
) -> Solution {
    let (e, delta) = (&t.eval, &t.delta);
    let checked = (far == FarField::Checked).then(|| {
        let trefftz = trefftz::trefftz_drag(&e.system, &e.lattices, &e.gamma);
        let kinks = kink::kink_excess(&e.system, &e.lattices, &e.gamma, &trefftz);
        (trefftz, kinks)
    });
    let mut surfaces = Vec::new();
    for (s, spec) in f.specs.iter().enumerate() {
        let a = f.aircraft_of[s];
        let (area, span) = (f.area(s), f.span(s));
        let l = &e.loads[s];
        let lat = &e.lattices[s];
        let off = e.system.offsets[s];
        let gamma = e.gamma[off..off + lat.len()].to_vec();
        let widths: Vec<f64> = lat.bound.iter().map(|b| b[1].hypot(b[2])).collect();
        let integral: f64 = gamma.iter().zip(&widths).map(|(g, w)| g * w).sum();
        let rank = f.surfaces_of(a).position(|x| x == s).unwrap_or(0);
        let cd_solo = solo[a].as_ref().map(|fl| 2.0 * fl.surface_drag[rank] / area);
        let cdi = 2.0 * l.force[0] / area;
        surfaces.push(SurfaceResult {
            id: spec.id.clone(),
            aircraft: f.aircraft_ids[a].clone(),
            alpha_deg: spec.alpha_deg + delta[a].to_degrees(),
            cl: 2.0 * l.force[2] / area,
            cdi,
            cdi_trefftz: checked.as_ref().map_or(f64::NAN, |(tr, _)| 2.0 * tr.surface[s] / area),
            kink_excess: checked.as_ref().and_then(|(_, k)| k[s]),
            cy: 2.0 * l.force[1] / area,
            cl_roll: f.roll_coefficient(s, l.moment[0]),
            cd_solo,
            cd_ratio: cd_solo.and_then(|ds| ratio(cdi, ds)),
            station_y: lat.stations.y.clone(),
            loading: gamma.iter().map(|g| g * span / integral).collect(),
            gamma,
        });
    }
    let drag = f.aircraft_drag(e);
    let roll = f.aircraft_roll(e);
    let aircraft: Vec<AircraftResult> = (0..f.aircraft_count())
        .map(|a| {
            let area = f.area(f.aircraft_main[a]);
            let ds = solo[a].as_ref().map(|fl| fl.surface_drag.iter().sum::<f64>());
            let main = &f.specs[f.aircraft_main[a]];
            let (cdi, cd_solo) = (2.0 * drag[a] / area, ds.map(|d| 2.0 * d / area));
            let viscous = main.cd0.map(|cd0| cd0 + main.k_viscous * cl[a] * cl[a]);
            let cd_total_solo = viscous.zip(cd_solo).map(|(v, s)| v + s);
            AircraftResult {
                id: f.aircraft_ids[a].clone(),
                cl: cl[a],
                cdi,
                cl_roll: roll[a],
                aileron_deg: f.aileron(delta, a).to_degrees(),
                cd_solo,
                cd_ratio: ds.and_then(|d| ratio(drag[a], d)),
                cd_total: viscous.map(|v| v + cdi),
                cd_total_solo,
                total_drag_ratio: viscous.zip(cd_total_solo).and_then(|(v, s)| ratio(v + cdi, s)),
            }
        })
        .collect();
    let solo_total: Option<f64> = solo
        .iter()
        .map(|s| s.as_ref().map(|fl| fl.surface_drag.iter().sum::<f64>()))
        .sum();
    let total_drag: f64 = drag.iter().sum();
    // Drags `D/(q)` (coefficient times area), summed over the aircraft.
    let polar_sums = aircraft.iter().enumerate().try_fold((0.0, 0.0), |(d, ds), (a, r)| {
        let area = f.area(f.aircraft_main[a]);
        Some((d + r.cd_total? * area, ds + r.cd_total_solo? * area))
    });
    let lead_area = f.area(f.aircraft_main[f.leader]);
    let mut warnings = warnings(scene, f, e);
    warnings.extend(kink_warnings(&surfaces));
    Solution {
        surfaces,
        aircraft,
        total_cd_ratio: solo_total.and_then(|d| ratio(total_drag, d)),
        total_drag_ratio: polar_sums.and_then(|(d, ds)| ratio(d, ds)),
        total_cdi: 2.0 * total_drag / lead_area,
        total_cdi_trefftz: checked
            .as_ref()
            .map_or(f64::NAN, |(tr, _)| 2.0 * tr.total() / lead_area),
        trim_iterations: t.iterations,
        solver: match e.solver.method() {
            Method::Single => "single LU".into(),
            Method::BlockGaussSeidel { sweeps } => format!("block Gauss-Seidel, {sweeps} sweeps"),
            Method::Dense => "dense LU".into(),
        },
        warnings,
    }
}

/// A kinked surface whose own near field departs from its own far field by
/// more than [`kink::KINK_TOLERANCE`].
fn kink_warnings(surfaces: &[SurfaceResult]) -> Vec<String> {
    surfaces
        .iter()
        .filter_map(|s| {
            let x = s.kink_excess.filter(|x| x.abs() > kink::KINK_TOLERANCE)?;
            let (size, way) = (100.0 * x.abs(), if x > 0.0 { "above" } else { "below" });
            Some(format!(
                "surface `{}` is kinked (sweep, dihedral or sections), and its own near-field induced drag is {size:.1} % {way} its own Trefftz-plane figure (docs/model.md, \"Drag figures\"): trust the Trefftz figure for its drag",
                s.id
            ))
        })
        .collect()
}

/// A `chord` wake that descends into the ground upstream of another surface.
fn warnings(scene: &Scene, f: &Formation, e: &Evaluation) -> Vec<String> {
    let mut out = Vec::new();
    let (Some(zg), Wake::Chord) = (f.ground_z, scene.wake) else {
        return out;
    };
    for (s, l) in e.lattices.iter().enumerate() {
        let d = l.chord_dir;
        if d[2] >= 0.0 {
            continue;
        }
        let x_cross = (0..l.nodes.len())
            .map(|k| l.nodes.x[k] + (l.nodes.z[k] - zg) / -d[2] * d[0])
            .fold(f64::INFINITY, f64::min);
        for (t, other) in e.lattices.iter().enumerate() {
            if t != s && other.control.x.iter().any(|&x| x > x_cross) {
                out.push(format!(
                    "the chord wake of `{}` crosses the ground plane at x = {x_cross:.2}, upstream of `{}`: past that point its legs run below the ground and their images above it",
                    f.specs[s].id, f.specs[t].id
                ));
            }
        }
    }
    out
}
