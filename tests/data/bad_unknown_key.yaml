name: bad
robots: [robot0]
trajectory: {type: circle, center: [0, 0], radius: 4.0, period: 180}
formation: {slots: []}
colour: red
duration: 10
