# Robot profiles: the one source of truth for robot geometry, limits and default controller
# gains (SI units, REP 103). Loaded by formation_control.profiles; used by the simulator and the
# controllers alike.
# gains: the defaults of a scenario's `controller:` keys of the same names (a scenario overrides
# them): eps, b of the tracking controller (eq. 3.12; b [1/m^2]), k the limit-cycle orientation
# gain [1/s] (eq. 3.16), v_avoid the nominal speed on a limit cycle [m/s].
# min_distance_margin [m]: the profile's distance bound is 2 Rr + this margin, the closest two
# robots' centres may come in a run (scenario `always: {min_distance: profile}`, and the runner's
# check of a team that gives no bound of its own). The contact guard keeps 2 Rr + 2 cm.
# reverse_distance [m]: a robot with a role further than this from its desired posture (slot, or
# the reference for the leader) turns towards it and drives forward (scenario
# `always: {max_reverse: S}`: no such robot drives backwards for more than S s).
epuck2:
  # e-puck.org mechanics page, the e-puck2 firmware (motors.h) and GCtronic's ROS driver.
  radius: 0.035               # body radius [m] (GCtronic driver ROBOT_RADIUS)
  wheel_diameter: 0.041       # [m]
  axle: 0.053                 # wheel separation [m]
  steps_per_rev: 1000         # motor steps per wheel revolution
  wheel_limit_steps: 1000     # nominal wheel speed limit [steps/s] (1 rev/s)
  wheel_clamp_steps: 1100     # the firmware's clamp MOTOR_SPEED_LIMIT [steps/s]
  accel_limit: null           # wheel acceleration limit [m/s^2]; null = none
  min_distance_margin: 0.01   # 2 Rr + 1 cm = 0.08 m (the square's 0.15 m slots leave little)
  reverse_distance: 0.1       # issue 14 at e-puck2 scale (slots 0.15 m apart)
  # the tag the overhead camera sees when no roster gives one (INTERFACE "Roster, tags and
  # camera"), and the lab's camera (scenario key camera:, formation_control.camera_setup):
  # the issue's render, 1920x1080 at f = 1400 px from 2 m sees 2.7 m x 1.5 m of floor
  tag: {size: 0.04, height: 0.05}
  camera: {z: 2.0, resolution: [1920, 1080], f: 1400}
  gains:                      # the thesis's experiments (e-puck2): eps 0.9, b 10, k 2.2
    eps: 0.9
    b: 10.0
    k: 2.2
    # 2x the E-scenario reference of 0.014 m/s and 1.4x its fastest slot, ~23 % of the
    # 0.129 m/s wheel limit, leaving room to turn
    v_avoid: 0.03
generic:
  # The thesis does not name its simulated robot; its 4 m circles need 0.14-0.18 m/s on the
  # slots and more to catch up after a failure: a TurtleBot3-sized robot with headroom.
  radius: 0.105
  wheel_diameter: 0.066
  axle: 0.16
  wheel_limit: 0.30           # wheel speed limit [m/s]
  accel_limit: null
  min_distance_margin: 0.02   # 2 Rr + 2 cm = 0.23 m, what the contact guard keeps
  reverse_distance: 0.5       # issue 14 at generic scale (S4: a rhombus of side 1 m)
  # the 4 m circles with 1 m slots need about 10 m x 10 m of floor: 16 m up at f = 1400 px
  # (18 m x 10 m), where a 0.3 m tag spans 26 px as the e-puck2's 4 cm tag spans 28 px from 2 m
  tag: {size: 0.3, height: 0.2}
  camera: {z: 16.0, resolution: [1920, 1080], f: 1400}
  gains:                      # the thesis's simulations: eps 0.9, b 2, k 1.8
    eps: 0.9
    b: 2.0
    k: 1.8
    # above the reference's 0.14-0.18 m/s so that an avoiding robot that fell behind loses no
    # more ground (a kinematic prototype re-formed S4 with it); on the cycle around a 0.14 m
    # obstacle the outer wheel then runs at the 0.30 m/s limit
    v_avoid: 0.25
