"""The simulator's configuration (no ROS): each option is the node's private parameter when it is
given, else the scenario's value, else the default. A parameter set to '' counts as not given
(launch files pass '' for "the scenario's value"). The scenario's value is its ``sim:`` section
for the simulator options, the scenario itself for robots, profile, initial poses, obstacles,
localization and seed.

Options (private parameters of /sim; lengths m, times s of simulated time unless wall):
  scenario (str, ''): a scenario file (or the name of a packaged one); with ~robots, ~roster,
      ~formations, ~formation it gives the team as team.launch runs it
      (formation_control.team.team_from_params).
  robots (int or list or 'a b c', 4): without a scenario, a robot count (robot0..) or names.
  profile (str, generic): the robot profile (config/profiles.yaml).
  initial_poses (YAML str or dict, {}): {robot: {x, y, theta_deg}}; the others from the
      scenario, else in a row along x spaced by four robot radii.
  localization (str, ideal): ideal (the simulator publishes pose and TF) | camera (the
      simulator renders the overhead camera of the scenario's ``camera:`` key,
      formation_control.camera_setup, and the overhead localization publishes pose and TF;
      needs a scenario) | none (ground truth only).
  speedup (float, 1.0): simulated seconds per wall second; 0 = as fast as possible.
  physics_rate (float, 100) [Hz]: physics steps per simulated second.
  clock_period (float, 0.01): simulated seconds between /clock messages; 0: /clock only with
      the outputs of a step (ground truth, poses, driver status, images, contacts).
  ground_truth_rate (float, 30), pose_rate (float, 30) [Hz of simulated time].
  cmd_timeout (float, 0.5): the per-robot command watchdog; watchdog (bool, true): false
      disables it (a fault option).
  pose_noise_xy (float, 0) [m], pose_noise_theta_deg (float, 0) [deg], pose_latency (float, 0),
      pose_dropout (float, 0: probability per sample): the camera imitation in ideal mode
      (formation_sim.pose_sensor).
  wheel_bias_std (float, 0) [m/s], wheel_factor_std (float, 0), seed (int, 0): wheel noise
      (formation_sim.world.WheelNoise); the pose noise draws from seed + 1.
  accel_limit (float, the profile's) [m/s^2]; bounds ([xmin, ymin, xmax, ymax] or none) [m].
  start_paused (bool, false): hold simulated time at 0 until /sim/resume.
  wait_for_team (float, 0) [s wall]: hold simulated time at 0 until every robot has sent a
      /team/heartbeat, for at most this long (team.launch: 60).
  sync (bool, false), sync_timeout (float, 1.0) [s wall]: lockstep for reproducible runs faster
      than real time: after poses at t, time waits until every robot that sends commands has
      answered and the role manager has heard it; a robot silent for sync_timeout (a killed
      controller) is no longer waited for until it sends again (formation_sim.lockstep). Off
      for real-time use.
  driver_status (bool, true): publish <robot>/driver/status for the absent drivers; false when
      real e-puck2 drivers publish it (hardware in the loop).
  hil (bool, false): hardware in the loop (team.launch sim:=hil): the simulator runs one e-puck2
      firmware emulator per robot (epuck2_driver.emulator, a TCP server on a free loopback port
      given in the parameter /sim/emulators/<robot>), the robots' drivers connect to them, and
      each body moves from the wheel speeds its emulator received; the robots' own cmd_vel is
      not used. No command watchdog here (the driver's is tested) and no driver status (the
      drivers'). Needs a stepper robot profile (epuck2).
"""
import math
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import yaml

from formation_control.camera_setup import camera_setup, team_tags
from formation_control.profiles import get_profile
from formation_control.schema import fail
from formation_control.team import team_from_params
from formation_sim.world import DiscObstacle, WheelNoise, World

LOCALIZATIONS = ('ideal', 'camera', 'none')


class OptionError(ValueError):
    """A bad value of the simulator's option ``name`` (its parameter ``~name``, or the
    scenario's ``sim.name``): ``problem`` says what is wrong."""

    def __init__(self, name, problem):
        super().__init__('~%s: %s' % (name, problem))
        self.name, self.problem = name, problem


def not_given(value):
    """Whether a parameter value means "not given": missing (None) or ''."""
    return value is None or (isinstance(value, str) and not value.strip())


def load_scenario(get_param):
    """The scenario as team.launch plays it (its robots from ~robots or ~roster), or None when
    ~scenario is not given. ``get_param(name, default)`` is like rospy.get_param."""
    return load_team(get_param)[0]


def load_team(get_param):
    """(the scenario as load_scenario gives it, the roster or None)."""
    if not_given(get_param('~scenario', None)):
        return None, None
    return team_from_params(get_param)


def robot_names(value):
    """Robot names from a count (int or digits: robot0..), 'a b c' / 'a,b,c', or a list."""
    if isinstance(value, bool):
        raise OptionError('robots', 'expected a count or names, got %r' % (value,))
    if isinstance(value, int) or (isinstance(value, str) and value.strip().isdigit()):
        return ['robot%d' % i for i in range(int(value))]
    if isinstance(value, str):
        return value.replace(',', ' ').split()
    return [str(v) for v in value]


