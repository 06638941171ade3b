//! A scene: the surfaces of a formation and the modelling choices, as read
//! from YAML. Unknown keys are rejected; [`Scene::validate`] checks values.
//! A scene file may also say what the optimiser may do (an `advice`
//! section, [`crate::scene_file::SceneFile`]); the scene itself knows
//! nothing of advice.
//!
//! What a scene may ask is bounded by what it means: YAML nested deeper
//! than [`MAX_YAML_DEPTH`] is refused before it is parsed (100 000 nested
//! sequences parsed in quadratic time), lengths lie in a physical range
//! (`geometry::spec`), the wings of a formation are resolved by at least
//! [`MIN_FORMATION_PANELS`] strips, and no two wings overlap.

use serde::{Deserialize, Serialize};

use crate::InvalidValue;
use crate::geometry::GeometryError;
use crate::geometry::lattice::Wake;
use crate::geometry::plan_box::PlanBox;
use crate::geometry::spec::{LENGTH_RANGE, MAX_POSITION, SurfaceSpec};
use crate::solve::trim_rotation::TrimRotation;
use crate::vortex::core::CoreKind;
use crate::vortex::rollup::RollupSettings;

/// Whether and how the surfaces' incidences are adjusted before the forces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Trim {
    /// Every surface flies at its own `alpha_deg`.
    None,
    /// The paper's condition: every aircraft but the leader is pitched so
    /// that its lift coefficient equals its `cl_target`, or the leader's.
    #[default]
    ConstantLift,
    /// As `constant_lift`, and each of those aircraft also holds its wings
    /// level: its ailerons (its first surface's `aileron_span`) turn
    /// antisymmetrically until its rolling moment is zero. A trailer in a
    /// leader's upwash gradient pays for that in induced drag, as a pilot
    /// does.
    LiftAndRoll,
}

/// Which vortices' wash the near-field forces (Kutta–Joukowski on each
/// bound vortex) take at a surface's bound vortices.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NearField {
    /// Every vortex's, the surface's own bound vortices included: the
    /// paper's eq. 3 and AVL's near field. On a kinked surface (dihedral,
    /// a V, a winglet) each half's bound vortex induces on the other a
    /// velocity along the chord that grows like 1/distance from the kink,
    /// which Kutta–Joukowski turns into a spurious force: the near-field
    /// lift and, at geometric incidence, the drag come out too high, by an
    /// amount that grows like log N (docs/model.md, "Drag figures").
    #[default]
    AllVortices,
    /// Classical lifting-line theory's force: the component along a
    /// surface's chord of the wash its own bound vortices induce at its
    /// bound vortices left out, every other wash kept (its trailing legs,
    /// the normal wash of its own bound vortices, which a swept wing
    /// needs, the other surfaces' vortices, the images). Without the kink
    /// artefact: against AVL's Trefftz plane a V or a wing with winglets
    /// then comes out as a flat wing does (docs/model.md, "Drag figures"). A
    /// straight surface is unchanged to the bit; the boundary condition is
    /// the same.
    LiftingLine,
}

/// The whole problem: surfaces plus modelling choices.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Where the horseshoes' trailing legs run (default: along the chord
    /// to the trailing edge, then along the free stream).
    #[serde(default)]
    pub wake: Wake,
    /// How a `rollup` wake rolls up: its distance and core (ignored by the
    /// other wakes).
    #[serde(default)]
    pub rollup: RollupSettings,
    /// Vortex core radius, in the scene's length unit (0: singular vortex,
    /// as in the paper). The core regularises what one surface's vortices
    /// (and every ground image) induce on another surface; a surface's own
    /// lattice stays singular, as in AVL, because a core wider than its
    /// strips would smear neighbouring horseshoes into one and leave the
    /// system singular.
    #[serde(default)]
    pub core_radius: f64,
    /// Velocity profile of the core.
    #[serde(default)]
    pub core_model: CoreKind,
    /// Height of the first surface's root quarter chord above a horizontal
    /// ground plane (the paper's `h₁`); absent: no ground.
    #[serde(default)]
    pub ground_height: Option<f64>,
    /// Whether the aircraft are trimmed before the forces (default: the
    /// paper's constant lift).
    #[serde(default)]
    pub trim: Trim,
    /// What a trim rotation turns: the lattice, or its normals only.
    #[serde(default)]
    pub trim_rotation: TrimRotation,
    /// Which vortices' wash the near-field forces take (default: every
    /// vortex's, the paper's).
    #[serde(default)]
    pub near_field: NearField,
    /// The aircraft whose lift the others match (default: the first
    /// surface's aircraft).
    #[serde(default)]
    pub leader: Option<String>,
    /// The lifting surfaces, the leader's first by default.
    pub surfaces: Vec<SurfaceSpec>,
}

