# S4 (thesis section 4.3): the leader is killed near (-3.8, 1.6) after one lap, t = 259 s;
# robot1 takes the lead, robot2 -> 1, robot3 -> 2. The failed leader is brought back at
# t = 400 s and joins as a new robot, on role 3.
name: s4_leader_failure
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
events:
  - {t: 259, kill: robot0}
  - {t: 400, launch: robot0}
expect:
  - {t: 258, roles: [robot0, robot1, robot2, robot3]}
  - {t: 260, roles: [robot1, robot2, robot3, ""]}
  - {t: 401, roles: [robot1, robot2, robot3, robot0]}
  - {after: 60, until: 259, max_slot_error: 0.02}
  - {after: 330, until: 400, max_slot_error: 0.05}
  - {always: {min_distance: 0.25, max_contacts: 0}}
duration: 480
