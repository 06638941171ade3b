//! A scene file: a [`Scene`] and, in its `advice` section, what the
//! optimiser of the recommended offsets may do with it. Above both the
//! scene and the advice's settings, so that neither knows the other.

use crate::advice::settings::{AdviceSettings, ValidSettings};
use crate::scene::{Scene, SceneError, check_yaml_depth, typed};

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
        check_yaml_depth(text).map_err(SceneError::Parse)?;
        let mut doc: serde_norway::Value =
            serde_norway::from_str(text).map_err(|e| SceneError::Parse(e.to_string()))?;
        let advice = match doc.as_mapping_mut().and_then(|m| m.remove("advice")) {
            Some(section) => typed::<AdviceSettings>(section, "advice.")?,
            None => AdviceSettings::default(),
        };
        // `advice` was taken out above, so serde's list of the keys a
        // mistyped one could have meant lacks it: put it back.
        let top_level_typo = |m: &str| {
            m.split_once(": ")
                .is_some_and(|(at, why)| !at.contains(['.', '[']) && why.starts_with("unknown field"))
        };
        let scene: Scene = typed(doc, "").map_err(|e| match e {
            SceneError::Parse(m) if top_level_typo(&m) => {
                SceneError::Parse(format!("{m}, or `advice` (the optimiser's settings)"))
            }
            e => e,
        })?;
        scene.validate()?;
        scene.check_panel_floor()?;
        Ok(SceneFile {
            scene,
            advice: advice.validated()?,
        })
    }
}

impl Scene {
    /// Parses and validates a YAML scene (its file's `advice` section
    /// checked, and left out: see [`SceneFile`]).
    pub fn from_yaml(text: &str) -> Result<Self, SceneError> {
        SceneFile::from_yaml(text).map(|f| f.scene)
    }
}
