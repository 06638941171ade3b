<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- formation_drag_node and the formation-drag CLI as a ROS 2 package, built
     by colcon-ros-cargo (`cargo ament-build`): lib/formation_drag_ros/ holds
     both executables (ros2 run), share/formation_drag_ros/ the parameters
     file, the scenes and the launch file (Cargo.toml, [package.metadata.ros]).
     The node is pure Rust (ros2-client, RustDDS): it builds against no ROS
     package. The exec_depends are what its users need: the messages it
     publishes, for their subscribers, and launch_ros for the launch file. -->
<package format="3">
  <name>formation_drag_ros</name>
  <version>0.1.0</version>
  <description>ROS 2 node advising a formation of aircraft where to fly to cut induced drag (lifting-line model, in and out of ground effect), with rosbag2 replay and a CLI.</description>
  <maintainer email="dev@formation-drag.invalid">formation_drag developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>formation_drag_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <export>
    <build_type>ament_cargo</build_type>
  </export>
</package>
