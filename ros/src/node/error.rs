//! The node's error: what stops it from starting or running, each
//! module's own error converted into it.

use super::args::ArgsError;
use super::params::{LoadError, ParamError};
use super::security::SecurityError;
use super::topics;
use super::watchdog::Stalled;

/// The node cannot start or run.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    #[error(transparent)]
    Args(#[from] ArgsError),
    #[error(transparent)]
    Params(#[from] ParamError),
    #[error(transparent)]
    Load(#[from] LoadError),
    #[error(transparent)]
    Topics(#[from] topics::Collision),
    #[error("ROS_DOMAIN_ID `{0}` is not a domain id (0–232)")]
    DomainId(String),
    #[error("secure DDS: {0}")]
    Security(SecurityError),
    #[error("ROS 2: {0}")]
    Ros(String),
    #[error("cannot start the cycle's thread: {0}")]
    Thread(#[from] std::io::Error),
    #[error(transparent)]
    Stalled(#[from] Stalled),
}

impl From<SecurityError> for NodeError {
    /// A participant refused unsecured is a ROS error; the rest are secure
    /// DDS's.
    fn from(e: SecurityError) -> Self {
        match e {
            SecurityError::Participant(why) => NodeError::Ros(format!("DDS participant: {why}")),
            e => NodeError::Security(e),
        }
    }
}

/// A ROS 2 (ros2-client) failure while doing `what`, as a [`NodeError`].
pub(crate) fn ros<E: std::fmt::Debug>(what: &str) -> impl Fn(E) -> NodeError + '_ {
    move |e| NodeError::Ros(format!("{what}: {e:?}"))
}
