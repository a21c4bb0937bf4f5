"""The overhead camera of a team and the tags it sees (docs/INTERFACE.md "Roster, tags and
camera"; a scenario's ``camera:`` key, README "Scenario files"), without ROS.

The simulator renders what this describes (``localization: camera``) and the team's bringup
gives the overhead localization the same tags: one source for both.

- Robot tags: a roster's ``tag_id``, ``heading_offset_deg``, ``tag_size``, ``tag_height``;
  without a roster robot k of the scenario wears tag k, with the profile's ``tag`` size and
  height (config/profiles.yaml).
- The camera: ``position`` [x, y, z] of its optical centre in ``world`` [m] (default: over the
  reference path's centre at the profile's ``camera.z``), ``tilt_deg`` [about x, about y]
  and ``yaw_deg`` (overhead_localization.camera.PinholeCamera.overhead), ``resolution``
  [width, height] px, ``f`` [px] (square pixels, principal point at the image centre),
  ``rate`` [Hz of simulated time], ``blur`` (Gaussian sigma [px]), ``noise`` (sigma [grey
  levels]), ``exposure`` (a gain on the grey levels about the floor's, 1 = nominal), ``seed``.
- Reference tags on the floor for the calibration (INTERFACE: ``{id, x, y, size}``): given,
  or by default four at 70 % of the level camera's half field of view on the floor, with the
  highest tag36h11 ids (which no robot may then wear).
- ``calibrate`` (default true): the localization finds the camera's pose from the reference
  tags in its first images; false: it is given the pose above (by hand).
"""
import math
from dataclasses import dataclass
from typing import List, Optional, Tuple

from formation_control.roster import TAG36H11_CODES
from formation_control.schema import ScenarioError, check_keys, fail, number

CAMERA_KEYS = {'position', 'tilt_deg', 'yaw_deg', 'resolution', 'f', 'rate', 'blur', 'noise',
               'exposure', 'seed', 'reference_tags', 'calibrate'}
REFERENCE_IDS = tuple(range(TAG36H11_CODES - 4, TAG36H11_CODES))   # 583..586
REFERENCE_SPREAD = 0.7   # of the half field of view, where the default reference tags lie


@dataclass(frozen=True)
class RobotTag:
    """A robot's tag: the robot's name, tag id, heading offset [rad] (the tag's forward against
    the robot's +x)."""
    name: str
    tag_id: int
    heading_offset: float = 0.0


@dataclass(frozen=True)
class TeamTags:
    robots: Tuple[RobotTag, ...]
    size: float     # [m] edge of the black square
    height: float   # [m] above the floor


@dataclass(frozen=True)
class ReferenceTag:
    id: int
    x: float
    y: float
    size: float


@dataclass(frozen=True)
class CameraSetup:
    position: Tuple[float, float, float]
    tilt_deg: Tuple[float, float]
    yaw_deg: float
    resolution: Tuple[int, int]
    f: float
    rate: float
    blur: float
    noise: float
    exposure: float
    seed: int
    reference_tags: Tuple[ReferenceTag, ...]
    calibrate: bool

    @property
    def width(self):
        return self.resolution[0]

    @property
    def height(self):
        return self.resolution[1]

    def localization_params(self, tags):
        """The overhead localization's private parameters for this camera and ``tags``
        (TeamTags): what bringup loads as /overhead_localization (the node imports nothing
        from this package)."""
        params = dict(
            robots={r.name: {'tag_id': r.tag_id, 'heading_offset_deg':
                             round(math.degrees(r.heading_offset), 9)} for r in tags.robots},
            tag_size=tags.size, tag_height=tags.height,
            reference_tags=[dict(id=t.id, x=t.x, y=t.y, size=t.size)
                            for t in self.reference_tags])
        if not self.calibrate:
            params['camera_pose'] = dict(position=list(self.position),
                                         tilt_deg=list(self.tilt_deg), yaw_deg=self.yaw_deg)
        return params


def team_tags(scn, profile, roster=None):
    """The TeamTags of scenario ``scn``'s robots (``profile``: profiles.RobotProfile): the
    roster's, else robot k on tag k with the profile's tag size and height."""
    if roster is not None:
        return TeamTags(tuple(RobotTag(r.name, r.tag_id, math.radians(r.heading_offset_deg))
                              for r in roster.robots), roster.tag_size, roster.tag_height)
    if profile.tag_size is None:
        raise ScenarioError('%s: localization: camera: profile %r gives no tag size. Fix: a '
                            'roster with tag_size and tag_height, or tag: {size, height} in the '
                            'profile (config/profiles.yaml)' % (scn.source, profile.name))
    return TeamTags(tuple(RobotTag(name, k) for k, name in enumerate(scn.robots)),
                    profile.tag_size, profile.tag_height)


def _pair(source, key, v, n, positive=False):
    if not isinstance(v, (list, tuple)) or len(v) != n:
        fail(source, key, 'expected a list of %d numbers, got %r' % (n, v),
             'e.g. %s' % ([0.0] * n))
    return tuple(number(source, '%s[%d]' % (key, i), x, positive) for i, x in enumerate(v))


