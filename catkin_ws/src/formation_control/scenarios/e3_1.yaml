# E3-1 (in the simulator): an e-puck2 on the r = 0.4 m circle avoids a static e-puck2 at
# (-0.18, -0.36) (modelled as a disc of the e-puck2's radius). Experimental gains.
name: e3_1
description: e-puck2 avoids a static e-puck2
robots: [robot0]
profile: epuck2
formation: {slots: []}
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
obstacles: [{x: -0.18, y: -0.36, r: 0.035}]
initial_poses: {robot0: {x: 0.41, y: -0.01, theta_deg: 90}}   # (chosen) near the path
controller: {eps: 0.9, b: 10, k: 2.2, v_avoid: 0.03, approach: 0}   # the thesis's experiments
expect:
  - {always: {min_obstacle_clearance: 0.05, max_contacts: 0}}   # d - Ro - Rr
  - {after: 235, until: 270, robot: robot0, max_tracking_error: 0.01}
duration: 270
