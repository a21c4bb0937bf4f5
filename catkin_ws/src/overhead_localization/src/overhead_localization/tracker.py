"""Frame-to-frame tracking of the roster's robots: detection in search windows around each
known robot's predicted tag, full-frame scans split into bands over successive frames, the
duplicate-id rule, the plane-method poses and a PoseFilter per robot (no ROS, no clock).

Reference overhead_localization.md section 8.2 ("a full-frame scan every N frames or whenever a
robot is lost, and ROI crops around predicted robots in between"), 8.4 (shape checks, in
detect.py and pose.py) and 8.5 (filter.py); section 7 measured that ROI crops cost a fraction
of a full frame.

Per frame (``Tracker.process(stamp, gray)``):

1. Windows: for each tracked robot (filter initialised, not stale, its id not under suspicion)
   the predicted tag outline (black square plus the white border) is projected, and its
   bounding box grown by ``window_margin`` plus twice the distance the robot can drive at top
   speed since it was last measured; overlapping windows are merged into one box.
2. Full-frame scan: a scan cycle covers the frame in ``scan_bands`` horizontal bands, one band
   per frame, so that its cost is spread over the frames instead of landing on one (the
   periodic full scan is amortised). Neighbouring bands overlap by a whole tag's image, so
   every tag lies entirely inside at least one band. A cycle starts every
   ``full_scan_every`` frames, and at once (back to back) while any roster robot is not
   tracked, so that new and lost robots are found. ``scan_bands=1`` scans the whole frame
   in one go.
3. All windows' and the band's ArucoDetector candidates are gathered; a quad found by two
   regions is kept once; ids not in the roster are dropped; each tag is refined once
   ('lines', in one batch: detect.refine_lines_many).
4. Duplicate rule: a roster id seen as two distinct quads in one frame, or at two places that
   no robot could connect within one scan cycle, is not trusted at all (neither copy): a
   warning names the id, the robot's filter is reset, and the id stays untrusted until a
   complete scan cycle sees it at one place only.
5. Recovery: a tracked robot whose id no region found (ArucoDetector misses ~2 % of 19 px
   tags at 720p) is looked for at its predicted corners: they are refined like any candidate,
   and accepted only when the tag's 64 cells read as its id with at most ``max_bit_errors``
   wrong (detect.tag_errors).
6. Poses by the floor-plane method (pose.Localizer, heading offsets from the roster), then
   each robot's PoseFilter; a gated-out measurement is listed with its reason.

Time comes in as the image stamp [s]; stamps going back reset every filter (with a warning).
"""
import math
import time
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

import numpy as np

from .detect import Detection, TagDetector, tag_errors
from .filter import FilterParams, PoseFilter
from .pose import Localizer, tag_corners, tag_corners_many
from .roster import robot_tags, tag_geometry
from .tags import BLACK_CELLS, TAG36H11_CELLS

# ArucoDetector thresholds for tracking (adaptive-threshold window sizes [px]), chosen by the
# tags' cell size in the image; measured on the issue's render (blur 0.5 px, noise 2.5):
# - 720p (19 px tags, 2.4 px cells): OpenCV's default windows 3, 13, 23 find 120/120 tags at 40
#   field positions x 3; 3 and 13 alone find 120/120 too at about 2/3 of the cost; one window
#   (13, 9, 17 or 5) misses 4-17 of 120. In 80 px crops every setting tried misses ~2 %.
# - 1080p (29 px tags, 3.6 px cells): one window of 9, 11 or 13 px finds 800/800 tags in crops
#   and 120/120 in full frames, at 0.6x the cost of 3 and 13.
SMALL_CELL_PARAMS = dict(adaptiveThreshWinSizeMin=3, adaptiveThreshWinSizeMax=13,
                         adaptiveThreshWinSizeStep=10)
LARGE_CELL_PARAMS = dict(adaptiveThreshWinSizeMin=11, adaptiveThreshWinSizeMax=11,
                         adaptiveThreshWinSizeStep=10)
LARGE_CELL_PX = 3.0  # [px] smallest cell (black square / 8) for which LARGE_CELL_PARAMS hold


def detector_params(cell_px):
    """ArucoDetector thresholds for tags whose smallest cell is cell_px [px] in the image."""
    return dict(LARGE_CELL_PARAMS if cell_px >= LARGE_CELL_PX else SMALL_CELL_PARAMS)


CONTEXT_PX = 8       # [px] beyond a tag's white border that ArucoDetector needs (its threshold
                     # window of up to 13 px, and minDistanceToBorder = 3 px from a crop's edge)


