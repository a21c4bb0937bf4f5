# A short recorded run for tests/unit/test_report.py: three robots in a triangle; the follower
# on role 1 (robot1) is killed at t = 12 s, robot2 moves up 2 -> 1 and role 2 stays vacant.
# Its bag, small_kill.bag, is the run.bag of
#   rosrun formation_sim run_scenario tests/data/small_kill.yaml --out DIR
# cut to the topics the report reads and compressed:
#   rosbag filter DIR/run.bag small_kill.bag "topic.endswith('/ground_truth') or
#     topic.endswith('/controller/state') or topic in ('/team/roles', '/team/heartbeat',
#     '/sim/contacts', '/sim/stats')"
#   rosbag compress --bz2 small_kill.bag
name: small_kill
robots: [robot0, robot1, robot2]
profile: generic
formation: triangle_s3_4
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
controller: {eps: 0.5, b: 60, v_avoid: 0.3}
events:
  - {t: 12, kill: robot1}
expect:
  - {t: 11, roles: [robot0, robot1, robot2]}
  - {t: 14, roles: [robot0, robot2, ""]}
  - {after: 4, until: 12, max_slot_error: 0.05}
  - {after: 12, detected_within: 0.3}
  - {always: {min_distance: 0.21, max_contacts: 0}}
duration: 24
