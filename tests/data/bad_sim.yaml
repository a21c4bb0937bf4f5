# A simulator option /sim cannot use: run_scenario stops at load, naming the key
name: bad_sim
robots: [robot0]
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
sim: {physics_rate: -100}
duration: 10
