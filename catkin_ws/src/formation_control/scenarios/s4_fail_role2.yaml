# S4, thesis section 4.3: the follower on role 2 (robot2) is killed at t = 259 s:
# robot3 3 -> 2, the others keep their roles.
name: s4_fail_role2
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
# (chosen) eps 0.5, b 60, v_avoid 0.3 m/s: with the thesis's simulation gains (eps 0.9, b 2)
# the team re-forms 24 s after the leader's failure (goal 15 s). The robots moving up a role
# catch up 1 m at the 0.30 m/s wheel limit; a stiff lateral gain (k2 = b vd) and a softer
# longitudinal one (k1 = 2 eps sqrt(wd^2 + b vd^2)) bring them onto their new slots sooner.
controller: {eps: 0.5, b: 60, v_avoid: 0.3}
events:
  - {t: 259, kill: robot2}
expect:
  - {t: 258, roles: [robot0, robot1, robot2, robot3]}
  - {t: 260, roles: [robot0, robot1, robot3, ""]}
  - {after: 60, until: 259, max_slot_error: 0.001}
  - {after: 259, reformed_within: 15}
  - {after: 259, detected_within: 0.3}      # robot2's failure noticed (the role table)
  - {always: {min_distance: profile, max_contacts: 0}}   # 2 Rr + 2 cm = 0.23 m
duration: 300
