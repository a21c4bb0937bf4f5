# E3-2 (in the simulator): 4 e-puck2 on the r = 0.4 m circle (T = 180 s), a square of side
# 0.15 m; after each lap the robot on role 1 (270 deg) takes the lead, the robots at 225 and
# 180 deg move up to 270 and 225 deg, and the former leader takes 180 deg (docs/thesis_model.md
# section 6). 4 laps, so each robot leads one lap. Experimental gains.
name: e3_2
description: 4 e-puck2, leader switch per lap
robots: [robot0, robot1, robot2, robot3]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: {rotate: {period: lap}}
# (chosen) delta 0.05 m (default 2 Rr = 0.07 m): adjacent slots are 0.15 m apart, so with the
# default Ri = Ro + Rr + delta = 0.14 m a robot reaching its slot grazed its neighbour's region
# and orbited the moving neighbour for 75 - 90 s after each switch; with Ri = 0.12 m it does not.
controller: {eps: 0.9, b: 10, k: 2.2, delta: 0.05, v_avoid: 0.03, approach: 0}
expect:
  - {t: 90, roles: [robot0, robot1, robot2, robot3]}
  - {t: 270, roles: [robot1, robot2, robot3, robot0]}
  - {t: 450, roles: [robot2, robot3, robot0, robot1]}
  - {t: 630, roles: [robot3, robot0, robot1, robot2]}
  - {after: 180, reformed_within: 50}
  - {after: 360, reformed_within: 50}
  - {after: 540, reformed_within: 50}
  - {always: {min_distance: profile, max_contacts: 0}}   # 2 Rr + 1 cm = 0.08 m
duration: 720
