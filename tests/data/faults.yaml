# The runner's fault events: robot2's body freezes at t = 20 s (it ignores its commands, its
# controller runs on and keeps its role); robot3's localization drops for 3 s at t = 30 s: its
# controller stops the robot and reports NO_POSE, the role manager takes its role, and it joins
# again as a new robot when its pose is back.
name: faults
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
controller: {eps: 0.5, b: 60, v_avoid: 0.3}
events:
  - {t: 20, freeze: robot2}
  - {t: 30, drop_localization: {robot: robot3, for: 3}}
expect:
  - {t: 29, roles: [robot0, robot1, robot2, robot3]}
  - {t: 32, roles: [robot0, robot1, robot2, ""]}
  - {t: 40, roles: [robot0, robot1, robot2, robot3]}
  - {always: {max_contacts: 0}}
duration: 45
