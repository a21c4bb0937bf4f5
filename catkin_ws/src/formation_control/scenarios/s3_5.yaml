# S3-5: 4 robots on the line of eq. 3.21 with T = 160 s (alpha = 4.14 pi / 160, i.e. 0.115 m/s
# along 45 deg), periodic switch every 40 s: each robot leads 40 s. Adjacent slots are only
# 0.31 m apart (2 Rr = 0.21 m): the contact guard (safety.py) keeps the robots moving up a role
# from touching (without it: 3 contacts, min distance 0.143 m).
name: s3_5
robots: [robot0, robot1, robot2, robot3]
profile: generic
formation: arc_s3_5
trajectory: {type: line, start: [1, 1], heading_deg: 45, speed: 0.11495}
mode: {rotate: {period: 40}}
controller: {eps: 0.9, b: 2, k: 1.8, approach: 0}   # the thesis's simulation gains, eq. 3.12 alone
expect:
  - {t: 20, roles: [robot0, robot1, robot2, robot3]}
  - {t: 60, roles: [robot1, robot2, robot3, robot0]}
  - {t: 100, roles: [robot2, robot3, robot0, robot1]}
  - {t: 140, roles: [robot3, robot0, robot1, robot2]}
  - {always: {min_distance: profile, max_contacts: 0}}   # 2 Rr + 2 cm = 0.23 m
duration: 160
