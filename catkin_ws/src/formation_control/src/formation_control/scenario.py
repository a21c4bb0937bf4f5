"""Scenario files: the schema of the team's public interface (README "Scenario files"), loaded
and validated.

A scenario is YAML; every key is checked, and an error names the file, the key and the fix.
Lengths m, times s of simulated time, angles deg where the key ends in ``_deg``.
Keys beyond the interface's own (documented in README "Scenario files"): ``description``,
``controller`` (gains), ``sim`` (simulator options), ``role_manager``, ``seed``, ``camera``
(the overhead camera, formation_control.camera_setup); in ``expect``,
``joined_within``, ``max_switches_per_min``, ``always: {min_distance: profile}`` and
``always: {max_reverse}`` (docs/INTERFACE.md; checked by formation_sim.metrics).
"""
import math
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

from formation_control.formation_controller import FormationController
from formation_control.paths import FORMATIONS_FILE, SCENARIO_DIR
from formation_control.posture import LeaderState, desired_posture, slot_position
from formation_control.profiles import get_profile
from formation_control.schema import ScenarioError, check_keys, fail, load_yaml, number  # noqa: F401 (ScenarioError re-exported)
from formation_control.parking import circle_parking
from formation_control.trajectories import make_trajectory

TOP_KEYS = {'name', 'description', 'robots', 'profile', 'formation', 'trajectory', 'mode',
            'localization', 'initial_poses', 'obstacles', 'events', 'expect', 'duration',
            'controller', 'sim', 'role_manager', 'seed', 'camera', 'parking'}
REQUIRED = ('name', 'robots', 'trajectory', 'duration')
# the controller: section's values: > 0, >= 0 (approach 0: off), a share in (0, 1], a flag
CONTROLLER_POSITIVE = ('eps', 'b', 'k', 'delta', 'eps_c', 'v_avoid', 'pose_timeout',
                       'heartbeat_rate', 'brake_gain')
CONTROLLER_NON_NEGATIVE = ('hysteresis', 'stop_gap', 'approach')
CONTROLLER_KEYS = set(CONTROLLER_POSITIVE + CONTROLLER_NON_NEGATIVE
                      + ('approach_share', 'literal_avoidance'))
SIM_KEYS = {'speedup', 'clock_period', 'physics_rate', 'pose_rate', 'ground_truth_rate',
            'cmd_timeout', 'watchdog', 'pose_noise_xy', 'pose_noise_theta_deg', 'pose_latency',
            'pose_dropout', 'wheel_bias_std', 'wheel_factor_std', 'accel_limit', 'bounds'}
ROLE_MANAGER_KEYS = {'failure_timeout'}
EVENT_KINDS = {'kill', 'launch', 'kill_node', 'freeze', 'drop_localization', 'cut_link'}
EXPECT_KEYS = {'t', 'roles', 'after', 'until', 'max_slot_error', 'max_tracking_error',
               'robot', 'always', 'reformed_within', 'tolerance', 'detected_within',
               'joined_within', 'max_switches_per_min'}
ALWAYS_KEYS = {'min_distance', 'min_obstacle_clearance', 'max_contacts', 'max_reverse'}
CHECK_KEYS = ('roles', 'always', 'max_slot_error', 'max_tracking_error', 'reformed_within',
              'detected_within', 'joined_within', 'max_switches_per_min')   # an entry needs one
SLOT_MARGIN = 0.05   # [m] slots must be at least 2 Rr + this apart


@dataclass(frozen=True)
class Slot:
    l: float      # [m]
    phi: float    # [rad]


@dataclass
class Event:
    t: float
    kind: str
    target: object   # robot name, node name, or {robot, for}


