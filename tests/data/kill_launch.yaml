# Runner events: robot3's controller is killed at t = 20 s and started again at t = 40 s.
# (Static roles from the join order: the role manager arrives with its own issue.)
name: kill_launch
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
events:
  - {t: 20, kill: robot3}
  - {t: 40, launch: robot3}
expect:
  - {t: 30, roles: [robot0, robot1, robot2, ""]}
  - {t: 50, roles: [robot0, robot1, robot2, robot3]}
  - {always: {max_contacts: 0}}
duration: 60
