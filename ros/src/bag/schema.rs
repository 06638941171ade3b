//! `ros2msg` schemas of the messages the replay writes: each type's `.msg`
//! definition followed by those of every type it uses, as rosbag2 stores
//! them in MCAP ("Message Definition Encoding" of rosbag2's docs).

/// The definitions, `package/msg/Type` → fields (comments dropped; the
/// layouts are ROS 2 Jazzy's).
const DEFINITIONS: &[(&str, &str)] = &[
    ("builtin_interfaces/msg/Time", "int32 sec\nuint32 nanosec\n"),
    ("builtin_interfaces/msg/Duration", "int32 sec\nuint32 nanosec\n"),
    (
        "std_msgs/msg/Header",
        "builtin_interfaces/Time stamp\nstring frame_id\n",
    ),
    ("std_msgs/msg/Float64", "float64 data\n"),
    ("std_msgs/msg/ColorRGBA", "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n"),
    ("geometry_msgs/msg/Point", "float64 x\nfloat64 y\nfloat64 z\n"),
    ("geometry_msgs/msg/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"),
    (
        "geometry_msgs/msg/Quaternion",
        "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
    ),
    ("geometry_msgs/msg/Pose", "Point position\nQuaternion orientation\n"),
    (
        "geometry_msgs/msg/Vector3Stamped",
        "std_msgs/Header header\nVector3 vector\n",
    ),
    ("geometry_msgs/msg/PoseStamped", "std_msgs/Header header\nPose pose\n"),
    ("diagnostic_msgs/msg/KeyValue", "string key\nstring value\n"),
    (
        "diagnostic_msgs/msg/DiagnosticStatus",
        "byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\nbyte level\nstring name\nstring message\n\
         string hardware_id\nKeyValue[] values\n",
    ),
    (
        "diagnostic_msgs/msg/DiagnosticArray",
        "std_msgs/Header header\nDiagnosticStatus[] status\n",
    ),
    (
        "sensor_msgs/msg/CompressedImage",
        "std_msgs/Header header\nstring format\nuint8[] data\n",
    ),
    ("visualization_msgs/msg/UVCoordinate", "float32 u\nfloat32 v\n"),
    ("visualization_msgs/msg/MeshFile", "string filename\nuint8[] data\n"),
    (
        "visualization_msgs/msg/Marker",
        "int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\nint32 LINE_LIST=5\n\
         int32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\nint32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\n\
         int32 TRIANGLE_LIST=11\nint32 ARROW_STRIP=12\nint32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\n\
         std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\ngeometry_msgs/Pose pose\n\
         geometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\nbuiltin_interfaces/Duration lifetime\n\
         bool frame_locked\ngeometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\nstring texture_resource\n\
         sensor_msgs/CompressedImage texture\nUVCoordinate[] uv_coordinates\nstring text\nstring mesh_resource\n\
         MeshFile mesh_file\nbool mesh_use_embedded_materials\n",
    ),
    ("visualization_msgs/msg/MarkerArray", "Marker[] markers\n"),
    (
        "formation_drag_msgs/msg/WingAdvice",
        include_str!("../../../msg/msg/WingAdvice.msg"),
    ),
    (
        "formation_drag_msgs/msg/FormationAdvice",
        include_str!("../../../msg/msg/FormationAdvice.msg"),
    ),
];

const PRIMITIVES: &[&str] = &[
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64",
    "uint64", "string", "wstring",
];

fn definition(ty: &str) -> Option<&'static str> {
    DEFINITIONS.iter().find(|(t, _)| *t == ty).map(|(_, d)| *d)
}

/// The complex types a definition's fields use, as `package/msg/Type`
/// (a bare `Type` is of the same package).
fn uses(ty: &str, def: &str) -> Vec<String> {
    let package = ty.split('/').next().unwrap_or_default();
    def.lines()
        .map(|l| l.split('#').next().unwrap_or_default().trim())
        .filter(|l| !l.is_empty() && !l.contains('='))
        .filter_map(|l| l.split_whitespace().next())
        .map(|t| t.split('[').next().unwrap_or(t).split("<=").next().unwrap_or(t))
        .filter(|t| !PRIMITIVES.contains(t))
        .map(|t| match t.split_once('/') {
            Some((p, name)) => format!("{p}/msg/{}", name.rsplit('/').next().unwrap_or(name)),
            None => format!("{package}/msg/{t}"),
        })
        .collect()
}

/// The complete `ros2msg` definition of `ty` (`package/msg/Type`): its own
/// fields, then every type it depends on, each once, after an 80-`=` line
/// and `MSG: package/msg/Type`. `None` for a type this table lacks.
pub fn ros2msg(ty: &str) -> Option<String> {
    let mut out = definition(ty)?.to_owned();
    let mut done = vec![ty.to_owned()];
    let mut todo = uses(ty, definition(ty)?);
    while let Some(t) = todo.pop() {
        if done.contains(&t) {
            continue;
        }
        let def = definition(&t)?;
        out += &format!("{}\nMSG: {t}\n{def}", "=".repeat(80));
        todo.extend(uses(&t, def));
        done.push(t);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_written_type_is_complete() {
        for (ty, _) in DEFINITIONS {
            let text = ros2msg(ty).unwrap_or_else(|| panic!("{ty} has a dependency the table lacks"));
            assert!(text.matches("MSG: ").count() == text.matches(&"=".repeat(80)).count());
        }
        let advice = ros2msg("formation_drag_msgs/msg/FormationAdvice").unwrap();
        for dep in [
            "formation_drag_msgs/msg/WingAdvice",
            "std_msgs/msg/Header",
            "builtin_interfaces/msg/Time",
        ] {
            assert_eq!(advice.matches(&format!("MSG: {dep}\n")).count(), 1, "{dep}");
        }
        assert_eq!(
            uses("geometry_msgs/msg/Pose", "Point position\n"),
            ["geometry_msgs/msg/Point"]
        );
    }
}
