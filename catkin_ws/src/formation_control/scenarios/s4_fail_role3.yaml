# S4, thesis section 4.3: the last follower (robot3, role 3) is killed at t = 259 s:
# nobody moves; role 3 stays vacant.
name: s4_fail_role3
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
# The generic default gains (config/profiles.yaml).
events:
  - {t: 259, kill: robot3}
expect:
  - {t: 258, roles: [robot0, robot1, robot2, robot3]}
  - {t: 260, roles: [robot0, robot1, robot2, ""]}
  - {after: 60, until: 259, max_slot_error: 0.001}
  # (until the role manager drops robot3, <= 0.3 s, it is still on role 3, standing)
  - {after: 259.3, until: 300, max_slot_error: 0.001}
  - {after: 259, reformed_within: 1}
  - {after: 259, detected_within: 0.3}      # robot3's failure noticed (the role table)
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 2 cm = 0.23 m
duration: 300
