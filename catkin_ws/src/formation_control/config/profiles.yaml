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
  # the default gains of every e-puck2 scenario (issue 14; E3-1 and E3-2 carry the thesis's
  # experiments' own: eps 0.9, b 10, k 2.2). S4's generic set scaled to the E4 circle: b [1/m^2]
  # scales with 1 / length^2 (b vr^2 is a rate squared), so 60 on the 4 m circle is 6000 on the
  # 0.4 m one; the thesis's b = 10 is 20 times softer than its own simulations' b = 2 scaled (200),
  # and a follower then took ~60 s to come within 1 cm of a slot 0.15 m away (2.4 s with these)
  gains:
    eps: 0.5
    b: 6000.0
    k: 2.2
    # 3.6x the E-scenario reference of 0.014 m/s, 39 % of the 0.129 m/s wheel limit (E4, a
    # follower's failure, 1 cm: 14.8 s with 0.03, 13.9 s with 0.05; with 0.08 a robot moving up
    # a role kept station on a cycle beside a team-mate for good)
    v_avoid: 0.05
    # beyond this distance [m] from its desired posture a robot drives forward to it at
    # approach_share of its top speed, blended into eq. 3.12 from half of it
    # (formation_control.approach): a third of the square's 0.15 m slot spacing
    approach: 0.05
    # the approach's far-off speed, a share of the top speed (formation_control.approach): 0.8
    # leaves room to turn; on the crowded square the cases with a standby robot tangled round
    # a failed leader at the top speed (README "Re-formation")
    approach_share: 0.8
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
  # the default gains of every generic scenario (issue 14; S3-1 .. S3-5 carry the thesis's
  # simulations' own: eps 0.9, b 2, k 1.8): S4's, chosen there because with the thesis's the
  # team re-formed 24 s after the leader's failure; a stiff lateral gain (ky = b vr) and a
  # softer longitudinal one (kx = 2 eps sqrt(wr^2 + b vr^2)) bring the robots moving up a role
  # onto their new slots sooner
  gains:
    eps: 0.5
    b: 60.0
    k: 1.8
    # above the reference's 0.14-0.18 m/s so that an avoiding robot that fell behind loses no
    # more ground; on the cycle around a 0.14 m obstacle the outer wheel then runs at the
    # 0.30 m/s limit (S4 chose 0.3, the wheel limit itself: its leader failure re-formed in
    # 10.9 s against 11.6 s with 0.25)
    v_avoid: 0.25
    # a third of the 1 m slot spacing of the S4 rhombus (as the e-puck2's 0.05 m of 0.15 m)
    approach: 0.3
    # the approach's far-off speed, a share of the top speed: the wheel limit itself (robots
    # moving up across the team have metres to cover: seven robots losing three, role 6 to 3)
    approach_share: 1.0
