<?xml version="1.0"?>
<package format="2">
  <name>formation_control</name>
  <version>0.1.0</version>
  <description>
    Leader-follower formation control that survives robot failures: per-robot Lyapunov tracking
    controller, limit-cycle obstacle avoidance, role manager, scenario runner, and the team's
    kinematic simulator (/sim).
  </description>
  <maintainer email="dev@formation-control.example.org">Formation Control developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
</package>
