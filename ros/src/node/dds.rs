//! The DDS side of the node that the node, `sim` and `echo` share: the
//! domain, the QoS of inputs and outputs, typed topics and publishers, and
//! the wall clock as a ROS time.

use ros2_client::{
    MessageTypeName, Name, Node, Publisher, QosProfile,
    qos::{Durability, History, Reliability, WhenFull},
};
use serde::Serialize;

use super::config::{InputReliability, NodeConfig};
use super::error::{NodeError, ros};
use super::msgs::Time;
use super::topics::RosType;

/// The domain from `ROS_DOMAIN_ID` (default 0).
pub fn domain_id() -> Result<u16, NodeError> {
    match std::env::var("ROS_DOMAIN_ID") {
        Ok(s) if !s.trim().is_empty() => match s.trim().parse::<u16>() {
            Ok(d) if d <= 232 => Ok(d),
            _ => Err(NodeError::DomainId(s)),
        },
        _ => Ok(0),
    }
}

pub(crate) fn qos_inputs(c: &NodeConfig) -> QosProfile {
    let q = QosProfile::subscription_default().history(History::KeepLast { depth: c.input_depth });
    match c.input_reliability {
        InputReliability::BestEffort => q.reliability(Reliability::BestEffort),
        InputReliability::Reliable => q.reliability(Reliability::Reliable {
            when_full: WhenFull::DEFAULT,
        }),
    }
}

/// Reliable, keep-last: what every output uses.
pub fn qos_outputs() -> QosProfile {
    QosProfile::publisher_default()
        .history(History::KeepLast { depth: 10 })
        .durability(Durability::Volatile)
}

/// A topic of the node, resolved (namespace, remaps) and typed.
pub fn topic(
    node: &mut Node,
    fqn: &str,
    (package, ty): RosType,
    qos: &QosProfile,
) -> Result<ros2_client::dds::rustdds::Topic, NodeError> {
    let name = Name::parse(fqn).map_err(ros("topic name"))?;
    node.create_topic(&name, MessageTypeName::new(package, ty), qos)
        .map_err(ros("create topic"))
}

/// A publisher on `fqn`.
pub fn publisher<M: Serialize>(
    node: &mut Node,
    fqn: &str,
    ty: RosType,
    qos: &QosProfile,
) -> Result<Publisher<M>, NodeError> {
    let t = topic(node, fqn, ty, qos)?;
    node.create_publisher(&t, Some(qos.clone()))
        .map_err(ros("create publisher"))
}

/// The wall clock as a ROS time.
pub fn wall_now() -> Time {
    let d = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or_default();
    Time::from_nanos(d.as_nanos() as i64)
}
