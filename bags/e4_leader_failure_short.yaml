# bags/e4_leader_failure_hil.bag: scenarios/e4_leader_failure.yaml (e-puck2 profile) shortened so
# that its bag stays under 5 MB, run with --sim hil (drivers, TCP, firmware emulators): the leader
# killed after 60 s instead of 259 s, no relaunch.
name: e4_leader_failure_short
robots: [robot0, robot1, robot2, robot3]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: failover
controller: {delta: 0.05}          # the e-puck2 default gains (config/profiles.yaml)
events:
  - {t: 60, kill: robot0}
expect:
  - {t: 59, roles: [robot0, robot1, robot2, robot3]}
  - {t: 61, roles: [robot1, robot2, robot3, ""]}
  - {after: 40, until: 60, max_slot_error: 0.001}
  - {after: 60, reformed_within: 60}
  - {after: 60, detected_within: 0.3}
  - {always: {min_distance: profile, max_contacts: 0}}
duration: 100