@dataclass(frozen=True)
class TrackerParams:
    """Parameters of Tracker.

    full_scan_every  [frames]  a full-frame scan cycle starts at least this often (counted
                               from the previous cycle's start) while every robot is tracked
    scan_bands       [count]   bands a full-frame scan is split into, one band per frame
    max_bit_errors   [count]   cells (of 64) that may read wrong when a tracked robot missed
                               by ArucoDetector is found from its predicted corners
                               (tag36h11's codes differ in >= 11 bits)
    window_margin    [m]       a search window's margin around the predicted tag outline;
                               it grows by twice the filter's max_speed times the time since
                               the robot's last measurement (the filter's gate, filter.py)
    """
    full_scan_every: int = 30
    scan_bands: int = 4
    window_margin: float = 0.01
    max_bit_errors: int = 2

    def __post_init__(self):
        for name in ('full_scan_every', 'scan_bands', 'max_bit_errors'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) \
                    or value < (0 if name == 'max_bit_errors' else 1):
                raise ValueError('TrackerParams.%s = %r: give a whole number >= %d'
                                 % (name, value, 0 if name == 'max_bit_errors' else 1))
        if not (isinstance(self.window_margin, (int, float)) and
                math.isfinite(self.window_margin) and self.window_margin >= 0):
            raise ValueError('TrackerParams.window_margin = %r: give metres >= 0'
                             % (self.window_margin,))


@dataclass(frozen=True)
class TrackedPose:
    """A tracked robot's filtered pose at the frame's stamp: x, y [m], theta [rad], forward
    speed v [m/s], turn rate w [rad/s], age [s] since its last accepted measurement (0 when
    measured in this frame), and whether its tag was measured in this frame."""
    name: str
    x: float
    y: float
    theta: float
    v: float
    w: float
    age: float
    detected: bool


@dataclass
class FrameResult:
    """What Tracker.process found in one frame.

    poses      {name: TrackedPose} of the robots tracked now (not stale, id trusted)
    detected   names whose tag was measured and accepted by their filter in this frame
    recovered  those of them found from their predicted corners, not by ArucoDetector
    warnings   human-readable problems (duplicate ids, stamps going back)
    rejected   (tag id, reason) of roster tags found but not used: refinement or shape checks
               failed, duplicate id, filter outlier
    full_scan  whether this frame scanned a band of a full-frame scan (scan_box: which)
    windows    the search windows (u0, v0, u1, v1) [px, half-open] detected in
    timings    wall seconds: 'detect' (ArucoDetector), 'refine', 'pose' (planes + filters),
               'total'; and 'cpu', this thread's CPU seconds for the whole call (time.thread_time:
               a node's other threads and other processes do not count)
    """
    stamp: float
    poses: Dict[str, TrackedPose] = field(default_factory=dict)
    detected: List[str] = field(default_factory=list)
    recovered: List[str] = field(default_factory=list)
    warnings: List[str] = field(default_factory=list)
    rejected: List[Tuple[int, str]] = field(default_factory=list)
    full_scan: bool = False
    scan_box: Optional[Tuple[int, int, int, int]] = None
    windows: List[Tuple[int, int, int, int]] = field(default_factory=list)
    timings: Dict[str, float] = field(default_factory=dict)


def _overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _inside(a, b):
    """Box a lies within box b."""
    return a[0] >= b[0] and a[1] >= b[1] and a[2] <= b[2] and a[3] <= b[3]


def merge_boxes(boxes):
    """Boxes (u0, v0, u1, v1) with every overlapping pair replaced by their union, until none
    overlap: so that no tag is detected in two windows, and no pixel is processed twice."""
    boxes = [tuple(b) for b in boxes]
    merged = True
    while merged:
        merged = False
        for i in range(len(boxes)):
            for j in range(i + 1, len(boxes)):
                if _overlap(boxes[i], boxes[j]):
                    a, b = boxes[i], boxes.pop(j)
                    boxes[i] = (min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]),
                                max(a[3], b[3]))
                    merged = True
                    break
            if merged:
                break
    return boxes


def _times(n):
    return 'twice' if n == 2 else '%d times' % n


