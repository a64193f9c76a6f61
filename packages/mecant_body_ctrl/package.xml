<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>mecant_body_ctrl</name>
  <version>0.1.0</version>
  <description>Body force reference (Ch. 4.1-4.2), leg force distribution (4.3) and feasibility handling (6.1) of MECANT I.</description>
  <maintainer email="mecant@example.org">MECANT I force-control developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>mecant_msgs</exec_depend>
  <exec_depend>mecant_config</exec_depend>
  <exec_depend>mecant_leg_ctrl</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <!-- *-pip: PyPI only; tools/setup.sh installs the pinned wheels of requirements.txt -->
  <exec_depend>python3-osqp-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
