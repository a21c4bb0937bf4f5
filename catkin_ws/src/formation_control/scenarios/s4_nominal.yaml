# S4 without failures: 4 robots in a rhombus of side 1 m on the circle r = 4 m, T = 180 s
# (thesis chapter 4, docs/thesis_model.md section 7). Followers must hold their slots.
name: s4_nominal
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
localization: ideal
# (chosen) eps 0.5, b 60, v_avoid 0.3 m/s: with the thesis's simulation gains (eps 0.9, b 2)
# the team re-forms 24 s after the leader's failure (goal 15 s). The robots moving up a role
# catch up 1 m at the 0.30 m/s wheel limit; a stiff lateral gain (k2 = b vd) and a softer
# longitudinal one (k1 = 2 eps sqrt(wd^2 + b vd^2)) bring them onto their new slots sooner.
controller: {eps: 0.5, b: 60, v_avoid: 0.3}
expect:
  # (measured: slot error at most 0.24 um, the leader's 0.97 um)
  - {after: 60, until: 240, max_slot_error: 0.000005}
  - {after: 60, until: 240, robot: robot0, max_tracking_error: 0.000005}
  - {always: {min_distance: 0.9, max_contacts: 0}}     # the rhombus's 1 m sides
duration: 240
