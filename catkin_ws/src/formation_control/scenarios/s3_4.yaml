# S3-4: 3 robots on the circle of eq. 3.20 (the thesis text says eq. 3.21 but describes the
# circle), periodic leader switch every T/3 = 60 s: robot0 leads the first third, robot1 the
# second, robot2 the last (docs/thesis_model.md section 6).
name: s3_4
robots: [robot0, robot1, robot2]
profile: generic
formation: triangle_s3_4
trajectory: {type: circle, center: [7, 7], radius: 4.0, period: 180}
mode: {rotate: {period: 60}}
controller: {eps: 0.9, b: 2, k: 1.8, approach: 0}   # the thesis's simulation gains, eq. 3.12 alone
expect:
  - {t: 30, roles: [robot0, robot1, robot2]}
  - {t: 90, roles: [robot1, robot2, robot0]}
  - {t: 150, roles: [robot2, robot0, robot1]}
  - {after: 95, until: 120, max_slot_error: 0.02}    # re-formed after the first switch
  - {after: 155, until: 180, max_slot_error: 0.02}   # and after the second
  - {always: {min_distance: profile, max_contacts: 0}}   # 2 Rr + 2 cm = 0.23 m
duration: 180
