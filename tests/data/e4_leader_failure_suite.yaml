# E4's leader failure (catkin_ws/src/formation_control/scenarios/e4_leader_failure.yaml) with
# its phases shortened for the suite, which runs it in camera mode (the camera's render and
# detection cost about 5x the rest of a run) and in hil: the leader killed at t = 80 s instead
# of after one lap, brought back at 160 s, the run over at 200 s; the same expectations, the
# settled windows shorter (robot1's tracking from 60 s after the failure, not 80 s).
name: e4_leader_failure_suite
robots: [robot0, robot1, robot2, robot3]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: failover
controller: {delta: 0.05}      # as e4_leader_failure
events:
  - {t: 80, kill: robot0}
  - {t: 160, launch: robot0}
expect:
  - {t: 79, roles: [robot0, robot1, robot2, robot3]}
  - {t: 81, roles: [robot1, robot2, robot3, ""]}
  - {t: 161, roles: [robot1, robot2, robot3, robot0]}
  - {after: 60, until: 80, max_slot_error: 0.001}
  - {after: 80, reformed_within: 20, tolerance: 0.01}   # the leader's failure (issue 14)
  - {after: 130, until: 159, max_slot_error: 0.01}
  - {after: 80, detected_within: 0.3}
  - {after: 140, until: 159, robot: robot1, max_tracking_error: 0.001}
  - {after: 160, joined_within: 1}
  - {after: 160, reformed_within: 30, tolerance: 0.01}
  - {after: 120, until: 159, max_switches_per_min: 2}
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}
duration: 200