/// `value` as a `T`; an error names its path, after `prefix`.
pub(crate) fn typed<T: serde::de::DeserializeOwned>(value: serde_norway::Value, prefix: &str) -> Result<T, SceneError> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let at = if path == "." {
            prefix.trim_end_matches('.').to_owned()
        } else {
            format!("{prefix}{path}")
        };
        let at = if at.is_empty() {
            String::new()
        } else {
            format!("{at}: ")
        };
        SceneError::Parse(format!("{at}{}", e.inner()))
    })
}

/// The deepest nesting a YAML document this project reads may have (a
/// scene, a parameters file, a bag's metadata: none needs more than 8).
pub const MAX_YAML_DEPTH: usize = 64;

/// Refuses YAML nested deeper than [`MAX_YAML_DEPTH`], before any parser
/// sees it: flow collections (`[`, `{`) are counted outside quotes and
/// comments; a block collection's depth is at most the column its content
/// starts at (each level indents by at least one column, a compact `- `
/// by two). The error names the line.
pub fn check_yaml_depth(text: &str) -> Result<(), String> {
    let mut flow = 0usize;
    let too_deep = |line: usize| {
        Err(format!(
            "line {line}: nested deeper than the {MAX_YAML_DEPTH} levels a document may have"
        ))
    };
    for (i, line) in text.lines().enumerate() {
        let rest = line.trim_start_matches([' ', '-', '?', ':']);
        if flow == 0 && line.len() - rest.len() > MAX_YAML_DEPTH {
            return too_deep(i + 1);
        }
        let mut quote = None;
        let mut prev = ' ';
        for c in rest.chars() {
            match (quote, c) {
                (Some(q), c) if c == q => quote = None,
                (Some(_), _) => {}
                (None, '\'' | '"') => quote = Some(c),
                (None, '#') if prev == ' ' || prev == '\t' => break,
                (None, '[' | '{') => {
                    flow += 1;
                    if flow > MAX_YAML_DEPTH {
                        return too_deep(i + 1);
                    }
                }
                (None, ']' | '}') => flow = flow.saturating_sub(1),
                _ => {}
            }
            prev = c;
        }
    }
    Ok(())
}

/// The fewest spanwise strips of each aircraft's main wing in a scene of
/// more than one aircraft (and of the node's `model.panels`): with fewer, a
/// trailer's drag ratio at 20 % tip overlap loses its sign or strays far
/// from 40 strips' (8 strips: −0.50 against 0.50). `tests/model/panel_floor.rs`
/// is the study that sets it.
pub const MIN_FORMATION_PANELS: usize = 12;

/// The smallest vertical gap between two wings that overlap in plan
/// view, in root chords of the smaller: closer, they are one wing through
/// another, which no lattice resolves.
pub const MIN_OVERLAP_GAP_CHORDS: f64 = 0.1;

/// The least vertical gap allowed between surfaces `s` and `t` where they
/// overlap in plan view, scene units: [`MIN_OVERLAP_GAP_CHORDS`] root
/// chords of the smaller.
pub(crate) fn least_gap(s: &SurfaceSpec, t: &SurfaceSpec) -> f64 {
    MIN_OVERLAP_GAP_CHORDS * s.root_chord.min(t.root_chord)
}

