//! How a setting is spelled to people: as a scene or a parameters file
//! spells it (its serde name, `lift_and_roll`), one rule for the CLI's
//! tables and the plots' titles.

use serde::Serialize;

/// The name of the setting `v` (a unit enum: its serde name; anything
/// else: its JSON).
pub fn setting_name<T: Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(e) => e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use formation_drag::scene::Trim;

    #[test]
    fn a_setting_is_named_as_a_scene_spells_it() {
        assert_eq!(setting_name(&Trim::LiftAndRoll), "lift_and_roll");
        assert_eq!(setting_name(&0.25), "0.25");
    }
}
