rosbag2_bagfile_information:
  version: 8
  storage_identifier: mcap
  relative_file_paths:
  - formation3_2s_replay_0.mcap
  duration:
    nanoseconds: 1950000000
  starting_time:
    nanoseconds_since_epoch: 1000000000
  message_count: 360
  topics_with_message_count:
  - topic_metadata:
      name: /drag_advice
      type: formation_drag_msgs/msg/FormationAdvice
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 40
  - topic_metadata:
      name: /lead/drag_ratio
      type: std_msgs/msg/Float64
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 40
  - topic_metadata:
      name: /left1/drag_ratio
      type: std_msgs/msg/Float64
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 40
  - topic_metadata:
      name: /right1/drag_ratio
      type: std_msgs/msg/Float64
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 40
  - topic_metadata:
      name: /lead/recommended_offset
      type: geometry_msgs/msg/Vector3Stamped
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 40
  - topic_metadata:
      name: /left1/recommended_offset
      type: geometry_msgs/msg/Vector3Stamped
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 40
  - topic_metadata:
      name: /right1/recommended_offset
      type: geometry_msgs/msg/Vector3Stamped
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 40
  - topic_metadata:
      name: /diagnostics
      type: diagnostic_msgs/msg/DiagnosticArray
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 40
  - topic_metadata:
      name: /drag_markers
      type: visualization_msgs/msg/MarkerArray
      serialization_format: cdr
      offered_qos_profiles: ''
      type_description_hash: ''
    message_count: 40
  compression_format: ''
  compression_mode: ''
  files:
  - path: formation3_2s_replay_0.mcap
    starting_time:
      nanoseconds_since_epoch: 1000000000
    duration:
      nanoseconds: 1950000000
    message_count: 360
  custom_data: null
  ros_distro: jazzy
