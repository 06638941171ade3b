//! A managed node (`managed: true`), as rclcpp_lifecycle's: the states and
//! transitions of ROS 2's node lifecycle (design.ros2.org, "Managed
//! nodes"), served on `~/change_state`, `~/get_state`,
//! `~/get_available_states` and `~/get_available_transitions`
//! (`lifecycle_msgs`), each change told on `~/transition_event`.
//!
//! Written here: ros2-client has no lifecycle, only the services it is
//! built on. The node's callbacks cannot fail (its configuration is checked
//! before it starts and at every parameter change), so each transition goes
//! through its transition state to its goal at once, as rcl_lifecycle's
//! does when a callback returns success. The node publishes only while
//! active; its inputs are still taken, and its parameters may change, in
//! every state.

use serde::{Deserialize, Serialize};

/// `lifecycle_msgs/msg/State`.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct State {
    /// The state id: 1–4 primary states, 10–15 transition states.
    pub id: u8,
    /// A text label of the state, e.g. `inactive`.
    pub label: String,
}

/// `lifecycle_msgs/msg/Transition`.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Transition {
    /// The transition id: 1–7 those a client may ask for; 10, 20, …, 50 the
    /// success out of each transition state.
    pub id: u8,
    /// A text label of the transition, e.g. `configure`.
    pub label: String,
}

/// `lifecycle_msgs/msg/TransitionDescription`.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TransitionDescription {
    /// The transition id and label of this description.
    pub transition: Transition,
    /// The state from which this transition transitions.
    pub start_state: State,
    /// The state this transition goes to: its transition state, as
    /// rcl_lifecycle lists it.
    pub goal_state: State,
}

/// `lifecycle_msgs/msg/TransitionEvent`: `timestamp` in ns of the node's
/// clock.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TransitionEvent {
    /// The time point at which the event occurred, ns of the node's clock.
    pub timestamp: u64,
    /// The id and label of the transition.
    pub transition: Transition,
    /// The state from which the event transitioned.
    pub start_state: State,
    /// The state it transitioned to.
    pub goal_state: State,
}

/// A service request without fields, as rosidl makes it: one `uint8`.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Empty {
    /// Always 0: the placeholder rosidl gives an empty structure.
    pub structure_needs_at_least_one_member: u8,
}

/// `lifecycle_msgs/srv/ChangeState` request and response.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChangeStateRequest {
    /// The requested transition, by id, or by label when the id is 0.
    pub transition: Transition,
}
/// `lifecycle_msgs/srv/ChangeState` response.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChangeStateResponse {
    /// Whether the transition was taken (false: not available from the current
    /// state).
    pub success: bool,
}

/// `lifecycle_msgs/srv/GetState` response.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct GetStateResponse {
    /// The current state of the node.
    pub current_state: State,
}

/// `lifecycle_msgs/srv/GetAvailableStates` response.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct GetAvailableStatesResponse {
    /// Every state of the node's lifecycle, primary and transition.
    pub available_states: Vec<State>,
}

/// `lifecycle_msgs/srv/GetAvailableTransitions` response.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct GetAvailableTransitionsResponse {
    /// The transitions available from the current state.
    pub available_transitions: Vec<TransitionDescription>,
}

impl ros2_client::Message for State {}
impl ros2_client::Message for Transition {}
impl ros2_client::Message for TransitionEvent {}
impl ros2_client::Message for Empty {}
impl ros2_client::Message for ChangeStateRequest {}
impl ros2_client::Message for ChangeStateResponse {}
impl ros2_client::Message for GetStateResponse {}
impl ros2_client::Message for GetAvailableStatesResponse {}
impl ros2_client::Message for GetAvailableTransitionsResponse {}

/// The states (`lifecycle_msgs/msg/State` ids and labels): primary, then
/// transition states.
const STATES: &[(u8, &str)] = &[
    (1, "unconfigured"),
    (2, "inactive"),
    (3, "active"),
    (4, "finalized"),
    (10, "configuring"),
    (11, "cleaningup"),
    (12, "shuttingdown"),
    (13, "activating"),
    (14, "deactivating"),
    (15, "errorprocessing"),
];

/// Primary state: the node as created, not yet configured; it does not publish.
pub const UNCONFIGURED: u8 = 1;
/// Primary state: configured, but not publishing.
pub const INACTIVE: u8 = 2;
/// Primary state: active, the node publishes.
pub const ACTIVE: u8 = 3;
/// Primary state: shut down, just before the node is destroyed.
pub const FINALIZED: u8 = 4;

/// The transitions a client may ask for (`lifecycle_msgs/msg/Transition`
/// ids and labels): from, through, to.
const TRANSITIONS: &[(u8, &str, u8, u8, u8)] = &[
    (1, "configure", UNCONFIGURED, 10, INACTIVE),
    (2, "cleanup", INACTIVE, 11, UNCONFIGURED),
    (3, "activate", INACTIVE, 13, ACTIVE),
    (4, "deactivate", ACTIVE, 14, INACTIVE),
    (5, "shutdown", UNCONFIGURED, 12, FINALIZED),
    (6, "shutdown", INACTIVE, 12, FINALIZED),
    (7, "shutdown", ACTIVE, 12, FINALIZED),
];