class Tracker:
    """The roster's robots tracked from frame to frame (module docstring). ``robots`` is a
    list of pose.RobotTag (see roster.robot_tags), tag_size and tag_height [m]; ``detector``
    a detect.TagDetector (default: 'lines' refinement, thresholds by detector_params for the
    smallest cell the tags show in this camera)."""

    def __init__(self, camera, robots, tag_size, tag_height, params=TrackerParams(),
                 filter_params=FilterParams(), detector=None):
        self.camera = camera
        self.params = params
        self.filter_params = filter_params
        self.localizer = Localizer(camera, robots, tag_size, tag_height)
        self.robots = list(robots)
        self.by_id = {r.tag_id: r for r in self.robots}
        self._tags = {r.name: r.tag_id for r in self.robots}
        self.tag_size = float(tag_size)
        self.tag_height = float(tag_height)
        self.outline = self.tag_size * TAG36H11_CELLS / BLACK_CELLS  # white border included
        self._bands = self._band_boxes()
        self.min_side = self._smallest_side_px()
        self.cell_px = None if self.min_side is None else 2.0 * self.min_side / BLACK_CELLS
        self.detector = detector if detector is not None else TagDetector(
            'lines', **detector_params(self.cell_px or 0.0))
        self.reset()

    def _smallest_side_px(self):
        """Half the shortest black-square side [px] a tag shows anywhere in the image (sampled
        at its corners, edges' middles and centre): no smaller quad needs finding. Half, so
        that a tag seen at a slant or a camera-pose error does not lose it."""
        W, H = self.camera.width, self.camera.height
        pts = self.camera.image_to_plane([(u, v) for u in (0, (W - 1) / 2, W - 1)
                                          for v in (0, (H - 1) / 2, H - 1)], self.tag_height)
        sides = []
        for x, y in pts:
            uv = self.camera.project(tag_corners(x, y, 0.0, self.tag_size, self.tag_height))
            if np.all(np.isfinite(uv)):
                sides.append(float(np.min(np.hypot(*(uv[[1, 2, 3, 0]] - uv).T))))
        return 0.5 * min(sides) if sides else None

    @classmethod
    def from_roster(cls, camera, roster, **kwargs):
        """A Tracker for a roster mapping (INTERFACE.md; roster.robot_tags, tag_geometry)."""
        size, height = tag_geometry(roster)
        return cls(camera, robot_tags(roster), size, height, **kwargs)

    def reset(self):
        """Forget every robot and restart the scan cycle."""
        self.filters = {r.name: PoseFilter(self.filter_params) for r in self.robots}
        self.frame = 0
        self._stamp = None
        self._band = None              # next band of the running cycle, None: no cycle
        self._cycle_start = None       # frame number of the last cycle's start
        self._cycle_seen = {}          # tag id -> [(stamp, x, y)] found by this cycle's bands
        self._cycle_dup = set()        # ids found duplicated during this cycle
        self.suspect = set()           # ids not trusted until a cycle sees them once

    def _outline_px(self, x, y, theta):
        """Image corners (4 x 2 px) of a tag outline at a planar pose."""
        return self.camera.project(tag_corners(x, y, theta, self.outline, self.tag_height))

    def _band_boxes(self):
        """The scan bands: horizontal strips overlapping by the largest tag outline's image
        (sampled at the image's corners, edges' middles and centre, at 45 deg where its box
        is widest) plus CONTEXT_PX on each side."""
        W, H = self.camera.width, self.camera.height
        n = self.params.scan_bands
        if n == 1:
            return [(0, 0, W, H)]
        us, vs = (0, (W - 1) / 2, W - 1), (0, (H - 1) / 2, H - 1)
        pts = self.camera.image_to_plane([(u, v) for u in us for v in vs], self.tag_height)
        extent = 0.0
        for x, y in pts:
            uv = self._outline_px(x, y, math.pi / 4)
            if np.all(np.isfinite(uv)):
                extent = max(extent, float(np.ptp(uv[:, 1])))
        overlap = int(math.ceil(extent)) + 2 * CONTEXT_PX
        step = int(math.ceil(H / n))
        return [(0, max(0, k * step - overlap // 2), W, min(H, (k + 1) * step + overlap // 2))
                for k in range(n)]

    def _windows(self, estimates):
        """The search windows (u0, v0, u1, v1) of robots' predicted poses (FilteredPose
        list), all projected at once; those that fall outside the image are left out."""
        if not estimates:
            return []
        corners = tag_corners_many([e.x for e in estimates], [e.y for e in estimates],
                                   [e.theta for e in estimates], self.outline, self.tag_height)
        uv = self.camera.project(corners.reshape(-1, 3)).reshape(-1, 4, 2)
        lo, hi = uv.min(axis=1), uv.max(axis=1)                                  # N x 2
        px_per_m = np.max(hi - lo, axis=1) / (self.outline * math.sqrt(2.0))   # box <= diagonal
        # The prediction can be off by twice the top speed times the time since the last
        # measurement (a reversal), as in the filter's gate.
        age = np.maximum([e.age for e in estimates], 0.0)
        grow = self.params.window_margin + 2.0 * self.filter_params.max_speed * age
        margin = (px_per_m * grow + CONTEXT_PX)[:, None]
        with np.errstate(invalid='ignore'):
            b0 = np.floor(lo - margin)
            b1 = np.ceil(hi + margin) + 1
        boxes = []
        W, H = self.camera.width, self.camera.height
        for i in range(len(estimates)):
            if not (np.all(np.isfinite(b0[i])) and np.all(np.isfinite(b1[i]))):
                continue
            u0, v0 = max(int(b0[i, 0]), 0), max(int(b0[i, 1]), 0)
            u1, v1 = min(int(b1[i, 0]), W), min(int(b1[i, 1]), H)
            if u1 - u0 >= 2 * CONTEXT_PX and v1 - v0 >= 2 * CONTEXT_PX:
                boxes.append((u0, v0, u1, v1))
        return boxes

    def _check_image(self, gray):
        g = np.asarray(gray)
        if g.dtype != np.uint8 or g.ndim != 2:
            raise ValueError('Tracker.process: expected a mono8 image (H x W uint8), got %s %s; '
                             'convert bgr8 with cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)'
                             % (g.dtype, g.shape))
        if g.shape != (self.camera.height, self.camera.width):
            raise ValueError('Tracker.process: image is %d x %d but the camera is %d x %d: '
                             'give the intrinsics of this image size'
                             % (g.shape[1], g.shape[0], self.camera.width, self.camera.height))
        return g

    def process(self, stamp, gray):
        """Track the robots in one mono8 image taken at stamp [s]; returns a FrameResult."""
        t_start, c_start = time.perf_counter(), time.thread_time()
        gray = self._check_image(gray)
        stamp = float(stamp)
        res = FrameResult(stamp)
        if self._stamp is not None and stamp < self._stamp:
            res.warnings.append('image stamp went back from %.3f to %.3f s: every robot '
                                'forgotten' % (self._stamp, stamp))
            self.reset()
        self._stamp = stamp
        params = self.params

        # 1. which robots are tracked, and their windows
        estimates = {}
        for r in self.robots:
            est = self.filters[r.name].estimate(stamp)
            if est is not None and not est.stale and r.tag_id not in self.suspect:
                estimates[r.name] = est
        untracked = len(estimates) < len(self.robots)

        # 2. the scan band of this frame, if any
        if self._band is None and (untracked or self._cycle_start is None
                                   or self.frame - self._cycle_start >= params.full_scan_every):
            self._band, self._cycle_start = 0, self.frame
            self._cycle_seen, self._cycle_dup = {}, set()
        band = None
        if self._band is not None:
            band = self._band
            res.full_scan, res.scan_box = True, self._bands[band]
        windows = [box for box in self._windows(list(estimates.values()))
                   if not (band is not None and _inside(box, res.scan_box))]
        res.windows = merge_boxes(windows)

        # 3. candidates of every region, each quad once, roster ids only
        t0 = time.perf_counter()
        found = []                     # (Detection, from the band)
        regions = [(b, False) for b in res.windows]
        if band is not None:
            regions.append((res.scan_box, True))
        for box, is_band in regions:
            for cand in self.detector.candidates(gray, box, self.min_side):
                if cand.tag_id not in self.by_id:
                    continue           # unknown ids are ignored
                same = None
                for k, (other, _) in enumerate(found):
                    if other.tag_id == cand.tag_id and self._same_quad(other, cand):
                        same = k
                        break
                if same is None:
                    found.append((cand, is_band))
                elif is_band:
                    found[same] = (found[same][0], True)
        t1 = time.perf_counter()

        # 4. the duplicate rule within the frame
        counts = {}
        for cand, _ in found:
            counts[cand.tag_id] = counts.get(cand.tag_id, 0) + 1
        duplicated = {i for i, n in counts.items() if n > 1}
        for tag_id in sorted(duplicated):
            res.warnings.append('tag id %d seen %s in one frame: neither trusted'
                                % (tag_id, _times(counts[tag_id])))
            res.rejected.extend((tag_id, 'duplicate id') for _ in range(counts[tag_id]))
        kept = [(c, b) for c, b in found if c.tag_id not in duplicated]
        dets, rejected = self.detector.finish(gray, [c for c, _ in kept])
        res.rejected.extend(rejected)
        recovered = self._recover(gray, estimates, counts)
        dets.extend(recovered)
        from_band = {c.tag_id for c, b in kept if b}
        t2 = time.perf_counter()

        # 5. poses and filters
        poses, rejected = self.localizer.locate(dets)
        res.rejected.extend(rejected)
        if band is not None:
            self._cycle_dup |= duplicated
            duplicated |= self._cycle_check(stamp, poses, from_band, res)
        for tag_id in duplicated:
            self._distrust(tag_id)
        for name, pose in poses.items():
            tag_id = self._tag_of(name)
            if tag_id in self.suspect:
                res.rejected.append((tag_id, 'not trusted since it was seen twice, until a '
                                             'full-frame scan sees it once'))
                continue
            status, reason = self.filters[name].update(stamp, pose.x, pose.y, pose.theta)
            if status == 'rejected':
                res.rejected.append((tag_id, reason))
            else:
                res.detected.append(name)
                if any(d.tag_id == tag_id for d in recovered):
                    res.recovered.append(name)
        if band is not None:
            self._band += 1
            if self._band == len(self._bands):
                self._end_cycle()
        for r in self.robots:
            if r.tag_id in self.suspect:
                continue
            est = self.filters[r.name].estimate(stamp)
            if est is not None and not est.stale:
                res.poses[r.name] = TrackedPose(r.name, est.x, est.y, est.theta, est.v, est.w,
                                                est.age, r.name in res.detected)
        self.frame += 1
        t3 = time.perf_counter()
        res.timings = {'detect': t1 - t0, 'refine': t2 - t1, 'pose': t3 - t2,
                       'total': t3 - t_start, 'cpu': time.thread_time() - c_start}
        return res

    def _recover(self, gray, estimates, counts):
        """Detections of tracked robots that no region found, from their predicted black-square
        corners refined by the edge-line fit, when the cells read as the robot's id."""
        missing = [(name, est) for name, est in estimates.items()
                   if self._tags[name] not in counts]
        if not missing:
            return []
        corners = tag_corners_many([e.x for _, e in missing], [e.y for _, e in missing],
                                   [e.theta for _, e in missing], self.tag_size,
                                   self.tag_height)
        uv = self.camera.project(corners.reshape(-1, 3)).reshape(-1, 4, 2)
        guesses = [Detection(self._tags[name], uv[i]) for i, (name, _) in enumerate(missing)
                   if np.all(np.isfinite(uv[i]))]
        refined, _ = self.detector.finish(gray, guesses)   # failures: simply not found
        out = []
        for det in refined:
            errors = tag_errors(gray, det.corners, det.tag_id)
            if errors is not None and errors <= self.params.max_bit_errors:
                out.append(det)
        return out

    def _tag_of(self, name):
        return self._tags[name]

    @staticmethod
    def _same_quad(a, b):
        """Two candidates are one quad found by two regions: centres closer than half the
        shorter side (two real tags cannot overlap that much)."""
        side = min(np.min(np.hypot(*(np.roll(c, -1, axis=0) - c).T))
                   for c in (a.corners, b.corners))
        return float(np.hypot(*(a.corners.mean(axis=0) - b.corners.mean(axis=0)))) < side / 2

    def _cycle_check(self, stamp, poses, from_band, res):
        """Ids that this cycle's bands found at two places no robot could connect (a copy in
        another band, seen in an earlier frame): warned about, returned."""
        dup = set()
        fp = self.filter_params
        for name, pose in poses.items():
            tag_id = self._tag_of(name)
            if tag_id not in from_band:
                continue
            seen = self._cycle_seen.setdefault(tag_id, [])
            for t, x, y in seen:
                reach = 2 * self.outline + fp.gate_position + fp.max_speed * (stamp - t)
                if math.hypot(pose.x - x, pose.y - y) > reach:
                    dup.add(tag_id)
                    res.warnings.append('tag id %d seen at two places %.0f mm apart in one '
                                        'full-frame scan: neither trusted'
                                        % (tag_id, 1e3 * math.hypot(pose.x - x, pose.y - y)))
                    res.rejected.append((tag_id, 'duplicate id'))
                    break
            seen.append((stamp, pose.x, pose.y))
        self._cycle_dup |= dup
        return dup

    def _distrust(self, tag_id):
        self.suspect.add(tag_id)
        robot = self.by_id[tag_id]
        self.filters[robot.name].reset()

    def _end_cycle(self):
        """A complete scan cycle: an untrusted id seen at one place only (and not duplicated
        within a frame) during it is trusted again."""
        for tag_id in list(self.suspect):
            if tag_id in self._cycle_seen and tag_id not in self._cycle_dup:
                self.suspect.discard(tag_id)
        self._band = None
