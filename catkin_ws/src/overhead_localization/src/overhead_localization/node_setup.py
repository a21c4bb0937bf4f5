"""What the /overhead_localization node is given, checked, without ROS: the robots' tags from its
parameters, and where the camera's pose in ``world`` comes from (a calibration file, a pose by
hand, or reference tags to calibrate from). Errors name the parameter and the fix.
"""
from dataclasses import dataclass
from typing import Optional, Tuple

from .camera import PinholeCamera
from .pose import RobotTag


@dataclass(frozen=True)
class Roster:
    """The robots' tags (pose.RobotTag, heading offsets in rad), the tag size and height [m]."""
    robots: Tuple[RobotTag, ...]
    tag_size: float
    tag_height: float


def roster_from_params(robots, tag_size, tag_height):
    """The Roster from the node's ~robots ({robot: {tag_id, heading_offset_deg}}), ~tag_size
    and ~tag_height (checked by roster.robot_tags and roster.tag_geometry)."""
    from . import roster as roster_mod
    if not isinstance(robots, dict) or not robots:
        raise ValueError('~robots: expected {robot: {tag_id: N, heading_offset_deg: 0}}, got %r. '
                         'Fix: give the roster\'s robots (team.launch does)' % (robots,))
    entries = []
    for name, entry in sorted(robots.items()):
        if not isinstance(entry, dict):
            raise ValueError('~robots.%s: expected {tag_id, heading_offset_deg}, got %r. Fix: '
                             'give its tag id' % (name, entry))
        unknown = sorted(set(entry) - {'tag_id', 'heading_offset_deg'})
        if unknown:
            raise ValueError('~robots.%s.%s: unknown key. Fix: use tag_id, heading_offset_deg'
                             % (name, unknown[0]))
        entries.append(dict(entry, name=str(name)))
    doc = {'robots': entries, 'tag_size': tag_size, 'tag_height': tag_height}
    try:
        tags = roster_mod.robot_tags(doc)
        size, height = roster_mod.tag_geometry(doc)
    except ValueError as e:
        raise ValueError('~robots, ~tag_size, ~tag_height: %s. Fix: give the roster\'s '
                         '(team.launch does)' % e) from None
    return Roster(tuple(tags), size, height)


@dataclass
class PoseSource:
    """Where the camera's pose comes from: ``file`` (the calibration's YAML), ``by_hand``
    ({position, tilt_deg, yaw_deg}) or ``references`` (reference tags to calibrate from)."""
    file: str = ''
    by_hand: Optional[dict] = None
    references: Optional[list] = None
    result: object = None   # the calibration, once done from references

    @classmethod
    def from_params(cls, file, by_hand, references):
        given = [n for n, v in (('camera_pose_file', file), ('camera_pose', by_hand)) if v]
        if len(given) > 1:
            raise ValueError('~camera_pose_file and ~camera_pose both given. Fix: give one')
        if not given and not references:
            raise ValueError('the camera\'s pose: none given. Fix: ~camera_pose_file (from '
                             '`rosrun overhead_localization calibrate`), ~camera_pose {position, '
                             'tilt_deg, yaw_deg}, or ~reference_tags to calibrate from')
        if by_hand is not None and by_hand != '':
            if not isinstance(by_hand, dict) or 'position' not in by_hand:
                raise ValueError('~camera_pose: expected {position: [x, y, z], tilt_deg: [tx, '
                                 'ty], yaw_deg}, got %r' % (by_hand,))
            unknown = sorted(set(by_hand) - {'position', 'tilt_deg', 'yaw_deg'})
            if unknown:
                raise ValueError('~camera_pose.%s: unknown key. Fix: use position, tilt_deg, '
                                 'yaw_deg' % unknown[0])
        return cls(str(file or ''), by_hand or None, references or None)

    def describe(self):
        if self.file:
            return 'from %s' % self.file
        if self.by_hand:
            return 'by hand %s' % (self.by_hand,)
        return 'to calibrate from %d reference tags' % len(self.references)

    def quality(self):
        r = self.result
        if r is not None:
            return ' (calibrated from reference tags %s, reprojection rms %.3f px, tilt %.3f deg%s)' \
                % (' '.join(str(i) for i in r.tags_used), r.reprojection_rms_px, r.tilt_deg,
                   '; not seen: %s' % ' '.join(str(i) for i in r.tags_missing)
                   if r.tags_missing else '')
        return ''

    def camera(self, intrinsics, distortion, gray):
        """The PinholeCamera; from references, calibrated on image ``gray`` (ValueError when
        it cannot be: the next image may do)."""
        from . import calibration
        if self.file:
            return calibration.load_camera_pose(self.file, intrinsics)
        if self.by_hand:
            p = self.by_hand
            x, y, z = (float(v) for v in p['position'])
            tx, ty = (float(v) for v in p.get('tilt_deg', (0.0, 0.0)))
            return PinholeCamera.overhead(intrinsics, z, x, y, tx, ty, float(p.get('yaw_deg', 0)))
        self.result = calibration.calibrate_image(
            gray, calibration.parse_reference_tags(self.references, '~reference_tags'),
            intrinsics, distortion)
        return self.result.camera(intrinsics)


def make_tracker(camera, roster, refinement='lines', stale_after=0.5, full_scan_every=30,
                 max_speed=0.13, max_turn_rate=4.0):
    """The node's tracker.Tracker: the roster's tags, the filter's stale time [s] and the
    robots' top speed [m/s] and turn rate [rad/s] (its gates), a full-frame scan cycle at least
    every ``full_scan_every`` images, corners refined by ``refinement``."""
    from .detect import REFINEMENTS, TagDetector
    from .filter import FilterParams
    from .tracker import Tracker, TrackerParams, detector_params
    if refinement not in REFINEMENTS:
        raise ValueError('~refinement: %r is not one of %s. Fix: use lines (the default)'
                         % (refinement, ', '.join(REFINEMENTS)))
    tracker = Tracker(camera, roster.robots, roster.tag_size, roster.tag_height,
                      params=TrackerParams(full_scan_every=int(full_scan_every)),
                      filter_params=FilterParams(stale_after=float(stale_after),
                                                 max_speed=float(max_speed),
                                                 max_turn_rate=float(max_turn_rate)))
    if refinement != 'lines':   # the tracker's default detector refines with lines
        tracker.detector = TagDetector(refinement, **detector_params(tracker.cell_px or 0.0))
    return tracker