/// The transition out of a transition state when its callback succeeded:
/// `on_<transition>_success` (rcl_lifecycle's ids: 10 configure, 20 cleanup,
/// 30 activate, 40 deactivate, 50 shutdown).
fn success(transition: u8) -> Transition {
    let id = match transition {
        1 => 10,
        2 => 20,
        3 => 30,
        4 => 40,
        _ => 50,
    };
    Transition {
        id,
        label: "transition_success".into(),
    }
}

fn state(id: u8) -> State {
    let label = STATES.iter().find(|(s, _)| *s == id).map_or("unknown", |(_, l)| l);
    State {
        id,
        label: label.into(),
    }
}

/// A transition refused: not one from the current state.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("transition {id} `{label}` is not available from state `{from}`")]
pub struct Refused {
    /// Transition id asked for (0: asked by label).
    pub id: u8,
    /// Transition label asked for, bounded and escaped.
    pub label: String,
    /// Label of the state it was asked in.
    pub from: String,
}

/// The node's lifecycle state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Lifecycle {
    current: u8,
}

impl Default for Lifecycle {
    fn default() -> Self {
        Lifecycle { current: UNCONFIGURED }
    }
}

impl Lifecycle {
    /// The current state, with its label.
    pub fn current(&self) -> State {
        state(self.current)
    }

    /// Whether the node is active: it publishes only then.
    pub fn active(&self) -> bool {
        self.current == ACTIVE
    }

    /// Every state.
    pub fn states() -> Vec<State> {
        STATES.iter().map(|(id, _)| state(*id)).collect()
    }

    /// The transitions from the current state, each to its transition state.
    pub fn available(&self) -> Vec<TransitionDescription> {
        TRANSITIONS
            .iter()
            .filter(|t| t.2 == self.current)
            .map(|&(id, label, from, via, _)| TransitionDescription {
                transition: Transition {
                    id,
                    label: label.into(),
                },
                start_state: state(from),
                goal_state: state(via),
            })
            .collect()
    }

    /// Takes transition `asked` (by id, or by label when the id is 0, as
    /// rclcpp does); the events it makes: into the transition state, then
    /// out of it to the goal.
    pub fn change(&mut self, asked: &Transition, timestamp: u64) -> Result<[TransitionEvent; 2], Refused> {
        let found = TRANSITIONS.iter().filter(|t| t.2 == self.current).find(|t| {
            if asked.id != 0 {
                t.0 == asked.id
            } else {
                t.1 == asked.label
            }
        });
        let Some(&(id, label, from, via, to)) = found else {
            return Err(Refused {
                id: asked.id,
                label: crate::bounded::echo(&asked.label),
                from: state(self.current).label,
            });
        };
        self.current = to;
        let event = |transition, start, goal| TransitionEvent {
            timestamp,
            transition,
            start_state: state(start),
            goal_state: state(goal),
        };
        let asked = Transition {
            id,
            label: label.into(),
        };
        Ok([event(asked, from, via), event(success(id), via, to)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn by_label(label: &str) -> Transition {
        Transition {
            id: 0,
            label: label.into(),
        }
    }

    /// nav2's bring-up and tear-down: configure, activate, deactivate,
    /// cleanup, then shutdown; what each state offers, what is refused,
    /// and the two events of each transition.
    #[test]
    fn the_lifecycle_goes_as_rcl_lifecycles() {
        let mut l = Lifecycle::default();
        let ids = |l: &Lifecycle| l.available().iter().map(|t| t.transition.id).collect::<Vec<_>>();
        assert_eq!((l.current().label.as_str(), ids(&l)), ("unconfigured", vec![1, 5]));
        let e = l.change(&by_label("activate"), 7).unwrap_err();
        assert_eq!(
            e.to_string(),
            "transition 0 `activate` is not available from state `unconfigured`"
        );
        let [a, b] = l
            .change(
                &Transition {
                    id: 1,
                    label: String::new(),
                },
                7,
            )
            .unwrap();
        assert_eq!(
            (a.transition.id, a.start_state.id, a.goal_state.label.as_str()),
            (1, 1, "configuring")
        );
        assert_eq!(
            (b.transition.id, b.start_state.id, b.goal_state.id, b.timestamp),
            (10, 10, INACTIVE, 7)
        );
        assert_eq!(ids(&l), vec![2, 3, 6]);
        assert!(!l.active());
        l.change(&by_label("activate"), 8).unwrap();
        assert!(l.active() && ids(&l) == vec![4, 7]);
        l.change(&by_label("deactivate"), 9).unwrap();
        l.change(&by_label("cleanup"), 10).unwrap();
        assert_eq!(l.current().id, UNCONFIGURED);
        let [_, done] = l.change(&by_label("shutdown"), 11).unwrap();
        assert_eq!((done.transition.id, done.goal_state.label.as_str()), (50, "finalized"));
        assert!(l.available().is_empty());
        assert_eq!(Lifecycle::states().len(), 10);
    }
}
