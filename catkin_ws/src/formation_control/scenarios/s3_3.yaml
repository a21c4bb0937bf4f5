# S3-3: one robot on the circle of S3-1 avoids three obstacles on the path.
name: s3_3
description: one robot, a circle, three obstacles
robots: [robot0]
profile: generic
formation: {slots: []}
trajectory: {type: circle, center: [7, 7], radius: 4.0, period: 160}   # T (chosen, as S3-1)
obstacles: [{x: 11, y: 7, r: 0.14}, {x: 3, y: 7, r: 0.14}, {x: 7, y: 3, r: 0.14}]
initial_poses: {robot0: {x: 11.2, y: 6.5, theta_deg: 90}}   # (chosen) (11, 7) is on the path at t = 0
controller: {eps: 0.9, b: 2, k: 1.8, approach: 0}   # the thesis's simulation gains, eq. 3.12 alone
expect:
  - {always: {min_obstacle_clearance: 0.09, max_contacts: 0}}   # d - Ro - Rr (runs: 0.10 m)
  - {after: 40, until: 70, robot: robot0, max_tracking_error: 0.01}     # after (11, 7)
  - {after: 108, until: 114, robot: robot0, max_tracking_error: 0.01}   # after (3, 7)
  - {after: 148, until: 154, robot: robot0, max_tracking_error: 0.01}   # after (7, 3)
duration: 156
