"""formation_control: the control core of the formation-control stack, one module a concern.

None of these modules imports rospy (``rviz_markers`` builds messages, nothing more) but
``ros_node``, the nodes' shared start; the nodes in ``nodes/`` are the ROS side: parameters in,
topics out.

Control (the thesis):
  kinematics          unicycle / differential-drive model (eq. 3.2): sinc, exact arcs, wheels, saturation
  angles              angle wrapping, yaw from a quaternion
  trajectories        the leader's reference trajectories: circle, line, lemniscate (section 3.4)
  tracking            the Lyapunov tracking controller (eq. 3.3 - 3.5, 3.12)
  posture             followers' desired postures from the leader (eq. 3.6 - 3.11), leader filter
  limit_cycle         limit-cycle obstacle avoidance (eq. 3.13 - 3.19, Algorithms 1 - 2)
  safety              the contact guard under the limit cycles (not in the thesis)
  formation_controller one robot's law: role -> desired posture -> avoidance or tracking -> wheels
  roles               role assignment (Algorithm 3) and the periodic leader switch
Nodes' logic (ROS-free, as the nodes run it):
  robot_controller    the controller node's tick: team view, health, formation controller
  team_view           one robot's role, leader state and obstacles from what it heard
  health              a controller's pose and driver watchdogs (heartbeat health)
  membership          the role manager: failure detector, start or rebuild, rotation schedule
  launch_modes        sim, hil or real: who provides what, what is installed
  launch_xml          the per-robot launch XML that /team/bringup starts
  rviz_markers        visualization_msgs markers for the controller and the monitor
  colours             role colours
  ros_node            init_node for the nodes: leave the master completely on shutdown
Team data:
  schema              the checks of every team file and their one error type
  scenario            scenario files (docs/INTERFACE.md "Scenarios")
  roster              roster files (robots, tags, addresses, machines)
  team                the team a launch runs: scenario + roster or robot count + formation
  profiles            robot profiles from config/profiles.yaml (geometry, limits, default gains)
  paths               where config/ and scenarios/ are (through rospkg)
"""