/// The plan-view overlap of surfaces `s` and `t` that counts as one, scene
/// units: a millionth of the larger span (wings that touch do not overlap).
pub(crate) fn overlap_tolerance(s: &SurfaceSpec, t: &SurfaceSpec) -> f64 {
    1e-6 * s.span.max(t.span)
}

/// The most memory a scene's linear systems may take, bytes: beyond it a
/// scene is refused before anything is allocated.
pub const MEMORY_LIMIT: f64 = 4.0 * (1u64 << 30) as f64;

/// Dense `n × n` matrices a solve may hold at once, `n` the horseshoes in
/// all: the trim's frame (three velocity components at the control points
/// and three at the stations), the influence matrix, its dense LU
/// fallback, and the gradients' station-velocity matrices and
/// circulation Jacobian.
const MATRICES: f64 = 12.0;

/// A scene that cannot be solved as written.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum SceneError {
    /// Not YAML, or not the scene format.
    #[error("cannot parse the scene: {0}")]
    Parse(String),
    /// A surface that cannot be built.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A value of the scene is not allowed.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// Surface `surface` (index `index`) overlaps the earlier `other` in
    /// plan view, `gap` apart vertically, closer than `least`.
    #[error(
        "`surfaces[{index}].position`: `{surface}` overlaps `{other}` in plan view {gap:.3} apart vertically, closer than {least} ({MIN_OVERLAP_GAP_CHORDS} root chords): one wing through another"
    )]
    Overlap {
        /// The later surface's index in `surfaces`.
        index: usize,
        /// Its id.
        surface: String,
        /// The id of the surface it overlaps.
        other: String,
        /// Their vertical distance, scene units (0: their heights overlap).
        gap: f64,
        /// The least vertical distance allowed, scene units.
        least: f64,
    },
}

/// A scene that passed [`Scene::validate`], as
/// [`crate::advice::settings::ValidSettings`] is for the advice's settings:
/// [`crate::solve::model::Formation::new`] takes only this, so a formation
/// is never built from a scene nobody checked. It reads as a [`Scene`]
/// through `Deref`; a change makes a new `Scene`, validated again. (The
/// entry points that take a `Scene`, [`crate::solve::solve`] and the
/// advice, still validate what they are given, so a scene loaded by
/// [`crate::SceneFile`] is checked on loading and again by them.)
#[derive(Clone, Debug, PartialEq)]
pub struct ValidScene(Scene);

impl std::ops::Deref for ValidScene {
    type Target = Scene;

    fn deref(&self) -> &Scene {
        &self.0
    }
}

impl ValidScene {
    /// The scene, to change (and validate again).
    pub fn into_inner(self) -> Scene {
        self.0
    }
}

impl Scene {
    /// A scene of `surfaces` with every modelling choice at its default
    /// (the freestream wake, singular vortices, no ground, constant lift).
    pub fn from_surfaces(surfaces: Vec<SurfaceSpec>) -> Self {
        Scene {
            wake: Wake::default(),
            rollup: RollupSettings::default(),
            core_radius: 0.0,
            core_model: CoreKind::default(),
            ground_height: None,
            trim: Trim::default(),
            trim_rotation: TrimRotation::default(),
            near_field: NearField::default(),
            leader: None,
            surfaces,
        }
    }

    /// The leader's aircraft id.
    pub fn leader_id(&self) -> &str {
        match &self.leader {
            Some(l) => l,
            None => self.surfaces.first().map(|s| s.aircraft_id()).unwrap_or(""),
        }
    }

    /// The first surface of aircraft `id`: its main wing, whose root
    /// quarter chord is the aircraft's pivot and whose chord and area are
    /// its references.
    pub fn main_surface(&self, id: &str) -> Option<&SurfaceSpec> {
        self.surfaces.iter().find(|s| s.aircraft_id() == id)
    }

    /// The `z` of the ground plane, if any.
    pub fn ground_z(&self) -> Option<f64> {
        self.ground_height.map(|h| self.surfaces[0].position[2] - h)
    }

    /// This scene, validated ([`Scene::validate`]): what a formation is
    /// built from.
    pub fn validated(self) -> Result<ValidScene, SceneError> {
        self.validate()?;
        Ok(ValidScene(self))
    }

