<?xml version="1.0"?>
<package format="2">
  <name>formation_control</name>
  <version>0.1.0</version>
  <description>
    Leader-follower formation control that survives robot failures: the ROS-free control core
    (trajectories, Lyapunov tracking, follower postures, limit-cycle avoidance, role
    assignment), the per-robot controller and the role manager nodes, the team bring-up, the
    scenario, roster and formation schemas and files, and the team messages. The simulator
    (formation_sim), the e-puck2 driver and the overhead localization are its backends.
  </description>
  <maintainer email="dev@formation-control.example.org">Formation Control developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rospkg</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
</package>
