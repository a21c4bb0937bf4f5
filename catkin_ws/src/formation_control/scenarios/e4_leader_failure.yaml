# E4 (in the simulator, e-puck2 profile): as S4 (thesis section 4.3) on the r = 0.4 m
# circle with the square of side 0.15 m (docs/thesis_model.md section 7). The S4 case:
# the leader is killed after one lap, t = 259 s;
# robot1 takes the lead, robot2 -> 1, robot3 -> 2. The failed leader is brought back at
# t = 400 s and joins as a new robot, on role 3.
name: e4_leader_failure
robots: [robot0, robot1, robot2, robot3]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: failover
# The e-puck2 default gains (config/profiles.yaml); delta 0.05 m as E3-2: the square's adjacent
# slots are 0.15 m apart, so the region of influence Ri = Ro + Rr + delta must stay below that.
controller: {delta: 0.05}
events:
  - {t: 259, kill: robot0}
  - {t: 400, launch: robot0}
expect:
  - {t: 258, roles: [robot0, robot1, robot2, robot3]}
  - {t: 260, roles: [robot1, robot2, robot3, ""]}
  - {t: 401, roles: [robot1, robot2, robot3, robot0]}
  - {after: 60, until: 259, max_slot_error: 0.001}
  - {after: 259, reformed_within: 20, tolerance: 0.01}   # the leader's failure (issue 14)
  - {after: 330, until: 399, max_slot_error: 0.01}
  - {after: 259, detected_within: 0.3}      # robot0's failure noticed (the role table)
  # the new leader (robot1) drives onto the reference (it leaves it by up to 0.19 m when the
  # rejoining robot0 drives through the formation after 400 s)
  - {after: 380, until: 399, robot: robot1, max_tracking_error: 0.001}
  - {after: 400, joined_within: 1}           # robot0 back: on role 3
  - {after: 400, reformed_within: 30, tolerance: 0.01}   # ... and re-formed (issue 14)
  - {after: 300, until: 399, max_switches_per_min: 2}    # no chattering once re-formed
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 1 cm = 0.08 m
duration: 480
