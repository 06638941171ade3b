//! The Rust structs of `formation_drag_msgs` mirror `msg/msg/*.msg` field
//! by field, in order (CDR is positional: a field out of place would
//! decode as garbage in rclpy). The types are checked over DDS by
//! `tests/interop/test_node_advice.py`.

use formation_drag_ros::node::msgs::{FormationAdvice, WingAdvice};

/// Field names of a `.msg` file, in order (constants and comments skipped).
fn msg_fields(text: &str) -> Vec<String> {
    text.lines()
        .map(|l| l.split('#').next().unwrap_or_default().trim())
        .filter(|l| !l.is_empty() && !l.contains('='))
        .map(|l| {
            l.split_whitespace()
                .nth(1)
                .expect("a field has a type and a name")
                .to_owned()
        })
        .collect()
}

/// Top-level keys of a struct serialized as YAML, in order.
fn struct_fields<T: serde::Serialize>(v: &T) -> Vec<String> {
    serde_norway::to_string(v)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with(' ') && !l.starts_with('-'))
        .filter_map(|l| l.split(':').next().map(String::from))
        .collect()
}

#[test]
fn wing_advice_mirrors_its_msg() {
    let msg = msg_fields(include_str!("../../../msg/msg/WingAdvice.msg"));
    assert_eq!(struct_fields(&WingAdvice::default()), msg);
    assert_eq!(msg.len(), 26);
}

#[test]
fn formation_advice_mirrors_its_msg() {
    let msg = msg_fields(include_str!("../../../msg/msg/FormationAdvice.msg"));
    assert_eq!(struct_fields(&FormationAdvice::default()), msg);
}

#[test]
fn status_constants_match() {
    let text = include_str!("../../../msg/msg/WingAdvice.msg");
    for (name, value) in [
        ("STATUS_OK", WingAdvice::STATUS_OK),
        ("STATUS_AT_BOUND", WingAdvice::STATUS_AT_BOUND),
        ("STATUS_TRUST_REGION", WingAdvice::STATUS_TRUST_REGION),
        ("STATUS_INFEASIBLE", WingAdvice::STATUS_INFEASIBLE),
        ("STATUS_NOT_CONVERGED", WingAdvice::STATUS_NOT_CONVERGED),
        ("STATUS_LEADER", WingAdvice::STATUS_LEADER),
        ("STATUS_STALE", WingAdvice::STATUS_STALE),
        ("STATUS_INVALID_INPUT", WingAdvice::STATUS_INVALID_INPUT),
        ("STATUS_NO_DATA", WingAdvice::STATUS_NO_DATA),
        ("STATUS_MODEL_FAILED", WingAdvice::STATUS_MODEL_FAILED),
        ("STATUS_SETTLING", WingAdvice::STATUS_SETTLING),
        ("STATUS_WAITING", WingAdvice::STATUS_WAITING),
    ] {
        assert!(
            text.contains(&format!("uint8 {name} = {value} ")),
            "{name} = {value} is not in the .msg"
        );
        // Its name everywhere else is the constant's.
        assert_eq!(WingAdvice::status_name(value), name["STATUS_".len()..].to_lowercase());
    }
    assert_eq!(text.matches("uint8 STATUS_").count(), WingAdvice::STATUS_NAMES.len());
}
