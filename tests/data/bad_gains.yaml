# A controller value no controller can use: run_scenario and team.launch stop at load, naming
# the key (before this check the controller node died at its start and the runner waited 90 s)
name: bad_gains
robots: [robot0]
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
controller: {eps: fast}
duration: 10