@dataclass
class Scenario:
    name: str
    robots: List[str]
    profile: str
    slots: List[Slot]
    trajectory: dict
    mode: str                      # 'failover' | 'rotate'
    rotate_period: Optional[object]  # seconds, or 'lap'
    localization: str
    initial_poses: Dict[str, Tuple[float, float, float]]
    obstacles: List[Tuple[float, float, float]]
    events: List[Event]
    expect: List[dict]
    duration: float
    controller: dict = field(default_factory=dict)
    sim: dict = field(default_factory=dict)
    role_manager: dict = field(default_factory=dict)
    seed: int = 0
    camera: Dict = field(default_factory=dict)   # the overhead camera (camera_setup)
    parking: Dict[str, Tuple[float, float]] = field(default_factory=dict)   # given places
    source: str = '<string>'
    description: str = ''

    @property
    def n_roles(self):
        return 1 + len(self.slots)

    def make_trajectory(self):
        return make_trajectory(self.trajectory)

    def parking_place(self, robot):
        """(x, y, theta) where ``robot`` waits without a role: the scenario's ``parking``, else
        on a circle one clear of the path (``parking.circle_parking``, by join order); None on
        other trajectories (it holds still where it is)."""
        if robot in self.parking:
            x, y = self.parking[robot]
            return (x, y, 0.0)
        places = circle_parking(self.make_trajectory(), self.slots,
                                get_profile(self.profile).radius, len(self.robots))
        return None if places is None else places[self.robots.index(robot)]

    def initial_pose(self, robot):
        """The robot's start pose: from ``initial_poses``, else on its join-order slot at t = 0
        (the leader on the reference; robots beyond the slots at their parking place, else
        behind the last one)."""
        if robot in self.initial_poses:
            return self.initial_poses[robot]
        ref = self.make_trajectory().sample(0.0)
        i = self.robots.index(robot)
        if i == 0:
            return (ref.x, ref.y, ref.theta)
        place = self.parking_place(robot) if i > len(self.slots) else None
        if place is not None:
            return place
        if i <= len(self.slots):
            s = self.slots[i - 1]
        else:   # standby robots wait behind the formation, spaced by 3 Rr
            far = max(sl.l for sl in self.slots) if self.slots else 0.0
            s = Slot(far + 3.0 * get_profile(self.profile).radius * (i - len(self.slots)),
                     math.pi)
        d = desired_posture(LeaderState(ref.x, ref.y, ref.theta, ref.v, ref.w,
                                        ref.v_dot, ref.w_dot), s.l, s.phi)
        return (d.x, d.y, d.theta)


def load_formations(path=FORMATIONS_FILE):
    """A formations file: {name: {slots: [{l, phi_deg}, ...]}} (checked when a name is used)."""
    data = load_yaml(path, 'formations file') or {}
    if not isinstance(data, dict):
        fail(path, '', 'expected a mapping of formation names', 'write name: {slots: [...]}')
    return data


def _parse_slots(source, formation, profile, formations_file=None):
    key = 'formation'
    if isinstance(formation, str):
        formations_file = formations_file or FORMATIONS_FILE
        named = load_formations(formations_file)
        if formation not in named:
            fail(source, 'formation', 'unknown formation %r' % formation,
                  'use one of %s (%s) or give {slots: [...]}' % (sorted(named), formations_file))
        source, key, formation = formations_file, formation, named[formation]
    check_keys(source, key, formation, {'slots'})
    if 'slots' not in formation:
        fail(source, key, 'missing field slots', 'give slots: [{l: 1.0, phi_deg: 135}, ...] '
              '(an empty list for a robot alone)')
    if not isinstance(formation['slots'], list):
        fail(source, key + '.slots', 'expected a list, got %r' % (formation['slots'],),
              'give slots: [{l: 1.0, phi_deg: 135}, ...]')
    slots = []
    for k, s in enumerate(formation['slots']):
        skey = '%s.slots[%d]' % (key, k)
        check_keys(source, skey, s, {'l', 'phi_deg'})
        for req in ('l', 'phi_deg'):
            if req not in s:
                fail(source, skey, 'missing field %r' % req, 'give both l [m] and phi_deg [deg]')
        slots.append(Slot(number(source, skey + '.l', s['l'], positive=True),
                          math.radians(number(source, skey + '.phi_deg', s['phi_deg']))))
    # Slots (and the leader at the origin, heading +x) must leave room for the robots' bodies.
    pts = [(0.0, 0.0)] + [slot_position((0.0, 0.0, 0.0), s.l, s.phi) for s in slots]
    need = 2.0 * profile.radius + SLOT_MARGIN
    for i in range(len(pts)):
        for j in range(i + 1, len(pts)):
            d = math.dist(pts[i], pts[j])
            if d < need:
                fail(source, key + '.slots', 'roles %d and %d are %.3f m apart, closer than '
                      '2 Rr + %.2f = %.3f m for profile %s' % (i, j, d, SLOT_MARGIN, need,
                                                             profile.name),
                      'move the slots apart (larger l or bearings further apart)')
    return slots


