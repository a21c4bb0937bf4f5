"""tag36h11 detection with OpenCV's ArucoDetector, corners in the official tag orientation,
an optional edge-line corner refinement, and quad shape checks (no ROS).

Reference overhead_localization.md section 3: ``cv2.aruco.ArucoDetector`` with
``DICT_APRILTAG_36h11``; ``cornerRefinementMethod`` NONE, SUBPIX, CONTOUR or APRILTAG. Measured
here on opencv-python-headless 4.10.0.84 (NOTES.md; the test prints them), corner errors on the
issue's render (1080p, 29 px tags, blur 0.5 px, noise 2.5): NONE ~1 px rms, SUBPIX ~0.5 px,
CONTOUR ~0.9 px, APRILTAG ~0.15 px after its -0.5 px shift but about 100 times slower.
``refinement='lines'`` (this module's own, the idea of AprilTag's refine_edges) starts from
NONE's corners, finds each black-square edge to sub-pixel accuracy along its normals, fits a
line to each side and intersects neighbouring lines.

Pixel convention: pixel centres at integer coordinates (OpenCV's, as camera.py). OpenCV's NONE,
SUBPIX and CONTOUR corners already use it; its APRILTAG corners come out half a pixel right and
down (the AprilTag library puts (0, 0) at the top-left corner of the top-left pixel: reference
section 3, measured again here: +0.44, +0.45 px), so 0.5 px is subtracted from them.

Corner order of a Detection: the official image's TL, TR, BR, BL (pose.py). OpenCV returns the
corners of its own drawing, which is the official image turned by 180 degrees (tags.py), so its
corner k is official corner (k + 2) mod 4.
"""
import math
from dataclasses import dataclass

import numpy as np

from .tags import opencv_dictionary

REFINEMENTS = ('none', 'subpix', 'contour', 'apriltag', 'lines')
_CV_METHOD = {'none': 'CORNER_REFINE_NONE', 'subpix': 'CORNER_REFINE_SUBPIX',
              'contour': 'CORNER_REFINE_CONTOUR', 'apriltag': 'CORNER_REFINE_APRILTAG',
              'lines': 'CORNER_REFINE_NONE'}
_CORNER_SHIFT = {'apriltag': -0.5}      # [px] to pixel centres at integers
OPENCV_TO_OFFICIAL_ROLL = 2             # official corner i = OpenCV corner (i + 2) mod 4


@dataclass(frozen=True)
class Detection:
    """A tag's id and image corners (4 x 2 [px], official TL TR BR BL, centres at integers)."""
    tag_id: int
    corners: np.ndarray


@dataclass(frozen=True)
class QuadLimits:
    """Image-space checks of a detected quad: area [px^2], longest / shortest side, convex and
    wound as the printed face seen from the front (not mirrored)."""
    min_area: float = 64.0
    max_side_ratio: float = 2.0


