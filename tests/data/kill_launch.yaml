# Runner events: robot3's controller is killed at t = 20 s and started again at t = 40 s.
# The role manager leaves role 3 vacant and gives it back to robot3 when it is up again.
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
  - {after: 20, detected_within: 0.3}
  - {after: 40, joined_within: 1}
  - {always: {min_distance: profile, max_contacts: 0}}
duration: 60
