//! A scene: the surfaces of a formation and the modelling choices, as read
//! from YAML. Unknown keys are rejected; [`Scene::validate`] checks values.
//! A scene file may also say what the optimiser may do (an `advice`
//! section, [`SceneFile`]); the scene itself knows nothing of advice.

use serde::{Deserialize, Serialize};

use crate::InvalidValue;
use crate::advice::settings::{AdviceSettings, ValidSettings};
use crate::geometry::GeometryError;
use crate::geometry::lattice::Wake;
use crate::geometry::spec::SurfaceSpec;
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

/// How a trim rotation acts on a surface.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrimRotation {
    /// The lattice turns about the aircraft's pivot: bound vortices,
    /// control points and legs move with the pitch (the paper's trim).
    #[default]
    Geometry,
    /// The lattice stays at its incidence and only the control-point
    /// normals turn, as AVL applies an incidence change (`AINC`): the
    /// boundary condition pitches, the geometry does not. With the geometry
    /// fixed, every influence coefficient is computed once per placement
    /// and the trim is a Newton iteration on values already known; the
    /// model differs from [`TrimRotation::Geometry`] by the lattice's
    /// displacement under the trim angle (a few tenths of a degree), well
    /// below the mesh error (see the README).
    Normals,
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
    /// amount that grows like log N (README, "Drag figures").
    #[default]
    AllVortices,
    /// Classical lifting-line theory's force: the component along a
    /// surface's chord of the wash its own bound vortices induce at its
    /// bound vortices left out, every other wash kept (its trailing legs,
    /// the normal wash of its own bound vortices, which a swept wing
    /// needs, the other surfaces' vortices, the images). Without the kink
    /// artefact: against AVL's Trefftz plane a V or a wing with winglets
    /// then comes out as a flat wing does (README, "Drag figures"). A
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

/// A scene file: the scene, and what the optimiser of the recommended
/// offsets may do with it (its `advice` section, validated).
#[derive(Clone, Debug, PartialEq)]
pub struct SceneFile {
    /// The surfaces and the modelling choices.
    pub scene: Scene,
    /// The `advice` section (defaults where absent).
    pub advice: ValidSettings,
}

impl SceneFile {
    /// Parses and validates a YAML scene file. A value of the wrong type
    /// or an unknown key is named by its path (`surfaces[1].span`).
    pub fn from_yaml(text: &str) -> Result<Self, SceneError> {
        let mut doc: serde_norway::Value =
            serde_norway::from_str(text).map_err(|e| SceneError::Parse(e.to_string()))?;
        let advice = match doc.as_mapping_mut().and_then(|m| m.remove("advice")) {
            Some(section) => typed::<AdviceSettings>(section, "advice.")?,
            None => AdviceSettings::default(),
        };
        let scene: Scene = typed(doc, "")?;
        scene.validate()?;
        Ok(SceneFile {
            scene,
            advice: advice.validated()?,
        })
    }
}

/// `value` as a `T`; an error names its path, after `prefix`.
fn typed<T: serde::de::DeserializeOwned>(value: serde_norway::Value, prefix: &str) -> Result<T, SceneError> {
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

    /// Parses and validates a YAML scene (its file's `advice` section
    /// checked, and left out: see [`SceneFile`]).
    pub fn from_yaml(text: &str) -> Result<Self, SceneError> {
        SceneFile::from_yaml(text).map(|f| f.scene)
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

    /// Checks every value; the error names the key at fault.
    pub fn validate(&self) -> Result<(), SceneError> {
        let bad = |key: &str, why: String| Err(SceneError::Invalid(InvalidValue::new(key, why)));
        if self.surfaces.is_empty() {
            return bad("surfaces", "must list at least one surface".into());
        }
        if !(self.core_radius.is_finite() && self.core_radius >= 0.0) {
            return bad(
                "core_radius",
                format!("must be finite and ≥ 0, got {}", self.core_radius),
            );
        }
        self.rollup.validate()?;
        if let Some(h) = self.ground_height
            && !(h.is_finite() && h > 0.0)
        {
            return bad("ground_height", format!("must be a positive finite number, got {h}"));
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