def signed_area(corners):
    """Shoelace area [px^2] of the quad (4 x 2), positive for TL TR BR BL clockwise on screen
    (image y down), i.e. the printed face seen from the front."""
    c = np.asarray(corners, dtype=float)
    x, y = c[:, 0], c[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def check_quad(corners, limits=QuadLimits()):
    """None for a plausible tag quad (4 x 2 [px], TL TR BR BL), else the reason."""
    c = np.asarray(corners, dtype=float)
    if c.shape != (4, 2) or not np.all(np.isfinite(c)):
        return 'not four finite corners'
    edges = np.roll(c, -1, axis=0) - c
    cross = edges[:, 0] * np.roll(edges[:, 1], -1) - edges[:, 1] * np.roll(edges[:, 0], -1)
    if not (np.all(cross > 0) or np.all(cross < 0)):
        return 'not convex'
    area = signed_area(c)
    if area < 0:
        return 'mirrored (corners wound the wrong way)'
    if area < limits.min_area:
        return 'area %.0f px^2 below %.0f' % (area, limits.min_area)
    sides = np.hypot(edges[:, 0], edges[:, 1])
    if sides.max() > limits.max_side_ratio * sides.min():
        return 'side ratio %.2f above %.2f' % (sides.max() / sides.min(), limits.max_side_ratio)
    return None


def _cv2():
    import cv2
    return cv2


def _sample(img, pts):
    """Bilinear samples of img (float32) at pts (... x 2 [px], centres at integers)."""
    cv2 = _cv2()
    flat = np.ascontiguousarray(pts.reshape(-1, 2), dtype=np.float32)
    out = cv2.remap(img, flat[:, 0].reshape(1, -1), flat[:, 1].reshape(1, -1),
                    interpolation=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    return out.reshape(pts.shape[:-1])


def refine_lines(img, corners, iterations=2, min_contrast=20.0):
    """Corners (4 x 2 [px], any consistent winding) refined by fitting a line to each side of
    the black square and intersecting neighbours: along each side, at 15..85 % of its length,
    the dark-to-light edge is found on the side's outward normal where the grey level crosses
    the mean of the inner (black border) and outer (white border) levels. The profile reaches
    0.8 of a cell (the black border is one cell wide) either side. Returns None when a side has
    fewer than 4 usable samples. All four sides are sampled in one cv2.remap per iteration."""
    c = np.asarray(corners, dtype=float).copy()
    img = np.asarray(img, dtype=np.float32)
    for _ in range(iterations):
        a, b = c, np.roll(c, -1, axis=0)                 # side i runs from corner i to i + 1
        length = np.hypot(*(b - a).T)
        t = (b - a) / length[:, None]
        n = np.column_stack([t[:, 1], -t[:, 0]])
        n *= np.sign(np.sum(n * ((a + b) / 2 - c.mean(axis=0)), axis=1))[:, None]  # outward
        reach = min(max(0.8 * length.mean() / 8.0, 1.5), 4.0)
        d = np.linspace(-reach, reach, int(math.ceil(2 * reach / 0.25)) + 1)
        f = np.linspace(0.15, 0.85, max(6, int(length.mean() / 1.5)))
        base = a[:, None, :] + f[None, :, None] * (b - a)[:, None, :]         # 4 x k x 2
        pts = base[:, :, None, :] + d[None, None, :, None] * n[:, None, None, :]
        prof = _sample(img, pts)                         # 4 x k x len(d), inside -> outside
        lo, hi = prof[..., :2].mean(axis=-1), prof[..., -2:].mean(axis=-1)
        mid = (lo + hi) / 2
        above = prof >= mid[..., None]
        j = np.argmax(above, axis=-1)
        ok = (hi - lo > min_contrast) & (j > 0) & above.any(axis=-1)
        if np.any(ok.sum(axis=1) < 4):
            return None
        jm = np.maximum(j - 1, 0)
        i0 = np.take_along_axis(prof, jm[..., None], -1)[..., 0]
        i1 = np.take_along_axis(prof, j[..., None], -1)[..., 0]
        frac = (mid - i0) / np.where(i1 > i0, i1 - i0, 1.0)
        offset = d[jm] + frac * (d[1] - d[0])
        q = base + offset[..., None] * n[:, None, :]                          # 4 x k x 2
        lines = []
        for i in range(4):
            qi = q[i][ok[i]]
            m = qi.mean(axis=0)
            _, _, vt = np.linalg.svd(qi - m, full_matrices=False)
            lines.append((m, vt[0]))
        new = np.empty_like(c)
        for i in range(4):
            (p1, d1), (p2, d2) = lines[i - 1], lines[i]      # corner i ends side i-1
            A = np.column_stack([d1, -d2])
            if abs(np.linalg.det(A)) < 1e-9:
                return None
            s = np.linalg.solve(A, p2 - p1)
            new[i] = p1 + s[0] * d1
        if np.max(np.hypot(*(new - c).T)) > 3.0:
            return None                                  # ran away: not a clean square
        c = new
    return c


def _refine_in_patch(gray, corners, margin=8):
    """refine_lines on a float32 copy of the quad's box plus margin [px] only."""
    h, w = gray.shape[:2]
    u0 = max(int(np.floor(corners[:, 0].min())) - margin, 0)
    v0 = max(int(np.floor(corners[:, 1].min())) - margin, 0)
    u1 = min(int(np.ceil(corners[:, 0].max())) + margin + 1, w)
    v1 = min(int(np.ceil(corners[:, 1].max())) + margin + 1, h)
    origin = np.array([u0, v0], float)
    refined = refine_lines(gray[v0:v1, u0:u1].astype(np.float32), corners - origin)
    return None if refined is None else refined + origin


class TagDetector:
    """ArucoDetector for tag36h11 with a selectable corner refinement, shape checks, and
    duplicate removal (an id seen twice in a frame is dropped, as apriltag_ros does)."""

    def __init__(self, refinement='lines', limits=QuadLimits(), remove_duplicates=True,
                 **params):
        if refinement not in REFINEMENTS:
            raise ValueError('refinement must be one of %s, not %r' % (REFINEMENTS, refinement))
        cv2 = _cv2()
        p = cv2.aruco.DetectorParameters()
        p.cornerRefinementMethod = getattr(cv2.aruco, _CV_METHOD[refinement])
        for name, value in params.items():
            if not hasattr(p, name):
                raise ValueError('unknown aruco DetectorParameters field %r' % name)
            setattr(p, name, value)
        self.refinement = refinement
        self.limits = limits
        self.remove_duplicates = remove_duplicates
        self._detector = cv2.aruco.ArucoDetector(opencv_dictionary(), p)
        self.rejected = []        # (id, reason) of the last detect() call

    def detect(self, gray, box=None):
        """Detections in a mono8 image (H x W uint8), or only inside its box (u0, v0, u1, v1)
        [px, half-open] with corners still in full-image pixels (ROI tracking, reference 8.2);
        the last call's rejects in .rejected."""
        origin = np.zeros(2)
        if box is not None:
            u0, v0, u1, v1 = (int(b) for b in box)
            u0, v0 = max(u0, 0), max(v0, 0)
            gray = gray[v0:v1, u0:u1]
            origin = np.array([u0, v0], float)
        corners, ids, _ = self._detector.detectMarkers(gray)
        self.rejected = []
        if ids is None:
            return []
        shift = _CORNER_SHIFT.get(self.refinement, 0.0)
        found = {}
        for quad, tag_id in zip(corners, ids.ravel()):
            c = np.roll(quad.reshape(4, 2).astype(float), -OPENCV_TO_OFFICIAL_ROLL, axis=0)
            c += shift
            if self.refinement == 'lines':
                refined = _refine_in_patch(gray, c)
                if refined is None:
                    self.rejected.append((int(tag_id), 'edge refinement failed'))
                    continue
                c = refined
            c += origin
            reason = check_quad(c, self.limits)
            if reason is not None:
                self.rejected.append((int(tag_id), reason))
                continue
            found.setdefault(int(tag_id), []).append(c)
        out = []
        for tag_id, quads in found.items():
            if len(quads) > 1 and self.remove_duplicates:
                self.rejected.append((tag_id, 'seen %d times' % len(quads)))
                continue
            out.extend(Detection(tag_id, q) for q in quads)
        return out
