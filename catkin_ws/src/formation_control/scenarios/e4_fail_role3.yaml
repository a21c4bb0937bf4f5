# E4 (in the simulator, e-puck2 profile): as S4 (thesis section 4.3) on the r = 0.4 m
# circle with the square of side 0.15 m (docs/thesis_model.md section 7). The S4 case:
# S4, thesis section 4.3: the last follower (robot3, role 3) is killed at t = 259 s:
# nobody moves; role 3 stays vacant.
name: e4_fail_role3
robots: [robot0, robot1, robot2, robot3]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: failover
# The e-puck2 default gains (config/profiles.yaml); delta 0.05 m as E3-2: the square's adjacent
# slots are 0.15 m apart, so the region of influence Ri = Ro + Rr + delta must stay below that.
controller: {delta: 0.05}
events:
  - {t: 259, kill: robot3}
expect:
  - {t: 258, roles: [robot0, robot1, robot2, robot3]}
  - {t: 260, roles: [robot0, robot1, robot2, ""]}
  - {after: 60, until: 259, max_slot_error: 0.001}
  # (until the role manager drops robot3, <= 0.3 s, it is still on role 3, standing)
  - {after: 259.3, until: 300, max_slot_error: 0.001}
  - {after: 259, reformed_within: 1, tolerance: 0.01}    # nobody moves up: at once
  - {after: 259, detected_within: 0.3}      # robot3's failure noticed (the role table)
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 1 cm = 0.08 m
duration: 300
