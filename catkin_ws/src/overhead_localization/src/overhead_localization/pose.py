"""Planar robot poses from a tag's four image corners by the floor-plane method (no ROS).

Reference overhead_localization.md sections 5, 7 and 8.3 (Robotarium's tag tracker does the
same with a floor homography): each corner's ray is intersected with the plane z = h of the
tag (camera.py), the position is the mean of the four plane points, and the heading is the
circular mean of the tag's two forward edges (bottom-left -> top-left and bottom-right ->
top-right of the printed image, whose "up" is the robot's forward, INTERFACE.md). No 6-DoF PnP
and no Euler angle: PnP's mirrored solution is what makes heading jump (reference 7).

Corner order everywhere: the official image's top-left, top-right, bottom-right, bottom-left
(TL, TR, BR, BL), i.e. front-left, front-right, back-right, back-left of the robot.
"""
import math
from dataclasses import dataclass, field

import numpy as np

TL, TR, BR, BL = 0, 1, 2, 3


def wrap_angle(a):
    """a [rad] wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def tag_corners(x, y, theta, size, h):
    """World corners (4 x 3, TL TR BR BL) of the black square of edge ``size`` [m] of a tag at
    planar pose (x, y, theta) [m, m, rad], lying face up at height h [m], forward along theta."""
    half = size / 2.0
    local = np.array([[half, half], [half, -half], [-half, -half], [-half, half]])  # fwd, left
    c, s = math.cos(theta), math.sin(theta)
    xy = local @ np.array([[c, s], [-s, c]]) + (x, y)
    return np.column_stack([xy, np.full(4, float(h))])


def tag_corners_many(x, y, theta, size, h):
    """tag_corners for N poses at once (x, y, theta: length-N arrays): N x 4 x 3."""
    half = size / 2.0
    local = np.array([[half, half], [half, -half], [-half, -half], [-half, half]])
    x, y, theta = (np.asarray(a, dtype=float).reshape(-1) for a in (x, y, theta))
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    out = np.empty((len(x), 4, 3))
    out[..., 0] = local[:, 0] * c - local[:, 1] * s + x[:, None]
    out[..., 1] = local[:, 0] * s + local[:, 1] * c + y[:, None]
    out[..., 2] = h
    return out


def heading_from_plane_corners(pts, edges='forward'):
    """Heading [rad] of a tag from its plane corners (4 x 2, TL TR BR BL): the circular mean
    of the two forward edges (``edges='forward'``), or of all four edges with the left-to-right
    ones turned by +90 degrees (``edges='all'``)."""
    p = np.asarray(pts, dtype=float)
    vecs = [p[TL] - p[BL], p[TR] - p[BR]]
    if edges == 'all':
        for right in (p[TR] - p[TL], p[BR] - p[BL]):
            vecs.append(np.array([-right[1], right[0]]))
    elif edges != 'forward':
        raise ValueError("edges must be 'forward' or 'all', not %r" % (edges,))
    m = sum(v / np.hypot(*v) for v in vecs)
    return math.atan2(m[1], m[0])


def check_plane_quad(pts, size, tolerance=0.10):
    """None when the plane corners (4 x 2) form the tag's square: every side size (1 +-
    tolerance), both diagonals size sqrt(2) (1 +- tolerance) (reference 8.4); else the
    reason."""
    p = np.asarray(pts, dtype=float)
    if not np.all(np.isfinite(p)):
        return 'a corner ray misses the tag plane'
    sides = np.hypot(*(np.roll(p, -1, axis=0) - p).T)
    diagonals = np.array([np.hypot(*(p[BR] - p[TL])), np.hypot(*(p[BL] - p[TR]))])
    if np.any(np.abs(sides / size - 1.0) > tolerance):
        return 'sides %s mm, not %.1f mm +-%d %%' % (
            np.array2string(sides * 1e3, precision=1), size * 1e3, round(tolerance * 100))
    if np.any(np.abs(diagonals / (size * math.sqrt(2.0)) - 1.0) > tolerance):
        return 'diagonals %s mm, not %.1f mm +-%d %%' % (
            np.array2string(diagonals * 1e3, precision=1), size * math.sqrt(2) * 1e3,
            round(tolerance * 100))
    return None


@dataclass(frozen=True)
class PlanarPose:
    """x, y [m], theta [rad] in ``world``; the plane corners [m] it came from."""
    x: float
    y: float
    theta: float
    plane_corners: np.ndarray = field(repr=False, compare=False, default=None)


def planar_pose(camera, corners_px, h, heading_offset=0.0, edges='forward'):
    """The PlanarPose of a tag whose image corners (4 x 2 px, TL TR BR BL, pixel centres at
    integers) are given, lying at height h [m]; heading_offset [rad] is added (the robot's
    mounting offset)."""
    pts = camera.image_to_plane(corners_px, h)
    centre = pts.mean(axis=0)
    theta = wrap_angle(heading_from_plane_corners(pts, edges) + heading_offset)
    return PlanarPose(float(centre[0]), float(centre[1]), theta, pts)


def planar_poses(camera, corners_px, h, heading_offsets, edges='forward'):
    """planar_pose for N tags at once (corners N x 4 x 2 px, heading_offsets length N [rad]):
    one homography product and one set of numpy operations for the whole frame (per-tag
    calls cost more in call overhead than in arithmetic)."""
    c = np.asarray(corners_px, dtype=float).reshape(-1, 4, 2)
    n = len(c)
    if n == 0:
        return []
    pts = camera.image_to_plane(c.reshape(-1, 2), h).reshape(n, 4, 2)
    centre = pts.sum(axis=1) / 4.0
    vecs = [pts[:, TL] - pts[:, BL], pts[:, TR] - pts[:, BR]]
    if edges == 'all':
        for right in (pts[:, TR] - pts[:, TL], pts[:, BR] - pts[:, BL]):
            vecs.append(np.stack([-right[:, 1], right[:, 0]], axis=1))
    elif edges != 'forward':
        raise ValueError("edges must be 'forward' or 'all', not %r" % (edges,))
    m = sum(v / np.hypot(v[:, 0], v[:, 1])[:, None] for v in vecs)
    theta = np.arctan2(m[:, 1], m[:, 0]) + np.asarray(heading_offsets, dtype=float)
    return [PlanarPose(float(centre[i, 0]), float(centre[i, 1]), wrap_angle(float(theta[i])),
                       pts[i]) for i in range(n)]


def plane_quads_ok(pts, size, tolerance=0.10):
    """Boolean N-array: check_plane_quad would pass each of the N x 4 x 2 plane quads."""
    p = np.asarray(pts, dtype=float).reshape(-1, 4, 2)
    e = p[:, [1, 2, 3, 0]] - p
    sides = np.hypot(e[..., 0], e[..., 1])
    d1, d2 = p[:, BR] - p[:, TL], p[:, BL] - p[:, TR]
    diag = np.stack([np.hypot(d1[:, 0], d1[:, 1]), np.hypot(d2[:, 0], d2[:, 1])], axis=1)
    with np.errstate(invalid='ignore'):
        return np.all(np.isfinite(p), axis=(1, 2)) \
            & np.all(np.abs(sides / size - 1.0) <= tolerance, axis=1) \
            & np.all(np.abs(diag / (size * math.sqrt(2.0)) - 1.0) <= tolerance, axis=1)


@dataclass(frozen=True)
class RobotTag:
    """A roster entry as localization sees it: the robot's name, its tag id and heading
    offset [rad]."""
    name: str
    tag_id: int
    heading_offset: float = 0.0


class Localizer:
    """Detections (detect.Detection) to planar poses of the roster's robots: unknown ids are
    ignored, a quad that is not the tag's square on its plane is rejected with a reason."""

    def __init__(self, camera, robots, tag_size, tag_height, tolerance=0.10, edges='forward'):
        self.camera = camera
        self.by_id = {}
        for robot in robots:
            if robot.tag_id in self.by_id:
                raise ValueError('tag id %d is given to both %s and %s'
                                 % (robot.tag_id, self.by_id[robot.tag_id].name, robot.name))
            self.by_id[robot.tag_id] = robot
        self.tag_size = float(tag_size)
        self.tag_height = float(tag_height)
        self.tolerance = tolerance
        self.edges = edges

    def locate(self, detections):
        """({robot name: PlanarPose}, [(tag id, reason) for each rejected known tag])."""
        known = [(det, self.by_id[det.tag_id]) for det in detections if det.tag_id in self.by_id]
        if not known:
            return {}, []
        found = planar_poses(self.camera, np.array([d.corners for d, _ in known]),
                             self.tag_height, [r.heading_offset for _, r in known], self.edges)
        ok = plane_quads_ok(np.array([p.plane_corners for p in found]), self.tag_size,
                            self.tolerance)
        poses, rejected = {}, []
        for (det, robot), pose, good in zip(known, found, ok):
            if not good:
                rejected.append((det.tag_id, check_plane_quad(pose.plane_corners,
                                                              self.tag_size, self.tolerance)))
                continue
            poses[robot.name] = pose
        return poses, rejected
