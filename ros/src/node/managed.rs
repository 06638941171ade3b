//! The node's lifecycle ([`super::lifecycle`]) on ROS 2: its four
//! services under the node's name (`/ns/node/change_state`, …), served
//! on ros2-client's servers with the QoS of its parameter services, and
//! `~/transition_event` (reliable, keep last 10) telling each change. A
//! change wakes the tick loop, which cycles and publishes only while the
//! node is active.

use std::sync::{Arc, Mutex};

use futures::StreamExt;
use ros2_client::qos::History;
use ros2_client::{Name, Node, QosProfile, ServiceMapping, ServiceTypeName};
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::dds::{publisher, qos_outputs, wall_now};
use super::error::NodeError;
use super::lifecycle::{
    ChangeStateRequest, ChangeStateResponse, Empty, GetAvailableStatesResponse, GetAvailableTransitionsResponse,
    GetStateResponse, Lifecycle, TransitionEvent,
};

/// Serves `~/<service>` (`lifecycle_msgs/srv/<ty>`): each request's
/// response is `answer(request)`.
fn serve<Req, Resp>(
    rt: &tokio::runtime::Handle,
    node: &mut Node,
    fqn: &str,
    (service, ty): (&str, &str),
    mut answer: impl FnMut(Req) -> Resp + Send + 'static,
) -> Result<(), NodeError>
where
    Req: ros2_client::Message + DeserializeOwned + Clone + Send + Sync + 'static,
    Resp: ros2_client::Message + Serialize + Send + Sync + 'static,
{
    let qos = QosProfile::publisher_default().history(History::KeepLast { depth: 1 });
    let name = Name::new(fqn, service).map_err(|e| NodeError::Ros(format!("{service}: {e:?}")))?;
    let server = node
        .create_server::<Req, Resp>(
            ServiceMapping::Enhanced,
            &name,
            &ServiceTypeName::new("lifecycle_msgs", ty),
            qos.clone(),
            qos,
        )
        .map_err(|e| NodeError::Ros(format!("{service} server: {e:?}")))?;
    let service = service.to_owned();
    rt.spawn(async move {
        let requests = server.receive_request_stream();
        futures::pin_mut!(requests);
        while let Some(r) = requests.next().await {
            match r {
                Ok((id, request)) => {
                    if let Err(e) = server.async_send_response(id, answer(request)).await {
                        tracing::warn!("~/{service}: cannot answer: {e:?}");
                    }
                }
                Err(e) => tracing::warn!("~/{service}: cannot read a request: {e:?}"),
            }
        }
    });
    Ok(())
}

/// Makes the node a managed one: its lifecycle `state` served and each
/// change published and told to `changed`.
pub fn start(
    rt: &tokio::runtime::Handle,
    node: &mut Node,
    fqn: &str,
    state: &Arc<Mutex<Lifecycle>>,
    changed: &Arc<tokio::sync::Notify>,
) -> Result<(), NodeError> {
    let events = publisher::<TransitionEvent>(
        node,
        &format!("{fqn}/transition_event"),
        ("lifecycle_msgs", "TransitionEvent"),
        &qos_outputs(),
    )?;
    let lock = |s: &Mutex<Lifecycle>| *s.lock().unwrap_or_else(|e| e.into_inner());
    let (s, wake) = (state.clone(), changed.clone());
    serve(
        rt,
        node,
        fqn,
        ("change_state", "ChangeState"),
        move |r: ChangeStateRequest| {
            let mut l = s.lock().unwrap_or_else(|e| e.into_inner());
            let at = u64::try_from(wall_now().to_nanos()).unwrap_or(0);
            let success = match l.change(&r.transition, at) {
                Ok(told) => {
                    tracing::info!(
                        "lifecycle: {} -> {}",
                        told[0].start_state.label,
                        told[1].goal_state.label
                    );
                    for e in told {
                        if let Err(e) = events.publish(e) {
                            tracing::warn!("cannot publish a transition event: {e:?}");
                        }
                    }
                    wake.notify_one();
                    true
                }
                Err(why) => {
                    tracing::warn!("lifecycle: {why}");
                    false
                }
            };
            ChangeStateResponse { success }
        },
    )?;
    let s = state.clone();
    serve(rt, node, fqn, ("get_state", "GetState"), move |_: Empty| {
        GetStateResponse {
            current_state: lock(&s).current(),
        }
    })?;
    serve(
        rt,
        node,
        fqn,
        ("get_available_states", "GetAvailableStates"),
        |_: Empty| GetAvailableStatesResponse {
            available_states: Lifecycle::states(),
        },
    )?;
    let s = state.clone();
    serve(
        rt,
        node,
        fqn,
        ("get_available_transitions", "GetAvailableTransitions"),
        move |_: Empty| GetAvailableTransitionsResponse {
            available_transitions: lock(&s).available(),
        },
    )?;
    Ok(())
}