    /// Checks every value; the error names the key at fault.
    pub fn validate(&self) -> Result<(), SceneError> {
        let bad = |key: &str, why: String| Err(SceneError::Invalid(InvalidValue::new(key, why)));
        if self.surfaces.is_empty() {
            return bad("surfaces", "must list at least one surface".into());
        }
        let longest = LENGTH_RANGE[1];
        if !(0.0..=longest).contains(&self.core_radius) {
            return bad(
                "core_radius",
                format!("must be from 0 to {longest}, got {:?}", self.core_radius),
            );
        }
        self.rollup.validate()?;
        if let Some(h) = self.ground_height
            && !(h > 0.0 && h <= MAX_POSITION)
        {
            return bad(
                "ground_height",
                format!("must be above 0 and at most {MAX_POSITION:e}, got {h:?}"),
            );
        }
        let mut seen = std::collections::HashSet::new();
        let mut first_of_aircraft = std::collections::HashSet::new();
        for (i, s) in self.surfaces.iter().enumerate() {
            s.validate()?;
            if !seen.insert(s.id.as_str()) {
                return bad(&format!("surfaces[{i}].id"), format!("`{}` is used twice", s.id));
            }
            let first = first_of_aircraft.insert(s.aircraft_id().to_owned());
            if first && self.trim == Trim::LiftAndRoll && !(s.symmetric && s.aileron_span > 0.0) {
                return bad(
                    &format!("surfaces[{i}].aileron_span"),
                    format!(
                        "`trim: lift_and_roll` holds aircraft `{}` level with the ailerons of its first surface, which needs a symmetric surface with aileron_span > 0",
                        s.aircraft_id()
                    ),
                );
            }
            if !first && (s.cd0.is_some() || s.k_viscous != 0.0) {
                return bad(
                    &format!("surfaces[{i}].cd0"),
                    format!(
                        "the drag polar is the aircraft's: only the first surface of `{}` may set cd0 and k_viscous",
                        s.aircraft_id()
                    ),
                );
            }
            if !first && s.cl_target.is_some() {
                return bad(
                    &format!("surfaces[{i}].cl_target"),
                    format!("only the first surface of aircraft `{}` may set it", s.aircraft_id()),
                );
            }
        }
        let strips: usize = self.surfaces.iter().map(|s| s.strips()).sum();
        let bytes = MATRICES * (strips as f64).powi(2) * 8.0;
        if bytes > MEMORY_LIMIT {
            return bad(
                "surfaces[].panels",
                format!(
                    "{strips} strips in all would need about {:.1} GiB for the linear systems, over the {:.0} GiB allowed",
                    bytes / (1u64 << 30) as f64,
                    MEMORY_LIMIT / (1u64 << 30) as f64
                ),
            );
        }
        if !first_of_aircraft.contains(self.leader_id()) {
            return bad(
                "leader",
                format!("`{}` is not the aircraft of any surface", self.leader_id()),
            );
        }
        self.no_overlap()
    }

    /// Refuses a formation (more than one aircraft) whose main wing has
    /// fewer than [`MIN_FORMATION_PANELS`] strips: what a scene file and
    /// the node may ask. The library solves coarser lattices (the study
    /// behind the floor does).
    pub fn check_panel_floor(&self) -> Result<(), SceneError> {
        let first = self.surfaces.first().map(|s| s.aircraft_id());
        if self.surfaces.iter().all(|s| Some(s.aircraft_id()) == first) {
            return Ok(());
        }
        for (i, s) in self.surfaces.iter().enumerate() {
            let main = self.main_surface(s.aircraft_id()).is_some_and(|m| std::ptr::eq(m, s));
            if main && s.strips() < MIN_FORMATION_PANELS {
                return Err(SceneError::Invalid(InvalidValue::new(
                    format!("surfaces[{i}].panels"),
                    format!(
                        "{} strips are fewer than the {MIN_FORMATION_PANELS} a wing of a formation needs (below, a trailer's ratio at tip overlap can lose its sign: tests/model/panel_floor.rs)",
                        s.strips()
                    ),
                )));
            }
        }
        Ok(())
    }

