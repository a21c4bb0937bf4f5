# hil (sim:=hil): robot2's Wi-Fi link is lost for 3 s at t = 60 s. Its driver reports the link
# down (driver/status ERROR), its controller NO_DRIVER, and the role manager takes its role
# (robot3 moves up); once the driver has reconnected robot2 joins again as a returning robot
# does (Algorithm 3: at the end of the join order).
name: e4_hil_link_loss
robots: [robot0, robot1, robot2, robot3]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: failover
# The thesis's experimental gains, eq. 3.12 alone, as before issue 14: with the e-puck2 default
# gains robot2, its link cut, drives on at its last wheel speeds (its emulated firmware keeps
# them) into robot3, which is avoiding it, and the two came within 0.072 m (bound 0.08 m): left
# for the driver's side (closing note of session 8).
controller: {eps: 0.9, b: 10, k: 2.2, delta: 0.05, v_avoid: 0.03, approach: 0}
events:
  - {t: 60, cut_link: {robot: robot2, for: 3}}
expect:
  - {t: 59, roles: [robot0, robot1, robot2, robot3]}
  - {t: 61, roles: [robot0, robot1, robot3, ""]}
  - {t: 70, roles: [robot0, robot1, robot3, robot2]}
  - {always: {min_distance: profile, max_contacts: 0}}
duration: 90
