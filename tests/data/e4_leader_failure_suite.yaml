# E4's leader failure (catkin_ws/src/formation_control/scenarios/e4_leader_failure.yaml) with
# its phases shortened for the suite, which runs it in camera mode (the camera's render and
# detection cost about 5x the rest of a run) and in hil: the leader killed at t = 100 s instead
# of after one lap, brought back at 200 s; the same expectations at the same distances from the
# events.
name: e4_leader_failure_suite
robots: [robot0, robot1, robot2, robot3]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: failover
controller: {delta: 0.05}      # as e4_leader_failure
events:
  - {t: 100, kill: robot0}
  - {t: 200, launch: robot0}
expect:
  - {t: 99, roles: [robot0, robot1, robot2, robot3]}
  - {t: 101, roles: [robot1, robot2, robot3, ""]}
  - {t: 201, roles: [robot1, robot2, robot3, robot0]}
  - {after: 60, until: 100, max_slot_error: 0.001}
  - {after: 100, reformed_within: 20, tolerance: 0.01}   # the leader's failure (issue 14)
  - {after: 150, until: 199, max_slot_error: 0.01}
  - {after: 100, detected_within: 0.3}
  - {after: 180, until: 199, robot: robot1, max_tracking_error: 0.001}
  - {after: 200, joined_within: 1}
  - {after: 200, reformed_within: 30, tolerance: 0.01}
  - {after: 140, until: 199, max_switches_per_min: 2}
  - {always: {min_distance: profile, max_contacts: 0, max_reverse: 2}}
duration: 260
