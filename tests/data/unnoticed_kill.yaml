# small_kill with a role manager that misses the failure: its failure timeout (30 s) outlasts
# the run, so robot1 (killed at t = 12 s) stays in the role table. The run must fail on the
# role check after the kill and on the detection check (tests/ros/test_scenarios.py); roles
# come from what the role manager and the robots published, never from the kill time.
name: unnoticed_kill
robots: [robot0, robot1, robot2]
profile: generic
formation: triangle_s3_4
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
controller: {eps: 0.5, b: 60, v_avoid: 0.3}
role_manager: {failure_timeout: 30}
events:
  - {t: 12, kill: robot1}
expect:
  - {t: 11, roles: [robot0, robot1, robot2]}
  - {t: 14, roles: [robot0, robot2, ""]}
  - {after: 12, detected_within: 0.3}
  - {always: {min_distance: profile, max_contacts: 0}}
duration: 24
