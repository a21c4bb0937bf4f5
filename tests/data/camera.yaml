# A scenario that asks for the overhead camera: team.launch must run it with the camera or stop
# with a message, never silently in ideal mode (tests/ros/test_team_launch.py).
name: camera_request
robots: [robot0, robot1]
profile: epuck2
formation: {slots: [{l: 0.15, phi_deg: 180}]}
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
localization: camera
duration: 30
