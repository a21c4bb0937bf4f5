<?xml version="1.0"?>
<package format="2">
  <name>formation_sim</name>
  <version>0.1.0</version>
  <description>
    The formation-control team's stage-like kinematic simulator (/sim) and its scenario tools:
    the scenario runner (run_scenario), bag analysis and metrics, plots, the soak generator and
    the rviz team monitor. A backend beside epuck2_driver and overhead_localization: the
    controllers cannot tell it from real robots.
  </description>
  <maintainer email="dev@formation-control.example.org">Formation Control developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>formation_control</depend>
  <exec_depend>epuck2_driver</exec_depend>
  <depend>overhead_localization</depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rospkg</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosnode</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
</package>