def _check_controller(source, section, profile):
    """The values of a scenario's ``controller:`` section (its keys are checked already): each
    one alone, then together by building the controller's cores with them, whose own checks
    hold what no value alone can (eq. 3.19: eps_c < delta), so that a bad value stops the
    run at load and not a controller node at its start."""
    for key, value in section.items():
        where = 'controller.' + key
        if key == 'literal_avoidance':
            if not isinstance(value, bool):
                fail(source, where, 'expected true or false, got %r' % (value,),
                     'true: the printed algorithm; false (the default): README "Design notes"')
        elif key == 'approach_share':
            if number(source, where, value, positive=True) > 1.0:
                fail(source, where, 'a share of the top speed, got %r' % (value,),
                     'give a number in (0, 1] (1: the wheel limit)')
        else:
            positive = key in CONTROLLER_POSITIVE
            x = number(source, where, value)
            if x < 0.0 or (positive and x == 0.0):
                fail(source, where, 'must be %s, got %r' % ('> 0' if positive else '>= 0', value),
                     'give a %s number, or leave %s out for its default (README "Scenario '
                     'files")' % ('positive' if positive else 'non-negative', key))
    try:
        FormationController(profile, None, [], section)
    except ValueError as e:
        fail(source, 'controller', str(e), 'change the values it names (README "Scenario '
             'files": the controller keys and their defaults)')


def _parse_mode(source, mode):
    if mode in (None, 'failover'):
        return 'failover', None
    if isinstance(mode, dict) and set(mode) == {'rotate'} and isinstance(mode['rotate'], dict):
        check_keys(source, 'mode.rotate', mode['rotate'], {'period'})
        period = mode['rotate'].get('period')
        if period == 'lap':
            return 'rotate', 'lap'
        return 'rotate', number(source, 'mode.rotate.period', period, positive=True)
    fail(source, 'mode', 'expected failover or {rotate: {period: S|lap}}, got %r' % (mode,),
          'write mode: failover, or mode: {rotate: {period: 60}}')


def _parse_events(source, events, robots):
    out = []
    for k, e in enumerate(events or []):
        key = 'events[%d]' % k
        if not isinstance(e, dict) or 't' not in e:
            fail(source, key, 'each event needs t and one action', 'e.g. {t: 259, kill: robot0}')
        kinds = sorted(set(e) - {'t'})
        if len(kinds) != 1 or kinds[0] not in EVENT_KINDS:
            fail(source, key, 'unknown or several actions %s' % kinds,
                  'use exactly one of %s' % sorted(EVENT_KINDS))
        kind = kinds[0]
        target = e[kind]
        t = number(source, key + '.t', e['t'])
        if kind in ('drop_localization', 'cut_link'):
            check_keys(source, key + '.' + kind, target, {'robot', 'for'}, ('robot', 'for'))
            robot = target.get('robot')
            number(source, key + '.%s.for' % kind, target.get('for'), positive=True)
        elif kind == 'kill_node':
            if not (isinstance(target, str) and target.startswith('/')):
                fail(source, key + '.kill_node', 'expected a node name, got %r' % (target,),
                      'give the full node name, e.g. /team/role_manager')
            robot = None
        else:
            robot = target
        if robot is not None and robot not in robots:
            fail(source, '%s.%s' % (key, kind), 'unknown robot %r' % (robot,),
                  'use one of the scenario robots %s' % robots)
        out.append(Event(t, kind, target))
    return sorted(out, key=lambda ev: ev.t)


def _not_negative(source, key, value, what, fix):
    """A finite number >= 0, as float; ``what`` names its unit, ``fix`` shows it."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        fail(source, key, 'expected a number of %s, got %r' % (what, value), fix)
    if value < 0:
        fail(source, key, 'must be >= 0 %s, got %r' % (what, value), fix)
    return float(value)


def _parse_always(source, key, always, profile):
    """An ``always`` mapping, checked; ``min_distance: profile`` becomes the profile's bound."""
    check_keys(source, key, always, ALWAYS_KEYS)
    a = dict(always)
    if a.get('min_distance') == 'profile':
        a['min_distance'] = profile.min_distance
    elif 'min_distance' in a:
        d = a['min_distance']
        if isinstance(d, bool) or not isinstance(d, (int, float)) or not math.isfinite(d):
            fail(source, key + '.min_distance', 'expected metres or profile, got %r' % (d,),
                 'write min_distance: profile (2 Rr + the profile\'s margin, %g m for %s) or a '
                 'number' % (profile.min_distance, profile.name))
        a['min_distance'] = float(d)
    if 'max_reverse' in a:
        a['max_reverse'] = _not_negative(
            source, key + '.max_reverse', a['max_reverse'], 'seconds',
            'give the longest reverse drive allowed [s] further than the profile\'s '
            'reverse_distance (%g m for %s) from the desired posture, e.g. always: '
            '{max_reverse: 2}' % (profile.reverse_distance, profile.name))
    return a


