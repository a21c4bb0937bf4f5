# A camera scenario with a bad camera key: team.launch stops before any node, naming it.
name: camera_bad
robots: [robot0, robot1]
profile: epuck2
formation: {slots: [{l: 0.15, phi_deg: 180}]}
trajectory: {type: circle, center: [0, 0], radius: 0.4, period: 180}
localization: camera
camera: {resolution: [1920]}
duration: 30
