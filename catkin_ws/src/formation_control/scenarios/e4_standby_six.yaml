# E4 scale with standby robots (issue 14): six e-puck2 on the square's four roles, robot4 and
# robot5 parked clear of the path (formation_control.parking), with the default gains. A middle
# role fails (robot2, role 2, at t = 40 s): robot3 moves up, robot4 leaves its parking place for
# role 3. Then the leader fails (robot0, t = 80 s): robot1 leads, the others move up, robot5
# takes role 3.
name: e4_standby_six
robots: [robot0, robot1, robot2, robot3, robot4, robot5]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: failover
controller: {delta: 0.05}      # as the E4 cases: Ri = Ro + Rr + delta below the 0.15 m spacing
events:
  - {t: 40, kill: robot2}
  - {t: 80, kill: robot0}
expect:
  - {t: 39, roles: [robot0, robot1, robot2, robot3]}
  - {t: 41, roles: [robot0, robot1, robot3, robot4]}
  - {t: 81, roles: [robot1, robot3, robot4, robot5]}
  - {after: 10, until: 40, max_slot_error: 0.001}
  - {after: 40, detected_within: 0.3}
  - {after: 40, reformed_within: 30, tolerance: 0.01}   # a standby robot in role 3
  - {after: 80, detected_within: 0.3}
  - {after: 80, reformed_within: 20, tolerance: 0.01}   # the leader's failure
  - {after: 110, max_switches_per_min: 2}       # no chattering once re-formed (a minute)
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 1 cm = 0.08 m
duration: 170