def _parse_expect(source, expect, robots, events, profile):
    """The ``expect`` entries, checked; ``always: {min_distance: profile}`` becomes the profile's
    bound (``profiles.RobotProfile.min_distance``); rates and durations are numbers >= 0."""
    if expect is not None and not isinstance(expect, list):
        fail(source, 'expect', 'expected a list of checks', 'e.g. [{t: 260, roles: [robot1]}]')
    out = []
    for k, x in enumerate(expect or []):
        key = 'expect[%d]' % k
        check_keys(source, key, x, EXPECT_KEYS)
        x = dict(x)
        if 'roles' in x:
            if 't' not in x:
                fail(source, key, 'roles needs t', 'e.g. {t: 260, roles: [robot1, ""]}')
            for r in x['roles']:
                if r and r not in robots:
                    fail(source, key + '.roles', 'unknown robot %r' % r,
                          'use one of %s or "" for a vacancy' % robots)
        if 'always' in x:
            x['always'] = _parse_always(source, key + '.always', x['always'], profile)
        for name in ('t', 'after', 'until'):
            if name in x:
                number(source, '%s.%s' % (key, name), x[name])
        if 'robot' in x and x['robot'] not in robots:
            fail(source, key + '.robot', 'unknown robot %r' % x['robot'], 'use one of %s' % robots)
        for name, example in (('reformed_within', '{after: 259, reformed_within: 15}'),
                              ('detected_within', '{after: 259, detected_within: 0.3}'),
                              ('joined_within', '{after: 400, joined_within: 1}')):
            if name in x:
                if 'after' not in x:
                    fail(source, key, '%s needs after (the event time)' % name, 'e.g. ' + example)
                number(source, '%s.%s' % (key, name), x[name])
        for name, kind in (('detected_within', 'kill'), ('joined_within', 'launch')):
            if name in x and 'robot' not in x and not any(
                    e.kind == kind and abs(e.t - float(x['after'])) < 1e-6 for e in events):
                fail(source, key, '%s: no %s event at t = %s' % (name, kind, x['after']),
                      'set after to the time of a %s event, or name the robot (robot: ...)'
                      % kind)
        if 'tolerance' in x:
            if 'reformed_within' not in x:
                fail(source, key + '.tolerance', 'tolerance belongs to reformed_within',
                      'e.g. {after: 259, reformed_within: 15, tolerance: 0.05}')
            number(source, key + '.tolerance', x['tolerance'], positive=True)
        if 'max_switches_per_min' in x:
            x['max_switches_per_min'] = _not_negative(
                source, key + '.max_switches_per_min', x['max_switches_per_min'],
                'switches per minute', 'give the most switches allowed per minute of a robot\'s '
                'time with a role, e.g. {after: 300, until: 480, max_switches_per_min: 2}')
        if not set(CHECK_KEYS) & set(x):
            fail(source, key, 'nothing to check', 'add %s or %s'
                 % (', '.join(CHECK_KEYS[:-1]), CHECK_KEYS[-1]))
        out.append(x)
    return out


