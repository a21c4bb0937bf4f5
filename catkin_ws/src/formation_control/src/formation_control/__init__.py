"""ROS-free core of the formation-control stack.

Modules (none imports rospy): ``angles``, ``profiles`` (robot geometry and limits),
``kinematics`` (exact unicycle integration, wheel saturation), ``world`` (the simulator's
physics), ``trajectories``, ``tracking`` (eq. 3.12), ``posture`` (eq. 3.6-3.11),
``limit_cycle`` (eq. 3.13-3.19), ``roles`` (Algorithm 3), ``scenario`` (YAML schema).
"""
