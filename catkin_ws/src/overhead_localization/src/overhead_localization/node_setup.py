"""What the /overhead_localization node is given, checked, without ROS: the robots' tags from its
parameters, and where the camera's pose in ``world`` comes from (a calibration file, a pose by
hand, or reference tags to calibrate from). Errors name the parameter and the fix.
"""
import math
from dataclasses import dataclass
from typing import Optional, Tuple

from .camera import PinholeCamera
from .pose import RobotTag

TAG36H11_CODES = 587


@dataclass(frozen=True)
class Roster:
    """The robots' tags (pose.RobotTag, heading offsets in rad), the tag size and height [m]."""
    robots: Tuple[RobotTag, ...]
    tag_size: float
    tag_height: float


def _positive(name, v, zero_ok=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
            or v < 0 or (v == 0 and not zero_ok):
        raise ValueError('~%s: expected a number %s 0 [m], got %r. Fix: give the roster\'s %s'
                         % (name, '>=' if zero_ok else '>', v, name))
    return float(v)


def roster_from_params(robots, tag_size, tag_height):
    """The Roster from the node's ~robots ({robot: {tag_id, heading_offset_deg}}), ~tag_size
    and ~tag_height."""
    if not isinstance(robots, dict) or not robots:
        raise ValueError('~robots: expected {robot: {tag_id: N, heading_offset_deg: 0}}, got %r. '
                         'Fix: give the roster\'s robots (team.launch does)' % (robots,))
    out, by_tag = [], {}
    for name, entry in sorted(robots.items()):
        if not isinstance(entry, dict) or 'tag_id' not in entry:
            raise ValueError('~robots.%s: expected {tag_id, heading_offset_deg}, got %r. Fix: '
                             'give its tag id' % (name, entry))
        unknown = sorted(set(entry) - {'tag_id', 'heading_offset_deg'})
        if unknown:
            raise ValueError('~robots.%s.%s: unknown key. Fix: use tag_id, heading_offset_deg'
                             % (name, unknown[0]))
        tag = entry['tag_id']
        if isinstance(tag, bool) or not isinstance(tag, int) or not 0 <= tag < TAG36H11_CODES:
            raise ValueError('~robots.%s.tag_id: expected a tag36h11 id 0..586, got %r. Fix: '
                             'give the printed tag\'s id' % (name, tag))
        if tag in by_tag:
            raise ValueError('~robots: tag %d is given to both %s and %s. Fix: give each robot '
                             'its own tag' % (tag, by_tag[tag], name))
        by_tag[tag] = name
        off = entry.get('heading_offset_deg', 0.0)
        if isinstance(off, bool) or not isinstance(off, (int, float)) or not math.isfinite(off):
            raise ValueError('~robots.%s.heading_offset_deg: expected a number, got %r. Fix: '
                             'give the tag\'s turn against the robot\'s forward [deg]'
                             % (name, off))
        out.append(RobotTag(str(name), tag, math.radians(off)))
    return Roster(tuple(out), _positive('tag_size', tag_size),
                  _positive('tag_height', tag_height, zero_ok=True))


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


@dataclass
class Frame:
    """What the tracker made of one image."""
    poses: dict          # robot -> pose (x, y, theta attributes) published for it
    detected: set        # robots whose tag was found
    detections: list     # detect.Detection of the roster's tags
    warnings: list       # texts
    full_scan: bool = True


class FullFrameTracker:
    """Interim: every image searched whole, no filter (tracker.Tracker replaces it)."""

    def __init__(self, camera, roster, refinement='lines', stale_after=0.5, full_scan_every=15,
                 distortion=None):
        from .detect import TagDetector
        from .pose import Localizer
        self.detector = TagDetector(refinement)
        self.localizer = Localizer(camera, roster.robots, roster.tag_size, roster.tag_height)

    def process(self, t, gray):
        dets = self.detector.detect(gray)
        poses, rejected = self.localizer.locate(dets)
        known = [d for d in dets if d.tag_id in self.localizer.by_id]
        return Frame(poses, set(poses), known, ['tag %d rejected: %s' % r for r in rejected])


def make_tracker(camera, roster, **kw):
    return FullFrameTracker(camera, roster, **kw)
