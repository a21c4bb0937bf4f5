"""Robot profiles: geometry, wheel limits and default gains, from ``config/profiles.yaml``
(the one source).

Differential drive (thesis eq. 3.2, ``kinematics``): v = (vR + vL) / 2, w = (vR - vL) / L, with
wheel rim speeds vR, vL [m/s] and axle length L [m]. Commands are saturated by scaling both
wheels by the same factor, which keeps the path curvature w / v.

``gains``: the controllers' defaults for the robot type, under the names of a scenario's
``controller:`` keys: eps, b (tracking, eq. 3.12), k (limit-cycle orientation gain, eq. 3.16),
v_avoid (nominal speed on a limit cycle [m/s]), approach (the distance [m] from the desired posture
beyond which the robot approaches it forward at its own speed, ``approach``), approach_share (that
speed, a share of the top speed, in (0, 1]). A scenario's
``controller:`` overrides them (``approach: 0``: tracking alone, the thesis).

``min_distance_margin``: the profile's one distance bound, ``min_distance`` = 2 Rr + this margin
[m], the closest two robots' centres may come in any run (a scenario's
``always: {min_distance: profile}``, and the runner's check of every team that gives no bound of
its own). Without the key: the contact guard's own gap (``safety.STOP_GAP``).

``reverse_distance``: a robot with a role further than this [m] from its desired posture (its
slot, or the reference for the leader) should turn towards it and drive forward: a scenario's
``always: {max_reverse: S}`` fails a run in which such a robot drives backwards for more than S
seconds (formation_sim.metrics). Without the key: ``REVERSE_DISTANCE``.
"""
import math
from dataclasses import dataclass, field
from typing import Dict, Optional

import yaml

from formation_control import kinematics
from formation_control.paths import PROFILES_FILE
from formation_control.safety import STOP_GAP

GAIN_KEYS = ('eps', 'b', 'k', 'v_avoid', 'approach', 'approach_share')
REVERSE_DISTANCE = 0.5   # [m] reverse_distance of a profile without the key (generic scale)


@dataclass(frozen=True)
class RobotProfile:
    """One robot type. Lengths [m], speeds [m/s], accelerations [m/s^2]."""
    name: str
    radius: float           # body radius Rr
    wheel_radius: float
    axle: float             # wheel separation L
    wheel_limit: float      # nominal wheel rim speed limit (what controllers plan with)
    wheel_clamp: float      # hard clamp applied by the hardware (>= wheel_limit)
    accel_limit: Optional[float] = None
    steps_per_rev: Optional[int] = None   # stepper robots: motor steps per wheel turn
    gains: Dict[str, float] = field(default_factory=dict, hash=False)  # GAIN_KEYS -> default
    min_distance_margin: float = STOP_GAP   # [m] beyond 2 Rr (min_distance)
    reverse_distance: float = REVERSE_DISTANCE   # [m] from the desired posture: drive forward
    tag_size: Optional[float] = None     # [m] the overhead camera's tag (black square edge)
    tag_height: Optional[float] = None   # [m] the tag above the floor
    camera: Dict[str, object] = field(default_factory=dict, hash=False)   # camera_setup defaults

    @property
    def min_distance(self):
        """The closest two robots' centres may come [m]: 2 Rr + min_distance_margin."""
        return round(2.0 * self.radius + self.min_distance_margin, 6)

    @property
    def max_v(self):
        """Largest forward speed [m/s] (both wheels at the limit)."""
        return self.wheel_limit

    @property
    def max_w(self):
        """Largest turn rate on the spot [rad/s]."""
        return self.unicycle(self.wheel_limit, -self.wheel_limit)[1]

    @property
    def metres_per_step(self):
        """Rim travel per motor step [m] (stepper robots only)."""
        return 2.0 * math.pi * self.wheel_radius / self.steps_per_rev

    @property
    def wheel_clamp_steps(self):
        """The hardware clamp in whole motor steps/s (stepper robots only)."""
        return int(round(self.wheel_clamp / self.metres_per_step))

    def wheels(self, v, w):
        """(right, left) rim speeds [m/s] for a unicycle command (eq. 3.2 inverted); floats or
        arrays."""
        return kinematics.wheels_from_unicycle(v, w, self.axle)

    def unicycle(self, right, left):
        """(v, w) from rim speeds [m/s] (eq. 3.2); floats or arrays."""
        return kinematics.unicycle_from_wheels(right, left, self.axle)

    def saturate(self, v, w, limit=None):
        """Scale (v, w) so that neither wheel exceeds ``limit`` (default: ``wheel_limit``).

        Both wheels are scaled by one factor, so the curvature w / v is kept.
        """
        return kinematics.saturate_unicycle(v, w, self.axle,
                                            self.wheel_limit if limit is None else limit)


