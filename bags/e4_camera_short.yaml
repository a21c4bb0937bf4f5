# bags/e4_camera.bag: E4 (e-puck2 square on the r = 0.4 m circle) in camera mode for 12 s: the
# simulator renders the overhead camera (1920x1080, f = 1400 px, 2 m up, blur 0.5 px) and
# /overhead_localization gives every pose. Noise 0, so that the images compress (about 7 kB a
# frame with bz2; with the issue's 2.5 grey levels each would take 1 MB): the image replay
# (tests/unit/test_replay_camera.py) measures the localization on these frames.
name: e4_camera_short
robots: [robot0, robot1, robot2, robot3]
profile: epuck2
formation: square_epuck
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
mode: failover
controller: {delta: 0.05}          # the e-puck2 default gains (config/profiles.yaml)
localization: camera
camera: {noise: 0}
expect:
  - {t: 10, roles: [robot0, robot1, robot2, robot3]}
  - {after: 2, until: 12, max_slot_error: 0.002}
  - {always: {min_distance: profile, max_contacts: 0}}
duration: 12
