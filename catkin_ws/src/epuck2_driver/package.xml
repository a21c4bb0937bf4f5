<?xml version="1.0"?>
<package format="2">
  <name>epuck2_driver</name>
  <version>0.1.0</version>
  <description>
    The e-puck2 Wi-Fi driver (/&lt;robot&gt;/epuck2_driver: mobile_base/cmd_vel to the robot's TCP
    protocol, odometry, sensors, driver/status) with a command watchdog, a stop packet on
    shutdown and reconnection, and a firmware emulator speaking the same protocol. Independent
    of the formation-control packages.
  </description>
  <maintainer email="dev@formation-control.example.org">Formation Control developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
</package>