def parse(data, source='<string>', formations_file=None):
    """Validate a scenario mapping and return a ``Scenario`` (named formations from
    ``formations_file``, default config/formations.yaml)."""
    check_keys(source, '', data, TOP_KEYS)
    for req in REQUIRED:
        if req not in data:
            fail(source, req, 'missing field', 'add %r (see README "Scenario files")' % req)
    robots = data['robots']
    if not (isinstance(robots, list) and robots and all(isinstance(r, str) and r for r in robots)):
        fail(source, 'robots', 'expected a non-empty list of names', 'e.g. [robot0, robot1]')
    dup = sorted({r for r in robots if robots.count(r) > 1})
    if dup:
        fail(source, 'robots', 'duplicate robot %r' % dup[0], 'list each robot once')
    for r in robots:
        if r.startswith('/') or '/' in r:
            fail(source, 'robots', 'robot name %r contains "/"' % r, 'use a plain name like robot0')
    profile_name = data.get('profile', 'generic')
    try:
        profile = get_profile(profile_name)
    except ValueError as e:
        fail(source, 'profile', str(e), 'use generic or epuck2')
    slots = _parse_slots(source, data.get('formation', 'rhombus'), profile, formations_file)
    traj = data['trajectory']
    try:
        make_trajectory(traj)
    except (ValueError, TypeError, KeyError) as e:
        fail(source, 'trajectory', str(e), 'see README "Scenario files" for the trajectory keys')
    mode, period = _parse_mode(source, data.get('mode'))
    loc = data.get('localization', 'ideal')
    if loc not in ('ideal', 'camera'):
        fail(source, 'localization', 'unknown value %r' % (loc,), 'use ideal or camera')
    poses = {}
    for r, p in (data.get('initial_poses') or {}).items():
        key = 'initial_poses.%s' % r
        if r not in robots:
            fail(source, key, 'unknown robot %r' % r, 'use one of %s' % robots)
        check_keys(source, key, p, {'x', 'y', 'theta_deg'})
        poses[r] = (number(source, key + '.x', p.get('x')), number(source, key + '.y', p.get('y')),
                    math.radians(number(source, key + '.theta_deg', p.get('theta_deg', 0.0))))
    parking = {}
    for r, p in (data.get('parking') or {}).items():
        key = 'parking.%s' % r
        if r not in robots:
            fail(source, key, 'unknown robot %r' % r, 'use one of %s' % robots)
        check_keys(source, key, p, {'x', 'y'})
        parking[r] = (number(source, key + '.x', p.get('x')), number(source, key + '.y', p.get('y')))
    obstacles = []
    for k, o in enumerate(data.get('obstacles') or []):
        key = 'obstacles[%d]' % k
        check_keys(source, key, o, {'x', 'y', 'r'})
        obstacles.append((number(source, key + '.x', o.get('x')),
                          number(source, key + '.y', o.get('y')),
                          number(source, key + '.r', o.get('r'), positive=True)))
    events = _parse_events(source, data.get('events'), robots)
    for sect, allowed in (('controller', CONTROLLER_KEYS), ('sim', SIM_KEYS),
                          ('role_manager', ROLE_MANAGER_KEYS)):
        if sect in data:
            check_keys(source, sect, data[sect], allowed)
    _check_controller(source, data.get('controller') or {}, profile)
    failure_timeout = (data.get('role_manager') or {}).get('failure_timeout')
    if failure_timeout is not None:
        number(source, 'role_manager.failure_timeout', failure_timeout, positive=True)
    scn = Scenario(
        name=str(data['name']), robots=list(robots), profile=profile_name, slots=slots,
        trajectory=dict(traj), mode=mode, rotate_period=period, localization=loc,
        initial_poses=poses, obstacles=obstacles,
        events=events,
        expect=_parse_expect(source, data.get('expect'), robots, events, profile),
        duration=number(source, 'duration', data['duration'], positive=True),
        controller=dict(data.get('controller') or {}), sim=dict(data.get('sim') or {}),
        role_manager=dict(data.get('role_manager') or {}), seed=int(data.get('seed', 0)),
        camera=dict(data.get('camera') or {}), parking=parking,
        source=source, description=str(data.get('description', '')))
    if 'camera' in data:   # checked here; again with the roster's tags by check_team
        from formation_control.camera_setup import camera_setup, team_tags
        camera_setup(scn, profile, team_tags(scn, profile))
    return scn


def resolve(path):
    """A scenario path as given, or a file name / stem in the package's scenarios folder."""
    if os.path.isfile(path):
        return os.path.abspath(path)
    for cand in (os.path.join(SCENARIO_DIR, path), os.path.join(SCENARIO_DIR, path + '.yaml')):
        if os.path.isfile(cand):
            return cand
    raise ScenarioError('%s: no such scenario file. Fix: give a path, or one of %s'
                        % (path, sorted(f[:-5] for f in os.listdir(SCENARIO_DIR)
                                        if f.endswith('.yaml'))))


def load(path, formations_file=None, formation=None):
    """Load and validate a scenario file (path, or name of a packaged scenario); ``formation``
    (a name in the formations file) replaces the file's."""
    path = resolve(path)
    data = load_yaml(path, 'scenario')
    if formation and isinstance(data, dict):
        data = dict(data, formation=formation)
    return parse(data, source=path, formations_file=formations_file)