def camera_setup(scn, profile, tags):
    """The CameraSetup of scenario ``scn`` (its ``camera`` mapping, {} when absent) with the
    profile's defaults; a bad key or value is a ScenarioError naming it and the fix. ``tags``
    (TeamTags): the default reference tags must not use a robot's id."""
    source, d = scn.source, dict(scn.camera or {})
    check_keys(source, 'camera', d, CAMERA_KEYS)
    dflt = profile.camera
    if not dflt and 'position' not in d:
        fail(source, 'camera.position', 'profile %r has no default camera' % profile.name,
             'give camera: {position: [x, y, z]}')
    cx, cy = _path_centre(scn)
    pos = _pair(source, 'camera.position', d['position'], 3) if 'position' in d \
        else (cx, cy, float(dflt['z']))
    if pos[2] <= 0:
        fail(source, 'camera.position[2]', 'the camera must be above the floor (z > 0)',
             'give its height in metres')
    tilt = _pair(source, 'camera.tilt_deg', d.get('tilt_deg', [0.0, 0.0]), 2)
    res = d.get('resolution', dflt.get('resolution', [1920, 1080]))
    if not (isinstance(res, (list, tuple)) and len(res) == 2
            and all(isinstance(x, int) and not isinstance(x, bool) and 16 <= x <= 8192
                    for x in res)):
        fail(source, 'camera.resolution', 'expected [width, height] in pixels, got %r' % (res,),
             'e.g. [1920, 1080] or [1280, 720]')
    f = number(source, 'camera.f', d.get('f', dflt.get('f', 1400.0) * res[0] / 1920.0), True)
    rate = number(source, 'camera.rate', d.get('rate', 30.0), True)
    if not 1.0 <= rate <= 120.0:
        fail(source, 'camera.rate', '%g Hz is not a camera rate' % rate, 'give 15 to 30 Hz')
    out = dict(position=pos, tilt_deg=tilt,
               yaw_deg=number(source, 'camera.yaw_deg', d.get('yaw_deg', 0.0)),
               resolution=(res[0], res[1]), f=f, rate=rate,
               blur=_nonneg(source, 'camera.blur', d.get('blur', 0.5)),
               noise=_nonneg(source, 'camera.noise', d.get('noise', 2.5)),
               exposure=number(source, 'camera.exposure', d.get('exposure', 1.0), True),
               seed=int(d.get('seed', scn.seed)))
    calibrate = d.get('calibrate', True)
    if not isinstance(calibrate, bool):
        fail(source, 'camera.calibrate', 'expected true or false, got %r' % (calibrate,),
             'true: from the reference tags; false: the pose given here')
    if 'reference_tags' in d:
        refs = _reference_tags(source, d['reference_tags'])
    else:
        hw, hh = pos[2] * res[0] / (2 * f), pos[2] * res[1] / (2 * f)
        s = REFERENCE_SPREAD
        refs = tuple(ReferenceTag(i, round(pos[0] + sx * s * hw, 4), round(pos[1] + sy * s * hh, 4),
                                  tags.size)
                     for i, (sx, sy) in zip(REFERENCE_IDS, ((-1, -1), (1, -1), (1, 1), (-1, 1))))
    clash = sorted({t.id for t in refs} & {r.tag_id for r in tags.robots})
    if clash:
        fail(source, 'camera.reference_tags', 'tag %d is both a robot\'s and a reference tag'
             % clash[0], 'give the reference tags ids no robot wears')
    if calibrate and len(refs) < 4:
        fail(source, 'camera.reference_tags', '%d reference tags; the calibration needs at '
             'least 4' % len(refs), 'add reference tags, or calibrate: false')
    return CameraSetup(reference_tags=refs, calibrate=calibrate, **out)


def _nonneg(source, key, v):
    v = number(source, key, v)
    if v < 0:
        fail(source, key, 'must be >= 0, got %r' % v, 'give 0 for none')
    return v


def _reference_tags(source, refs):
    if not isinstance(refs, list):
        fail(source, 'camera.reference_tags', 'expected a list of {id, x, y, size}',
             'e.g. [{id: 583, x: -0.6, y: -0.4, size: 0.04}]')
    out, seen = [], set()
    for k, t in enumerate(refs):
        key = 'camera.reference_tags[%d]' % k
        check_keys(source, key, t, {'id', 'x', 'y', 'size'}, required=('id', 'x', 'y', 'size'))
        tid = t['id']
        if isinstance(tid, bool) or not isinstance(tid, int) or not 0 <= tid < TAG36H11_CODES:
            fail(source, key + '.id', 'expected a tag36h11 id 0..586, got %r' % (tid,),
                 'give the printed tag\'s id')
        if tid in seen:
            fail(source, key + '.id', 'tag %d listed twice' % tid, 'list each tag once')
        seen.add(tid)
        out.append(ReferenceTag(tid, number(source, key + '.x', t['x']),
                                number(source, key + '.y', t['y']),
                                number(source, key + '.size', t['size'], True)))
    return tuple(out)


def _path_centre(scn):
    """The centre of the reference path's extent over its first lap (or 60 s)."""
    traj = scn.make_trajectory()
    period = getattr(traj, 'period', None) or 60.0
    pts = [traj.position(k * period / 64.0) for k in range(64)]
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return round(0.5 * (min(xs) + max(xs)), 6), round(0.5 * (min(ys) + max(ys)), 6)
