# S4, thesis section 4.3: the follower on role 1 (robot1) is killed after one lap (t = 259 s).
# The leader keeps its role; robot2 2 -> 1, robot3 3 -> 2.
name: s4_fail_role1
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
# The generic default gains (config/profiles.yaml).
events:
  - {t: 259, kill: robot1}
expect:
  - {t: 258, roles: [robot0, robot1, robot2, robot3]}
  - {t: 260, roles: [robot0, robot2, robot3, ""]}
  - {after: 60, until: 259, max_slot_error: 0.001}
  - {after: 259, reformed_within: 15}
  - {after: 259, detected_within: 0.3}      # robot1's failure noticed (the role table)
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 2 cm = 0.23 m
duration: 300