    /// Refuses two surfaces that overlap in plan view (streamwise and
    /// spanwise, each by more than a millionth of the larger span) with
    /// less than [`MIN_OVERLAP_GAP_CHORDS`] between them vertically.
    /// Their extents are the lattice's, unpitched: leading to trailing
    /// edge, tip to tip, and the quarter-chord line's heights.
    fn no_overlap(&self) -> Result<(), SceneError> {
        let boxes: Vec<PlanBox> = self.surfaces.iter().map(PlanBox::of).collect();
        for j in 0..boxes.len() {
            for i in 0..j {
                let (s, t) = (&self.surfaces[i], &self.surfaces[j]);
                let tiny = overlap_tolerance(s, t);
                let (a, b) = (&boxes[i], &boxes[j]);
                let gap = -a.overlap(b, 2);
                let least = least_gap(s, t);
                if a.overlap(b, 0) > tiny && a.overlap(b, 1) > tiny && gap < least {
                    return Err(SceneError::Overlap {
                        index: j,
                        surface: t.id.clone(),
                        other: s.id.clone(),
                        gap: gap.max(0.0),
                        least,
                    });
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MIN: &str = "surfaces:\n  - {id: w, span: 10, root_chord: 1, panels: 20}\n";

    #[test]
    fn defaults_fill_a_minimal_scene() {
        let s = Scene::from_yaml(MIN).unwrap();
        assert_eq!(s.wake, Wake::Freestream);
        assert_eq!(s.trim, Trim::ConstantLift);
        assert_eq!(s.surfaces[0].taper, 1.0);
        assert!(s.surfaces[0].symmetric);
    }

    #[test]
    fn errors_name_the_key() {
        let cases = [
            ("surfaces:\n  - {id: w, span: -10, root_chord: 1, panels: 20}\n", "span"),
            ("surfaces:\n  - {id: w, span: 10, root_chord: 1, panels: 0}\n", "panels"),
            ("surfaces:\n  - {id: w, span: .nan, root_chord: 1, panels: 2}\n", "span"),
            (
                "surfaces:\n  - {id: w, span: 10, root_chord: 1, panels: 2, colour: red}\n",
                "colour",
            ),
            ("wings: []\nsurfaces: []\n", "wings"),
            ("surfaces: []\n", "surfaces"),
            (
                "ground_height: 0\nsurfaces:\n  - {id: w, span: 10, root_chord: 1, panels: 2}\n",
                "ground_height",
            ),
            (
                "core_radius: -1\nsurfaces:\n  - {id: w, span: 10, root_chord: 1, panels: 2}\n",
                "core_radius",
            ),
            (
                "surfaces:\n  - {id: w, span: 10, root_chord: 1, panels: 2}\n  - {id: w, span: 10, root_chord: 1, panels: 2}\n",
                "surfaces[1].id",
            ),
            (
                "surfaces:\n  - {id: w, span: 10, root_chord: 1, panels: 3, sweep_deg: 10}\n",
                "panels",
            ),
            (
                "leader: x\nsurfaces:\n  - {id: w, span: 10, root_chord: 1, panels: 2}\n",
                "leader",
            ),
            // 4 × 4000 strips: 16000² × 12 matrices × 8 bytes ≈ 23 GiB,
            // refused before anything is allocated.
            (
                "surfaces:\n  - {id: a, span: 10, root_chord: 1, panels: 4000}\n  - {id: b, span: 10, root_chord: 1, panels: 4000}\n  - {id: c, span: 10, root_chord: 1, panels: 4000}\n  - {id: d, span: 10, root_chord: 1, panels: 4000}\n",
                "surfaces[].panels",
            ),
            (
                "surfaces:\n  - {id: w, span: 10, root_chord: 1, panels: 2, sections: [{length: -1, panels: 2}]}\n",
                "sections[0].length",
            ),
        ];
        for (yaml, key) in cases {
            let e = Scene::from_yaml(yaml).unwrap_err().to_string();
            assert!(e.contains(key), "`{key}` not named in: {e}");
        }
    }
}
