"""Scenario files: the schema of ../shared/INTERFACE.md ("Scenarios"), loaded and validated.

A scenario is YAML; every key is checked, and an error names the file, the key and the fix.
Lengths m, times s of simulated time, angles deg where the key ends in ``_deg``.
Keys beyond INTERFACE.md (documented in README "Scenario files"): ``description``,
``controller`` (gains), ``sim`` (simulator options), ``role_manager``, ``seed``.
"""
import math
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import yaml

from formation_control.profiles import get_profile

PACKAGE_DIR = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
FORMATIONS_FILE = os.path.join(PACKAGE_DIR, 'config', 'formations.yaml')
SCENARIO_DIR = os.path.join(PACKAGE_DIR, 'scenarios')
DEFAULT_SCENARIO = os.path.join(SCENARIO_DIR, 's4_nominal.yaml')

TOP_KEYS = {'name', 'description', 'robots', 'profile', 'formation', 'trajectory', 'mode',
            'localization', 'initial_poses', 'obstacles', 'events', 'expect', 'duration',
            'controller', 'sim', 'role_manager', 'seed'}
REQUIRED = ('name', 'robots', 'trajectory', 'duration')
CONTROLLER_KEYS = {'eps', 'b', 'k', 'delta', 'eps_c', 'hysteresis', 'v_avoid', 'pose_timeout',
                   'heartbeat_rate', 'literal_avoidance', 'stop_gap', 'brake_gain'}
SIM_KEYS = {'speedup', 'clock_period', 'physics_rate', 'pose_rate', 'ground_truth_rate',
            'cmd_timeout', 'watchdog', 'pose_noise_xy', 'pose_noise_theta_deg', 'pose_latency',
            'pose_dropout', 'wheel_bias_std', 'wheel_factor_std', 'accel_limit', 'bounds'}
ROLE_MANAGER_KEYS = {'failure_timeout'}
EVENT_KINDS = {'kill', 'launch', 'kill_node', 'freeze', 'drop_localization'}
EXPECT_KEYS = {'t', 'roles', 'after', 'until', 'max_slot_error', 'max_tracking_error',
               'robot', 'always', 'reformed_within'}
ALWAYS_KEYS = {'min_distance', 'min_obstacle_clearance', 'max_contacts'}
SLOT_MARGIN = 0.05   # [m] slots must be at least 2 Rr + this apart


class ScenarioError(ValueError):
    """A scenario, formation or roster file is invalid; the message says where and how to fix."""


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
    source: str = '<string>'
    description: str = ''

    @property
    def n_roles(self):
        return 1 + len(self.slots)

    def make_trajectory(self):
        from formation_control.trajectories import make_trajectory
        return make_trajectory(self.trajectory)

    def initial_pose(self, robot):
        """The robot's start pose: from ``initial_poses``, else on its join-order slot at t = 0
        (the leader on the reference; robots beyond the slots behind the last one)."""
        if robot in self.initial_poses:
            return self.initial_poses[robot]
        from formation_control.posture import LeaderState, desired_posture
        ref = self.make_trajectory().sample(0.0)
        i = self.robots.index(robot)
        if i == 0:
            return (ref.x, ref.y, ref.theta)
        if i <= len(self.slots):
            s = self.slots[i - 1]
        else:   # standby robots wait behind the formation, spaced by 3 Rr
            far = max(sl.l for sl in self.slots) if self.slots else 0.0
            s = Slot(far + 3.0 * get_profile(self.profile).radius * (i - len(self.slots)),
                     math.pi)
        d = desired_posture(LeaderState(ref.x, ref.y, ref.theta, ref.v, ref.w,
                                        ref.v_dot, ref.w_dot), s.l, s.phi)
        return (d.x, d.y, d.theta)


def _fail(source, key, problem, fix):
    raise ScenarioError('%s: %s: %s. Fix: %s' % (source, key, problem, fix))


def _check_keys(source, where, d, allowed):
    if not isinstance(d, dict):
        _fail(source, where, 'expected a mapping, got %r' % (d,), 'write it as {key: value}')
    unknown = sorted(set(d) - set(allowed))
    if unknown:
        _fail(source, '%s%s' % (where + '.' if where else '', unknown[0]), 'unknown key',
              'use one of %s' % sorted(allowed))


