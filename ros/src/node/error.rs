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
    /// The command line cannot be used.
    #[error(transparent)]
    Args(#[from] ArgsError),
    /// The parameters are refused.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// A parameters file cannot be read, or its parameters loaded.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// Two of the node's topics resolve to one name.
    #[error(transparent)]
    Topics(#[from] topics::Collision),
    /// `ROS_DOMAIN_ID` (the field, as set) is not an integer from 0 to 232.
    #[error("ROS_DOMAIN_ID `{0}` is not a domain id (0–232)")]
    DomainId(String),
    /// Secure DDS failed: the `ROS_SECURITY_*` variables are refused, the
    /// enclave cannot be used (under `Enforce`), or RustDDS refused its files.
    #[error("secure DDS: {0}")]
    Security(SecurityError),
    /// The DDS stack (ros2-client, RustDDS) refused something; the field says
    /// what and why.
    #[error("ROS 2: {0}")]
    Ros(String),
    /// The cycle's thread cannot be started.
    #[error("cannot start the cycle's thread: {0}")]
    Thread(#[from] std::io::Error),
    /// The watchdog found the node stalled: it exits for its supervisor to
    /// restart it.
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
