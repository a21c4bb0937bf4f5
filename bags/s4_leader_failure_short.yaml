# bags/s4_leader_failure.bag: thesis S4 (scenarios/s4_leader_failure.yaml) shortened so that its
# bag stays under 5 MB: the same team, gains and reference, the leader killed after 60 s (in
# steady state, instead of after one lap at 259 s) and brought back at 90 s.
name: s4_leader_failure_short
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
events:
  - {t: 60, kill: robot0}
  - {t: 90, launch: robot0}
expect:
  - {t: 59, roles: [robot0, robot1, robot2, robot3]}
  - {t: 61, roles: [robot1, robot2, robot3, ""]}
  - {t: 91, roles: [robot1, robot2, robot3, robot0]}
  - {after: 40, until: 60, max_slot_error: 0.001}
  - {after: 60, reformed_within: 15}
  - {after: 60, detected_within: 0.3}
  - {after: 90, joined_within: 1}
  - {always: {min_distance: profile, max_contacts: 0}}
duration: 120
