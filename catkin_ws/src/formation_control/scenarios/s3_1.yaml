# S3-1 (thesis Fig. 3.8-3.10): one robot on a circle avoids one obstacle.
name: s3_1
description: one robot, one obstacle on the circle
robots: [robot0]
profile: generic
formation: {slots: []}
trajectory: {type: circle, center: [7, 7], radius: 4.0, period: 160}
obstacles: [{x: 7, y: 11, r: 0.14}]      # on the path (chosen: the thesis does not give it)
initial_poses: {robot0: {x: 11.3, y: 6.8, theta_deg: 90}}   # (chosen) "near the path"
controller: {eps: 0.9, b: 2, k: 1.8, approach: 0}   # the thesis's simulation gains, eq. 3.12 alone
expect:
  - {always: {min_obstacle_clearance: 0.09, max_contacts: 0}}   # d - Ro - Rr (runs: 0.10 m)
  - {after: 80, until: 160, robot: robot0, max_tracking_error: 0.01}   # back under 1 cm
duration: 160
