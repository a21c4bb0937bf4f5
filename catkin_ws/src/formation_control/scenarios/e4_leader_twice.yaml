# E4 scale (issue 14): the leader fails twice in a row, with the default gains. robot0 fails at
# t = 40 s, robot1 takes the lead; robot1 fails 20 s later, robot2 takes it.
name: e4_leader_twice
robots: [robot0, robot1, robot2, robot3]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: failover
controller: {delta: 0.05}      # as the E4 cases: Ri = Ro + Rr + delta below the 0.15 m spacing
events:
  - {t: 40, kill: robot0}
  - {t: 60, kill: robot1}
expect:
  - {t: 39, roles: [robot0, robot1, robot2, robot3]}
  - {t: 41, roles: [robot1, robot2, robot3, ""]}
  - {t: 61, roles: [robot2, robot3, "", ""]}
  - {after: 10, until: 40, max_slot_error: 0.001}
  - {after: 40, detected_within: 0.3}
  - {after: 60, detected_within: 0.3}
  - {after: 60, reformed_within: 20, tolerance: 0.01}   # two failures 20 s apart (issue 14)
  - {after: 90, max_switches_per_min: 2}        # no chattering once re-formed
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 1 cm = 0.08 m
duration: 110