def _number(source, key, value, positive=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        _fail(source, key, 'expected a number, got %r' % (value,), 'give a finite number')
    if positive and value <= 0:
        _fail(source, key, 'must be > 0, got %r' % (value,), 'give a positive number')
    return float(value)


def load_formations(path=FORMATIONS_FILE):
    """A formations file: {name: {slots: [{l, phi_deg}, ...]}} (checked when a name is used)."""
    try:
        with open(path) as f:
            data = yaml.safe_load(f) or {}
    except OSError as e:
        raise ScenarioError('%s: cannot read the formations file: %s. Fix: give an existing '
                            'file' % (path, e.strerror)) from None
    except yaml.YAMLError as e:
        raise ScenarioError('%s: not valid YAML: %s' % (path, e)) from None
    if not isinstance(data, dict):
        _fail(path, '', 'expected a mapping of formation names', 'write name: {slots: [...]}')
    return data


def _parse_slots(source, formation, profile, formations_file=None):
    key = 'formation'
    if isinstance(formation, str):
        formations_file = formations_file or FORMATIONS_FILE
        named = load_formations(formations_file)
        if formation not in named:
            _fail(source, 'formation', 'unknown formation %r' % formation,
                  'use one of %s (%s) or give {slots: [...]}' % (sorted(named), formations_file))
        source, key, formation = formations_file, formation, named[formation]
    _check_keys(source, key, formation, {'slots'})
    if 'slots' not in formation:
        _fail(source, key, 'missing field slots', 'give slots: [{l: 1.0, phi_deg: 135}, ...] '
              '(an empty list for a robot alone)')
    if not isinstance(formation['slots'], list):
        _fail(source, key + '.slots', 'expected a list, got %r' % (formation['slots'],),
              'give slots: [{l: 1.0, phi_deg: 135}, ...]')
    slots = []
    for k, s in enumerate(formation['slots']):
        skey = '%s.slots[%d]' % (key, k)
        _check_keys(source, skey, s, {'l', 'phi_deg'})
        for req in ('l', 'phi_deg'):
            if req not in s:
                _fail(source, skey, 'missing field %r' % req, 'give both l [m] and phi_deg [deg]')
        slots.append(Slot(_number(source, skey + '.l', s['l'], positive=True),
                          math.radians(_number(source, skey + '.phi_deg', s['phi_deg']))))
    # Slots (and the leader at the origin) must leave room for the robots' bodies.
    pts = [(0.0, 0.0)] + [(s.l * math.cos(s.phi), s.l * math.sin(s.phi)) for s in slots]
    need = 2.0 * profile.radius + SLOT_MARGIN
    for i in range(len(pts)):
        for j in range(i + 1, len(pts)):
            d = math.dist(pts[i], pts[j])
            if d < need:
                _fail(source, key + '.slots', 'roles %d and %d are %.3f m apart, closer than '
                      '2 Rr + %.2f = %.3f m for profile %s' % (i, j, d, SLOT_MARGIN, need,
                                                             profile.name),
                      'move the slots apart (larger l or bearings further apart)')
    return slots


def _parse_mode(source, mode):
    if mode in (None, 'failover'):
        return 'failover', None
    if isinstance(mode, dict) and set(mode) == {'rotate'} and isinstance(mode['rotate'], dict):
        _check_keys(source, 'mode.rotate', mode['rotate'], {'period'})
        period = mode['rotate'].get('period')
        if period == 'lap':
            return 'rotate', 'lap'
        return 'rotate', _number(source, 'mode.rotate.period', period, positive=True)
    _fail(source, 'mode', 'expected failover or {rotate: {period: S|lap}}, got %r' % (mode,),
          'write mode: failover, or mode: {rotate: {period: 60}}')


def _parse_events(source, events, robots):
    out = []
    for k, e in enumerate(events or []):
        key = 'events[%d]' % k
        if not isinstance(e, dict) or 't' not in e:
            _fail(source, key, 'each event needs t and one action', 'e.g. {t: 259, kill: robot0}')
        kinds = sorted(set(e) - {'t'})
        if len(kinds) != 1 or kinds[0] not in EVENT_KINDS:
            _fail(source, key, 'unknown or several actions %s' % kinds,
                  'use exactly one of %s' % sorted(EVENT_KINDS))
        kind = kinds[0]
        target = e[kind]
        t = _number(source, key + '.t', e['t'])
        if kind == 'drop_localization':
            _check_keys(source, key + '.drop_localization', target, {'robot', 'for'})
            robot = target.get('robot')
            _number(source, key + '.drop_localization.for', target.get('for'), positive=True)
        elif kind == 'kill_node':
            if not (isinstance(target, str) and target.startswith('/')):
                _fail(source, key + '.kill_node', 'expected a node name, got %r' % (target,),
                      'give the full node name, e.g. /team/role_manager')
            robot = None
        else:
            robot = target
        if robot is not None and robot not in robots:
            _fail(source, '%s.%s' % (key, kind), 'unknown robot %r' % (robot,),
                  'use one of the scenario robots %s' % robots)
        out.append(Event(t, kind, target))
    return sorted(out, key=lambda ev: ev.t)


def _parse_expect(source, expect, robots):
    for k, x in enumerate(expect or []):
        key = 'expect[%d]' % k
        _check_keys(source, key, x, EXPECT_KEYS)
        if 'roles' in x:
            if 't' not in x:
                _fail(source, key, 'roles needs t', 'e.g. {t: 260, roles: [robot1, ""]}')
            for r in x['roles']:
                if r and r not in robots:
                    _fail(source, key + '.roles', 'unknown robot %r' % r,
                          'use one of %s or "" for a vacancy' % robots)
        if 'always' in x:
            _check_keys(source, key + '.always', x['always'], ALWAYS_KEYS)
        if 'robot' in x and x['robot'] not in robots:
            _fail(source, key + '.robot', 'unknown robot %r' % x['robot'], 'use one of %s' % robots)
        if 'reformed_within' in x and 'after' not in x:
            _fail(source, key, 'reformed_within needs after (the event time)',
                  'e.g. {after: 259, reformed_within: 15}')
        if not ({'roles', 'always', 'max_slot_error', 'max_tracking_error',
                 'reformed_within'} & set(x)):
            _fail(source, key, 'nothing to check', 'add roles, always, max_slot_error, '
                  'max_tracking_error or reformed_within')
    return list(expect or [])


def parse(data, source='<string>', formations_file=None):
    """Validate a scenario mapping and return a ``Scenario`` (named formations from
    ``formations_file``, default config/formations.yaml)."""
    _check_keys(source, '', data, TOP_KEYS)
    for req in REQUIRED:
        if req not in data:
            _fail(source, req, 'missing field', 'add %r (see README "Scenario files")' % req)
    robots = data['robots']
    if not (isinstance(robots, list) and robots and all(isinstance(r, str) and r for r in robots)):
        _fail(source, 'robots', 'expected a non-empty list of names', 'e.g. [robot0, robot1]')
    dup = sorted({r for r in robots if robots.count(r) > 1})
    if dup:
        _fail(source, 'robots', 'duplicate robot %r' % dup[0], 'list each robot once')
    for r in robots:
        if r.startswith('/') or '/' in r:
            _fail(source, 'robots', 'robot name %r contains "/"' % r, 'use a plain name like robot0')
    profile_name = data.get('profile', 'generic')
    try:
        profile = get_profile(profile_name)
    except ValueError as e:
        _fail(source, 'profile', str(e), 'use generic or epuck2')
    slots = _parse_slots(source, data.get('formation', 'rhombus'), profile, formations_file)
    traj = data['trajectory']
    try:
        from formation_control.trajectories import make_trajectory
        make_trajectory(traj)
    except ImportError:
        pass
    except (ValueError, TypeError, KeyError) as e:
        _fail(source, 'trajectory', str(e), 'see README "Scenario files" for the trajectory keys')
    mode, period = _parse_mode(source, data.get('mode'))
    loc = data.get('localization', 'ideal')
    if loc not in ('ideal', 'camera'):
        _fail(source, 'localization', 'unknown value %r' % (loc,), 'use ideal or camera')
    poses = {}
    for r, p in (data.get('initial_poses') or {}).items():
        key = 'initial_poses.%s' % r
        if r not in robots:
            _fail(source, key, 'unknown robot %r' % r, 'use one of %s' % robots)
        _check_keys(source, key, p, {'x', 'y', 'theta_deg'})
        poses[r] = (_number(source, key + '.x', p.get('x')), _number(source, key + '.y', p.get('y')),
                    math.radians(_number(source, key + '.theta_deg', p.get('theta_deg', 0.0))))
    obstacles = []
    for k, o in enumerate(data.get('obstacles') or []):
        key = 'obstacles[%d]' % k
        _check_keys(source, key, o, {'x', 'y', 'r'})
        obstacles.append((_number(source, key + '.x', o.get('x')),
                          _number(source, key + '.y', o.get('y')),
                          _number(source, key + '.r', o.get('r'), positive=True)))
    for sect, allowed in (('controller', CONTROLLER_KEYS), ('sim', SIM_KEYS),
                          ('role_manager', ROLE_MANAGER_KEYS)):
        if sect in data:
            _check_keys(source, sect, data[sect], allowed)
    return Scenario(
        name=str(data['name']), robots=list(robots), profile=profile_name, slots=slots,
        trajectory=dict(traj), mode=mode, rotate_period=period, localization=loc,
        initial_poses=poses, obstacles=obstacles,
        events=_parse_events(source, data.get('events'), robots),
        expect=_parse_expect(source, data.get('expect'), robots),
        duration=_number(source, 'duration', data['duration'], positive=True),
        controller=dict(data.get('controller') or {}), sim=dict(data.get('sim') or {}),
        role_manager=dict(data.get('role_manager') or {}), seed=int(data.get('seed', 0)),
        source=source, description=str(data.get('description', '')))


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
    with open(path) as f:
        try:
            data = yaml.safe_load(f)
        except yaml.YAMLError as e:
            raise ScenarioError('%s: not valid YAML: %s' % (path, e)) from None
    if formation and isinstance(data, dict):
        data = dict(data, formation=formation)
    return parse(data, source=path, formations_file=formations_file)


def with_robots(scn, names):
    """The scenario played by robots ``names`` (join order) instead of its own: a roster, or
    the ``robots:=N`` quick start. Its events and expectations, written for its own robots,
    are dropped (kill_node events stay)."""
    scn.robots = list(names)
    scn.initial_poses = {r: p for r, p in scn.initial_poses.items() if r in scn.robots}
    scn.events = [e for e in scn.events if e.kind == 'kill_node']
    scn.expect = []
    return scn


def with_robot_count(scn, n):
    """The scenario with robots robot0..robot<n-1> (the ``robots:=N`` quick start)."""
    if n < 1:
        raise ScenarioError('robots:=%d: need at least one robot' % n)
    return with_robots(scn, ['robot%d' % i for i in range(n)])


def load_team(scenario=DEFAULT_SCENARIO, robots=0, roster=None, formations=None, formation=None):
    """What team.launch runs: the scenario, played by the roster's robots (``roster`` file) or
    by robot0..N-1 (``robots`` = N > 0), with ``formation`` from ``formations``.
    Returns (Scenario, roster.Roster or None)."""
    from formation_control.roster import load_roster
    scn = load(scenario or DEFAULT_SCENARIO, formations or None, formation or None)
    team = load_roster(roster) if roster else None
    n = int(robots or 0)
    if team is not None and n > 0:
        raise ScenarioError('robots:=%d and roster:=%s: both name the robots. Fix: give one of '
                            'them' % (n, roster))
    if team is not None:
        scn = with_robots(scn, team.names)
    elif n > 0:
        scn = with_robot_count(scn, n)
    return scn, team


TEAM_PARAMS = ('scenario', 'robots', 'roster', 'formations', 'formation')


def team_from_params(get_param):
    """``load_team`` from a node's private parameters ~scenario, ~robots, ~roster, ~formations,
    ~formation (``get_param`` = rospy.get_param)."""
    return load_team(**{k: get_param('~' + k, None) for k in TEAM_PARAMS})
