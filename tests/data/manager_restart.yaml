# The role manager is killed at t = 20 s and respawned by team.launch: no robot changes role.
name: manager_restart
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
events:
  - {t: 20, kill_node: /team/role_manager}
expect:
  - {t: 19, roles: [robot0, robot1, robot2, robot3]}
  - {t: 40, roles: [robot0, robot1, robot2, robot3]}
  - {after: 10, until: 60, max_slot_error: 0.02}
  - {always: {max_contacts: 0}}
duration: 60
