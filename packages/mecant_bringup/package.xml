<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>mecant_bringup</name>
  <version>0.1.0</version>
  <description>Brings up the MECANT I graph (simulator, six leg controllers, body controller), closed-loop runs, joystick input and rosbag recording.</description>
  <maintainer email="mecant@example.org">MECANT I force-control developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>mecant_msgs</exec_depend>
  <exec_depend>mecant_config</exec_depend>
  <exec_depend>mecant_leg_ctrl</exec_depend>
  <exec_depend>mecant_body_ctrl</exec_depend>
  <exec_depend>mecant_sim</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-pytest</exec_depend>
  <exec_depend>python3-zstandard</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- *-pip: PyPI only; tools/setup.sh installs the pinned wheels of requirements.txt -->
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-foxglove-sdk-pip</exec_depend>
  <exec_depend>python3-websockets</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
