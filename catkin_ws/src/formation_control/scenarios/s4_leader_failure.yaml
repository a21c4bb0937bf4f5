# S4 (thesis section 4.3): the leader is killed near (-3.8, 1.6) after one lap, t = 259 s;
# robot1 takes the lead, robot2 -> 1, robot3 -> 2. The failed leader is brought back at
# t = 400 s and joins as a new robot, on role 3.
name: s4_leader_failure
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
# The generic default gains (config/profiles.yaml).
events:
  - {t: 259, kill: robot0}
  - {t: 400, launch: robot0}
expect:
  - {t: 258, roles: [robot0, robot1, robot2, robot3]}
  - {t: 260, roles: [robot1, robot2, robot3, ""]}
  - {t: 401, roles: [robot1, robot2, robot3, robot0]}
  - {after: 60, until: 259, max_slot_error: 0.001}
  - {after: 259, reformed_within: 10}        # the leader's failure (issue 14)
  - {after: 330, until: 399, max_slot_error: 0.001}
  - {after: 259, detected_within: 0.3}      # robot0's failure noticed (the role table)
  # the new leader (robot1) drives onto the reference
  - {after: 275, until: 480, robot: robot1, max_tracking_error: 0.001}
  - {after: 400, joined_within: 1}           # robot0 back: on role 3
  - {after: 400, reformed_within: 70}        # ... and re-formed
  - {after: 290, until: 399, max_switches_per_min: 2}    # no chattering once re-formed
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 2 cm = 0.23 m
duration: 480
