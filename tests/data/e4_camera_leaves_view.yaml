# Camera mode: the team drives along a line out of the overhead camera's view (the camera is
# 0.6 m behind the start, so its view ends at x = 0.77 m). The leader's tag leaves the image
# first, at about t = 15 s: it gets no pose, reports NO_POSE and loses its role; robot1 leads
# (tests/ros/test_scenarios.py reads the exit from the ground truth and the loss from the
# role tables).
name: e4_camera_leaves_view
robots: [robot0, robot1, robot2]
profile: epuck2
formation: {slots: [{l: 0.15, phi_deg: 180}, {l: 0.3, phi_deg: 180}]}
trajectory: {type: line, start: [0.0, 0.0], heading_deg: 0, speed: 0.05}
mode: failover
localization: camera
camera: {position: [-0.6, 0.0, 2.0]}
expect:
  - {t: 10, roles: [robot0, robot1, robot2]}
  - {always: {min_distance: profile, max_contacts: 0}}
duration: 19
