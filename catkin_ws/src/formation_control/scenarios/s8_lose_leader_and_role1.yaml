# Generic scale, larger team (issue 14): eight robots on the chevron of seven slots lose the
# leader and role 1 together, with the default gains. robot0 and robot1 are killed at t = 30 s;
# robot2 takes the lead and goes round the failed leader, which stands on the reference.
name: s8_lose_leader_and_role1
robots: [robot0, robot1, robot2, robot3, robot4, robot5, robot6, robot7]
profile: generic
formation: chevron7
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
events:
  - {t: 30, kill: robot0}
  - {t: 30, kill: robot1}
expect:
  - {t: 29, roles: [robot0, robot1, robot2, robot3, robot4, robot5, robot6, robot7]}
  - {t: 31, roles: [robot2, robot3, robot4, robot5, robot6, robot7, "", ""]}
  - {after: 10, until: 30, max_slot_error: 0.001}
  - {after: 30, detected_within: 0.3}
  - {after: 30, reformed_within: 15}
  - {after: 50, max_switches_per_min: 2}        # no chattering once re-formed
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}   # 2 Rr + 2 cm = 0.23 m
duration: 75