_ALLOWED = {'radius', 'wheel_diameter', 'axle', 'wheel_limit', 'steps_per_rev',
            'wheel_limit_steps', 'wheel_clamp_steps', 'wheel_clamp', 'accel_limit', 'gains',
            'min_distance_margin', 'reverse_distance', 'tag', 'camera'}


def _gains(name, g, source):
    """The profile's ``gains`` mapping, checked: exactly GAIN_KEYS, each a finite number > 0."""
    where = '%s: profile %r: gains' % (source, name)
    if not isinstance(g, dict):
        raise ValueError('%s: expected a mapping of %s, got %r' % (where, ', '.join(GAIN_KEYS), g))
    unknown = sorted(set(g) - set(GAIN_KEYS))
    if unknown:
        raise ValueError('%s: unknown gain key(s) %s; allowed: %s'
                         % (where, unknown, list(GAIN_KEYS)))
    missing = [k for k in GAIN_KEYS if k not in g]
    if missing:
        raise ValueError('%s: missing gain key(s) %s' % (where, missing))
    for k in GAIN_KEYS:
        val = g[k]
        if isinstance(val, bool) or not isinstance(val, (int, float)) \
                or not math.isfinite(val) or val <= 0.0:
            raise ValueError('%s.%s: expected a finite number > 0, got %r' % (where, k, val))
    if g['approach_share'] > 1.0:
        raise ValueError('%s.approach_share: a share of the top speed, expected at most 1, got %r'
                         % (where, g['approach_share']))
    return {k: float(g[k]) for k in GAIN_KEYS}


def _metres(name, d, key, default, source, positive):
    """The profile's length ``key`` [m] (``default`` without it), checked: a finite number,
    > 0 with ``positive``, else >= 0."""
    val = d.get(key, default)
    bound = '> 0' if positive else '>= 0'
    if isinstance(val, bool) or not isinstance(val, (int, float)) or not math.isfinite(val) \
            or (val <= 0.0 if positive else val < 0.0):
        raise ValueError('%s: profile %r: %s: expected a finite number %s [m], got %r'
                         % (source, name, key, bound, val))
    return float(val)


def _from_dict(name, d, source):
    unknown = set(d) - _ALLOWED
    if unknown:
        raise ValueError('%s: profile %r: unknown key(s) %s; allowed: %s'
                         % (source, name, sorted(unknown), sorted(_ALLOWED)))
    if 'gains' not in d:
        raise ValueError('%s: profile %r: missing key gains (the controllers\' defaults: %s)'
                         % (source, name, ', '.join(GAIN_KEYS)))
    gains = _gains(name, d['gains'], source)
    margin = _metres(name, d, 'min_distance_margin', STOP_GAP, source, positive=False)
    reverse = _metres(name, d, 'reverse_distance', REVERSE_DISTANCE, source, positive=True)
    tag = d.get('tag')
    if tag is not None and not (isinstance(tag, dict) and set(tag) == {'size', 'height'}):
        raise ValueError('%s: profile %r: tag: expected {size, height} [m], got %r'
                         % (source, name, tag))
    try:
        wheel_radius = 0.5 * float(d['wheel_diameter'])
        steps = d.get('steps_per_rev')
        if steps:
            per_step = 2.0 * math.pi * wheel_radius / steps
            limit = d['wheel_limit_steps'] * per_step
            clamp = d.get('wheel_clamp_steps', d['wheel_limit_steps']) * per_step
        else:
            limit = float(d['wheel_limit'])
            clamp = float(d.get('wheel_clamp', limit))
        return RobotProfile(name=name, radius=float(d['radius']), wheel_radius=wheel_radius,
                            axle=float(d['axle']), wheel_limit=limit, wheel_clamp=clamp,
                            accel_limit=d.get('accel_limit'),
                            steps_per_rev=int(steps) if steps else None, gains=gains,
                            min_distance_margin=margin, reverse_distance=reverse,
                            tag_size=float(tag['size']) if tag else None,
                            tag_height=float(tag['height']) if tag else None,
                            camera=dict(d.get('camera') or {}))
    except KeyError as e:
        raise ValueError('%s: profile %r: missing key %s' % (source, name, e)) from None


def load_profiles(path=PROFILES_FILE):
    """All profiles in a YAML file, as {name: RobotProfile}."""
    with open(path) as f:
        data = yaml.safe_load(f)
    return {name: _from_dict(name, d, path) for name, d in data.items()}


_CACHE = {}


def get_profile(name):
    """The named profile from the package's profiles file; ValueError names the choices."""
    if not _CACHE:
        _CACHE.update(load_profiles())
    if name not in _CACHE:
        raise ValueError('unknown robot profile %r; choose one of %s (config/profiles.yaml)'
                         % (name, sorted(_CACHE)))
    return _CACHE[name]
