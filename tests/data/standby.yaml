# Five robots for four roles: robot4 waits in standby (at its parking place, off the path) and
# takes the first free role, role 3, when robot1 fails at t = 30 s (robot2 2 -> 1, robot3 3 -> 2).
name: standby
robots: [robot0, robot1, robot2, robot3, robot4]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
# the generic default gains (config/profiles.yaml), as the S4 scenarios
events:
  - {t: 30, kill: robot1}
expect:
  - {t: 29, roles: [robot0, robot1, robot2, robot3]}
  - {t: 31, roles: [robot0, robot2, robot3, robot4]}
  - {after: 30, detected_within: 0.3}
  - {after: 30, reformed_within: 40}
  - {always: {min_distance: 0.25, max_contacts: 0}}
duration: 90
