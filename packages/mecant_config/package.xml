<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>mecant_config</name>
  <version>0.1.0</version>
  <description>The MECANT I machine: its parameters (mecant1.yaml, their schema and ROS declaration helpers), its leg geometry (kinematics, App. A) and the graph's lockstep timing, shared by every package.</description>
  <maintainer email="mecant@example.org">MECANT I force-control developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