def _number(name, value, kind=float):
    try:
        return kind(value)
    except (TypeError, ValueError):
        raise OptionError(name, 'expected a number, got %r' % (value,)) from None


def _flag(name, value):
    if isinstance(value, str):
        word = value.strip().lower()
        if word in ('true', '1', 'yes', 'on'):
            return True
        if word in ('false', '0', 'no', 'off'):
            return False
        raise OptionError(name, 'expected true or false, got %r' % (value,))
    return bool(value)


def _yaml(name, value):
    if not isinstance(value, str):
        return value
    try:
        return yaml.safe_load(value)
    except yaml.YAMLError as e:
        raise OptionError(name, 'not YAML (%s): %r' % (e.__class__.__name__, value)) from None


def _optional(name, value):
    """None for "none", null or not given; else the (YAML-parsed) value."""
    if not_given(value):
        return None
    value = _yaml(name, value)
    return None if isinstance(value, str) and value.strip().lower() == 'none' else value


@dataclass
class SimConfig:
    """Everything the simulator node needs, in SI units (angles rad, periods s)."""
    robots: List[str]
    profile: object                                   # profiles.RobotProfile
    initial_poses: List[Tuple[float, float, float]]   # x, y, theta per robot
    obstacles: List[Tuple[float, float, float]] = field(default_factory=list)   # x, y, r
    localization: str = 'ideal'
    speedup: float = 1.0
    dt: float = 0.01                 # physics step
    clock_period: float = 0.01
    ground_truth_period: float = 1.0 / 30.0
    pose_period: float = 1.0 / 30.0
    cmd_timeout: Optional[float] = 0.5   # None: no watchdog
    pose_noise_xy: float = 0.0
    pose_noise_theta: float = 0.0    # [rad]
    pose_latency: float = 0.0
    pose_dropout: float = 0.0
    wheel_bias_std: float = 0.0
    wheel_factor_std: float = 0.0
    seed: int = 0
    accel_limit: Optional[float] = None   # None: the profile's
    bounds: Optional[Tuple[float, float, float, float]] = None
    start_paused: bool = False
    wait_for_team: float = 0.0       # [s wall]; 0: no wait
    sync: bool = False
    sync_timeout: float = 1.0        # [s wall]
    driver_status: bool = True
    hil: bool = False
    camera: object = None            # camera_setup.CameraSetup in localization camera
    tags: object = None              # camera_setup.TeamTags: what the camera sees of each robot

    @property
    def ideal(self):
        """Whether the simulator publishes the poses and TF itself."""
        return self.localization == 'ideal'

    @classmethod
    def from_params(cls, get_param, scenario=None, roster=None):
        """The configuration from ``get_param(name, default)`` (like rospy.get_param, private
        names '~x'), the Scenario (or None) and its roster (or None: the robots' tags then
        from the profile). Raises OptionError (a ValueError) for a bad value."""
        scn = scenario
        sim = scn.sim if scn else {}

        def own(name, default):       # the private parameter, else the default
            value = get_param('~' + name, None)
            return default if not_given(value) else value

        def opt(name, default):       # ... else the scenario's sim: value first
            return own(name, default if not_given(sim.get(name)) else sim[name])

        def num(name, default):
            return _number(name, opt(name, default))

        def at_least_zero(name, default):   # a speed-up, a noise level, a latency
            value = num(name, default)
            if not value >= 0:
                raise OptionError(name, 'must be >= 0, got %r' % value)
            return value

        def period(name, default):    # from a rate [Hz], which must be positive
            rate = num(name, default)
            if not rate > 0:
                raise OptionError(name, 'must be positive, got %r' % rate)
            return 1.0 / rate

        clock_period = num('clock_period', 0.01)
        if not clock_period >= 0:
            raise OptionError('clock_period', 'must be positive, or 0 for /clock with the '
                              'outputs only; got %r' % clock_period)
        profile = get_profile(own('profile', scn.profile if scn else 'generic'))
        names = list(scn.robots) if scn else robot_names(own('robots', 4))
        localization = str(own('localization', scn.localization if scn else 'ideal')).strip()
        if localization not in LOCALIZATIONS:
            raise OptionError('localization', 'unknown value %r; use one of %s'
                              % (localization, ' | '.join(LOCALIZATIONS)))
        watchdog = _flag('watchdog', opt('watchdog', True))
        hil = _flag('hil', own('hil', False))
        if hil and not profile.steps_per_rev:
            raise OptionError('hil', 'the firmware emulators speak e-puck2, but the robot '
                              'profile is %r. Fix: profile: epuck2 in the scenario, or sim:=true'
                              % profile.name)
        camera = tags = None
        if localization == 'camera':
            if scn is None:
                raise OptionError('localization', 'camera: the camera and the tags come from '
                                  'a scenario (its camera: key). Fix: give ~scenario')
            tags = team_tags(scn, profile, roster)
            camera = camera_setup(scn, profile, tags)
        accel = _optional('accel_limit', opt('accel_limit', None))
        bounds = _optional('bounds', opt('bounds', None))
        dropout = num('pose_dropout', 0.0)
        if not 0 <= dropout < 1:
            raise OptionError('pose_dropout',
                              'a probability per sample in [0, 1), got %r' % dropout)
        cmd_timeout = num('cmd_timeout', 0.5)
        if not cmd_timeout > 0:
            raise OptionError('cmd_timeout', 'must be positive (watchdog: false turns the '
                              'watchdog off), got %r' % cmd_timeout)
        if bounds is not None and len(bounds) != 4:
            raise OptionError('bounds', 'expected [xmin, ymin, xmax, ymax], got %r' % (bounds,))
        return cls(
            robots=names, profile=profile,
            initial_poses=initial_poses(names, own('initial_poses', {}), scn, profile.radius),
            obstacles=[tuple(o) for o in (scn.obstacles if scn else [])],
            localization=localization, speedup=at_least_zero('speedup', 1.0),
            dt=period('physics_rate', 100.0), clock_period=clock_period,
            ground_truth_period=period('ground_truth_rate', 30.0),
            pose_period=period('pose_rate', 30.0),
            cmd_timeout=cmd_timeout if watchdog and not hil else None,
            pose_noise_xy=at_least_zero('pose_noise_xy', 0.0),
            pose_noise_theta=math.radians(at_least_zero('pose_noise_theta_deg', 0.0)),
            pose_latency=at_least_zero('pose_latency', 0.0), pose_dropout=dropout,
            wheel_bias_std=at_least_zero('wheel_bias_std', 0.0),
            wheel_factor_std=at_least_zero('wheel_factor_std', 0.0),
            seed=_number('seed', own('seed', scn.seed if scn else 0), int),
            accel_limit=None if accel is None else _number('accel_limit', accel),
            bounds=None if bounds is None else tuple(_number('bounds', b) for b in bounds),
            start_paused=_flag('start_paused', own('start_paused', False)),
            wait_for_team=_number('wait_for_team', own('wait_for_team', 0.0)),
            sync=_flag('sync', own('sync', False)),
            sync_timeout=_number('sync_timeout', own('sync_timeout', 1.0)),
            driver_status=_flag('driver_status', own('driver_status', True)) and not hil,
            hil=hil, camera=camera, tags=tags)

    @classmethod
    def check_scenario(cls, scn, get_param=None, roster=None):
        """The simulator's options as /sim will read them from the scenario ``scn`` (its
        ``sim:`` section), the parameters of ``get_param`` over it (None: none; check_sim
        gives team.launch's arguments) and the roster (or None). A bad value from the file
        raises a ScenarioError naming the file and the key, one from a parameter its
        OptionError (run_scenario, check_sim: before anything starts)."""
        if get_param is None:
            def get_param(name, default=None):
                return default
        try:
            return cls.from_params(get_param, scn, roster)
        except OptionError as e:
            if not not_given(get_param('~' + e.name, None)):
                raise               # (the parameter's value, not the file's)
            fail(scn.source, 'sim.' + e.name, e.problem,
                 'correct it, or leave %s out for its default (README "Scenario files")'
                 % e.name)

    def make_world(self):
        """The physics (formation_sim.world.World) of this configuration."""
        return World(self.robots, self.profile, self.initial_poses, dt=self.dt,
                     cmd_timeout=self.cmd_timeout,
                     obstacles=[DiscObstacle(x, y, r) for x, y, r in self.obstacles],
                     bounds=self.bounds, accel_limit=self.accel_limit,
                     noise=WheelNoise(self.wheel_bias_std, self.wheel_factor_std, self.seed))


def initial_poses(names, given, scenario=None, radius=0.0):
    """Start poses (x, y, theta [rad]) of robots ``names``: from ``given`` ({robot: {x, y,
    theta_deg}}, or that as a YAML string), else the scenario's, else a row along x spaced by
    four radii ``radius``."""
    given = _yaml('initial_poses', given) or {}
    if not isinstance(given, dict):
        raise OptionError('initial_poses',
                          'expected {robot: {x, y, theta_deg}}, got %r' % (given,))
    poses = []
    for k, name in enumerate(names):
        if name in given:
            p = given[name]
            if not isinstance(p, dict) or 'x' not in p or 'y' not in p:
                raise OptionError('initial_poses', '%s needs x and y, got %r' % (name, p))
            poses.append((_number('initial_poses', p['x']), _number('initial_poses', p['y']),
                          math.radians(_number('initial_poses', p.get('theta_deg', 0)))))
        elif scenario is not None:
            poses.append(tuple(scenario.initial_pose(name)))
        else:
            poses.append((4.0 * radius * k, 0.0, 0.0))
    return poses
