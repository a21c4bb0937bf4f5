# S3-2: one robot on the line of eq. 3.21 (x = y = 1 + alpha t, alpha = 4.14 pi / T, T = 100 s,
# i.e. 0.184 m/s along 45 deg) avoids two obstacles.
name: s3_2
description: one robot, a line, two obstacles
robots: [robot0]
profile: generic
formation: {slots: []}
trajectory: {type: line, start: [1, 1], heading_deg: 45, speed: 0.18392}
obstacles: [{x: 5, y: 5, r: 0.14}, {x: 10, y: 10, r: 0.14}]
initial_poses: {robot0: {x: 0.5, y: 1.0, theta_deg: 45}}
controller: {eps: 0.9, b: 2, k: 1.8, approach: 0}   # the thesis's simulation gains, eq. 3.12 alone
expect:
  - {always: {min_obstacle_clearance: 0.09, max_contacts: 0}}   # d - Ro - Rr (runs: 0.10 m)
  - {after: 55, until: 60, robot: robot0, max_tracking_error: 0.01}    # between the obstacles
  - {after: 95, until: 110, robot: robot0, max_tracking_error: 0.01}   # after the second
duration: 110
