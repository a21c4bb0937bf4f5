# Generic scale, larger team (issue 14): seven robots on a V of six slots lose three at once,
# with the default gains. robot1, robot3 and robot5 (roles 1, 3, 5) are killed at t = 30 s;
# the four left take roles 0 - 3 (robot2 -> 1, robot4 -> 2, robot6 -> 3).
name: s7_lose_three
robots: [robot0, robot1, robot2, robot3, robot4, robot5, robot6]
profile: generic
formation: v6
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
events:
  - {t: 30, kill: robot1}
  - {t: 30, kill: robot3}
  - {t: 30, kill: robot5}
expect:
  - {t: 29, roles: [robot0, robot1, robot2, robot3, robot4, robot5, robot6]}
  - {t: 31, roles: [robot0, robot2, robot4, robot6, "", "", ""]}
  - {after: 10, until: 30, max_slot_error: 0.001}
  - {after: 30, detected_within: 0.3}
  - {after: 30, reformed_within: 15}
  - {after: 50, max_switches_per_min: 2}        # no chattering once re-formed
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 2 cm = 0.23 m
duration: 75
