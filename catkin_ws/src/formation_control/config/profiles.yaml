# Robot profiles: the one source of truth for robot geometry and limits (SI units, REP 103).
# Loaded by formation_control.profiles; used by the simulator and the controllers alike.
epuck2:
  # ../shared/reference/epuck2_wifi_protocol.md section 2 (e-puck.org, firmware motors.h).
  radius: 0.035               # body radius [m] (GCtronic driver ROBOT_RADIUS)
  wheel_diameter: 0.041       # [m]
  axle: 0.053                 # wheel separation [m]
  steps_per_rev: 1000         # motor steps per wheel revolution
  wheel_limit_steps: 1000     # nominal wheel speed limit [steps/s] (1 rev/s)
  wheel_clamp_steps: 1100     # the firmware's clamp MOTOR_SPEED_LIMIT [steps/s]
  accel_limit: null           # wheel acceleration limit [m/s^2]; null = none
generic:
  # thesis_model.md section 7: a TurtleBot3-sized robot with headroom.
  radius: 0.105
  wheel_diameter: 0.066
  axle: 0.16
  wheel_limit: 0.30           # wheel speed limit [m/s]
  accel_limit: null
