# S4 without failures: 4 robots in a rhombus of side 1 m on the circle r = 4 m, T = 180 s
# (thesis chapter 4, docs/thesis_model.md section 7). Followers must hold their slots.
name: s4_nominal
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: rhombus
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
mode: failover
localization: ideal
# The generic default gains (config/profiles.yaml).
expect:
  # (measured: slot error at most 0.24 um, the leader's 0.97 um)
  - {after: 60, until: 240, max_slot_error: 0.000005}
  - {after: 60, until: 240, robot: robot0, max_tracking_error: 0.000005}
  - {always: {min_distance: 0.9, max_contacts: 0}}     # the rhombus's 1 m sides
duration: 240
