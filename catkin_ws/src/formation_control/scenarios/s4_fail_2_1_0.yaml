# S4, thesis section 4.3: roles 2, 1 and 0 fail in turn (robot2 at t = 259 s, robot1 at
# 300 s (chosen), robot0 at 340 s (chosen)): robot3 moves up 3 -> 2 -> 1 -> 0 and ends alone,
# leading on the reference past the three failed robots.
name: s4_fail_2_1_0
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
# The generic default gains (config/profiles.yaml).
events:
  - {t: 259, kill: robot2}
  - {t: 300, kill: robot1}
  - {t: 340, kill: robot0}
expect:
  - {t: 258, roles: [robot0, robot1, robot2, robot3]}
  - {t: 260, roles: [robot0, robot1, robot3, ""]}
  - {t: 301, roles: [robot0, robot3, "", ""]}
  - {t: 341, roles: [robot3, "", "", ""]}
  - {after: 259, reformed_within: 15}
  - {after: 300, reformed_within: 15}
  - {after: 360, until: 380, robot: robot3, max_tracking_error: 0.05}
  - {after: 259, detected_within: 0.3}      # robot2's failure noticed (the role table)
  - {after: 300, detected_within: 0.3}      # robot1's failure noticed (the role table)
  - {after: 340, detected_within: 0.3}      # robot0's failure noticed (the role table)
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 2 cm = 0.23 m
duration: 380
