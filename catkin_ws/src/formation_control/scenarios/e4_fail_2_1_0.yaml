# E4 (in the simulator, e-puck2 profile): as S4 (thesis section 4.3) on the r = 0.4 m
# circle with the square of side 0.15 m (docs/thesis_model.md section 7). The S4 case:
# S4, thesis section 4.3: roles 2, 1 and 0 fail in turn (robot2 at t = 259 s, robot1 at
# 300 s (chosen), robot0 at 340 s (chosen)): robot3 moves up 3 -> 2 -> 1 -> 0 and ends alone,
# leading on the reference past the three failed robots.
name: e4_fail_2_1_0
robots: [robot0, robot1, robot2, robot3]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: failover
# The e-puck2 default gains (config/profiles.yaml); delta 0.05 m as E3-2: the square's adjacent
# slots are 0.15 m apart, so the region of influence Ri = Ro + Rr + delta must stay below that.
controller: {delta: 0.05}
events:
  - {t: 259, kill: robot2}
  - {t: 300, kill: robot1}
  - {t: 340, kill: robot0}
expect:
  - {t: 258, roles: [robot0, robot1, robot2, robot3]}
  - {t: 260, roles: [robot0, robot1, robot3, ""]}
  - {t: 301, roles: [robot0, robot3, "", ""]}
  - {t: 341, roles: [robot3, "", "", ""]}
  - {after: 259, reformed_within: 10, tolerance: 0.01}   # a follower's failure (issue 14)
  - {after: 300, reformed_within: 10, tolerance: 0.01}
  - {after: 440, until: 460, robot: robot3, max_tracking_error: 0.02}   # (slow at this scale)
  - {after: 259, detected_within: 0.3}      # robot2's failure noticed (the role table)
  - {after: 300, detected_within: 0.3}      # robot1's failure noticed (the role table)
  - {after: 340, detected_within: 0.3}      # robot0's failure noticed (the role table)
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 1 cm = 0.08 m
duration: 460
