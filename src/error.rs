//! The one error of a value that is not allowed, shared by every layer
//! that validates what a user wrote: the scene, a surface, the advice
//! settings (and, in the ROS crate, the node's parameters).

/// A value that is not allowed, and why. `key` names it as the user wrote
/// it: `ground_height`, `surfaces[2].id`, `advice.trust_radius`.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("`{key}` {why}")]
pub struct InvalidValue {
    /// The key at fault.
    pub key: String,
    /// What is wrong with its value.
    pub why: String,
}

impl InvalidValue {
    /// The value of `key` is wrong because `why`.
    pub fn new(key: impl Into<String>, why: impl Into<String>) -> Self {
        InvalidValue {
            key: key.into(),
            why: why.into(),
        }
    }
}
