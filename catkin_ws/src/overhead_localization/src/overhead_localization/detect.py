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

from .tags import BLACK_CELLS, opencv_dictionary, tag_bitmap

REFINEMENTS = ('none', 'subpix', 'contour', 'apriltag', 'lines')
_CV_METHOD = {'none': 'CORNER_REFINE_NONE', 'subpix': 'CORNER_REFINE_SUBPIX',
              'contour': 'CORNER_REFINE_CONTOUR', 'apriltag': 'CORNER_REFINE_APRILTAG',
              'lines': 'CORNER_REFINE_NONE'}
_CORNER_SHIFT = {'apriltag': -0.5}      # [px] to pixel centres at integers
OPENCV_TO_OFFICIAL_ROLL = 2             # official corner i = OpenCV corner (i + 2) mod 4
_NEXT, _PREV = [1, 2, 3, 0], [3, 0, 1, 2]  # corner / side index i + 1, i - 1 (np.roll is
                                           # several times slower on these tiny arrays)
_OFFICIAL = [(i + OPENCV_TO_OFFICIAL_ROLL) % 4 for i in range(4)]   # OpenCV corner of each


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
    return 0.5 * float(np.dot(x, y[_NEXT]) - np.dot(x[_NEXT], y))


def check_quad(corners, limits=QuadLimits()):
    """None for a plausible tag quad (4 x 2 [px], TL TR BR BL), else the reason."""
    c = np.asarray(corners, dtype=float)
    if c.shape != (4, 2) or not np.all(np.isfinite(c)):
        return 'not four finite corners'
    edges = c[_NEXT] - c
    cross = edges[:, 0] * edges[_NEXT, 1] - edges[:, 1] * edges[_NEXT, 0]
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


class _Patches:
    """The float32 patches (each quad's box plus PATCH_MARGIN px) of a frame stacked in one
    image, so that all quads' profiles come from one cv2.remap: per-quad remaps cost numpy and
    OpenCV call overhead, and a float copy of the whole frame costs more than its patches.
    sample() clamps every point to its own quad's patch (the border replicated)."""

    def __init__(self, gray, quads, margin):
        h, w = gray.shape[:2]
        lo = np.floor(quads.min(axis=1)).astype(int) - margin                  # N x 2
        hi = np.ceil(quads.max(axis=1)).astype(int) + margin + 1
        lo = np.maximum(lo, 0)
        hi = np.minimum(hi, (w, h))
        size = np.maximum(hi - lo, 1)
        rows = np.concatenate([[0], np.cumsum(size[:, 1])])
        self.image = np.zeros((int(rows[-1]), int(size[:, 0].max())), np.float32)
        for i in range(len(quads)):
            (u0, v0), (u1, v1) = lo[i], hi[i]
            self.image[rows[i]:rows[i] + v1 - v0, :u1 - u0] = gray[v0:v1, u0:u1]
        self.shift = (np.column_stack([np.zeros(len(quads)), rows[:-1]]) - lo).astype(float)
        self.top = (np.column_stack([np.zeros(len(quads)), rows[:-1]])).astype(float)
        self.bottom = self.top + size - 1

    def sample(self, pts):
        """Bilinear samples at pts (N x ... x 2 [px] in full-image pixels, centres at
        integers): quad i's points are read from its own patch."""
        extra = (1,) * (pts.ndim - 2)
        shape = (len(pts),) + extra + (2,)
        # np.minimum/maximum: np.clip with broadcast bounds is several times slower here
        p = np.minimum(np.maximum(pts + self.shift.reshape(shape), self.top.reshape(shape)),
                       self.bottom.reshape(shape)).astype(np.float32)
        flat = p.reshape(-1, 2)
        # cv2.remap takes maps of fewer than 2^15 columns and rows: the points as rows of
        # REMAP_COLUMNS (a frame with many tags has more points than one row may hold)
        n = len(flat)
        rows = -(-n // REMAP_COLUMNS)
        grid = np.zeros((rows * REMAP_COLUMNS, 2), np.float32)
        grid[:n] = flat
        grid = grid.reshape(rows, REMAP_COLUMNS, 2)
        cv2 = _cv2()
        out = cv2.remap(self.image, grid[..., 0], grid[..., 1], interpolation=cv2.INTER_LINEAR,
                        borderMode=cv2.BORDER_REPLICATE)
        return out.reshape(-1)[:n].reshape(pts.shape[:-1]).astype(float)


REMAP_COLUMNS = 4096  # points per row of a remap map (cv2.remap: < 32767 per side)
PATCH_MARGIN = 8     # [px] around a quad's box: the profiles' reach plus the corners' moves
_SPACES = {}


def _space(lo, hi, n):
    """np.linspace(lo, hi, n), cached (linspace costs more than the refinement's arithmetic)."""
    key = (lo, hi, n)
    out = _SPACES.get(key)
    if out is None:
        out = _SPACES[key] = np.linspace(lo, hi, n)
    return out


def refine_lines_many(gray, quads, iterations=2, min_contrast=20.0):
    """Corners of many quads (N x 4 x 2 [px], each in a consistent winding) refined at once
    by fitting a line to each side of the black square and intersecting neighbours; a list of
    N arrays (4 x 2), None where a quad failed.

    Along each side, at 15..85 % of its length, the dark-to-light edge is found on the side's
    outward normal where the grey level crosses the mean of the inner (black border) and outer
    (white border) levels; the profile reaches 0.8 of a cell (the black border is one cell
    wide) either side, in steps of at most 0.25 px. A quad fails when a side has fewer than 4
    usable samples, two neighbouring lines are parallel, or a corner moves by more than 3 px
    in one iteration (not a clean square). Every quad of a frame goes through one set of numpy
    operations: per-quad calls cost about 1.5 ms each in call overhead alone (NOTES.md)."""
    c = np.array(quads, dtype=float).reshape(-1, 4, 2)
    n_quads = len(c)
    alive = np.ones(n_quads, bool)
    if n_quads == 0:
        return []
    patches = _Patches(gray, c, PATCH_MARGIN)
    for _ in range(iterations):
        a, b = c, c[:, _NEXT]                            # side i runs from corner i to i + 1
        length = np.hypot(*np.moveaxis(b - a, -1, 0))                           # N x 4
        t = (b - a) / np.where(length > 0, length, 1.0)[..., None]
        n = np.stack([t[..., 1], -t[..., 0]], axis=-1)
        outward = np.sum(n * ((a + b) / 2 - c.sum(axis=1, keepdims=True) / 4), axis=-1)
        n *= np.where(outward < 0, -1.0, 1.0)[..., None]
        mean_len = length.sum(axis=1) / 4                                         # N
        reach = np.clip(0.8 * mean_len / 8.0, 1.5, 4.0)
        nd = int(math.ceil(2 * reach.max() / 0.25)) + 1
        d = _space(-1.0, 1.0, nd)[None, :] * reach[:, None]                     # N x nd
        k = max(6, int(mean_len.max() / 1.5))
        f = _space(0.15, 0.85, k)
        base = a[:, :, None, :] + f[None, None, :, None] * (b - a)[:, :, None, :]  # N4k2
        pts = base[:, :, :, None, :] + d[:, None, None, :, None] * n[:, :, None, None, :]
        prof = patches.sample(pts)                     # N x 4 x k x nd, inside -> outside
        lo, hi = (prof[..., 0] + prof[..., 1]) / 2, (prof[..., -1] + prof[..., -2]) / 2
        mid = (lo + hi) / 2
        above = prof >= mid[..., None]
        j = np.argmax(above, axis=-1)
        ok = (hi - lo > min_contrast) & (j > 0) & above.any(axis=-1)             # N x 4 x k
        alive &= np.all(ok.sum(axis=2) >= 4, axis=1)
        jm = np.maximum(j - 1, 0)
        flat = prof.reshape(-1, prof.shape[-1])
        rows = np.arange(len(flat))
        i0 = flat[rows, jm.ravel()].reshape(jm.shape)
        i1 = flat[rows, j.ravel()].reshape(j.shape)
        frac = (mid - i0) / np.where(i1 > i0, i1 - i0, 1.0)
        step = d[:, 1] - d[:, 0]
        offset = d[:, 0][:, None, None] + (jm + frac) * step[:, None, None]      # N x 4 x k
        q = base + offset[..., None] * n[:, :, None, :]                          # N4k2
        # Total-least-squares line per side: the centroid of the usable samples and the
        # principal axis of their 2 x 2 scatter, 0.5 atan2(2 sxy, sxx - syy).
        w = ok.astype(float)
        cnt = np.maximum(w.sum(axis=2), 1.0)
        m = (w[..., None] * q).sum(axis=2) / cnt[..., None]                       # N x 4 x 2
        dq = (q - m[:, :, None, :]) * np.sqrt(w)[..., None]
        sxx = np.sum(dq[..., 0] ** 2, axis=2)
        syy = np.sum(dq[..., 1] ** 2, axis=2)
        sxy = np.sum(dq[..., 0] * dq[..., 1], axis=2)
        phi = 0.5 * np.arctan2(2.0 * sxy, sxx - syy)
        u = np.stack([np.cos(phi), np.sin(phi)], axis=-1)                         # N x 4 x 2
        # Corner i ends side i - 1 and starts side i: p1 + s d1 = p2 + r d2 (Cramer's rule).
        p1, d1, p2, d2 = m[:, _PREV], u[:, _PREV], m, u
        det = d1[..., 1] * d2[..., 0] - d1[..., 0] * d2[..., 1]
        alive &= np.all(np.abs(det) >= 1e-9, axis=1)
        e = p2 - p1
        s = (e[..., 1] * d2[..., 0] - e[..., 0] * d2[..., 1]) / np.where(
            np.abs(det) >= 1e-9, det, 1.0)
        new = p1 + s[..., None] * d1
        moved = np.max(np.hypot(*np.moveaxis(new - c, -1, 0)), axis=1)
        alive &= moved <= 3.0                            # ran away: not a clean square
        c = np.where(alive[:, None, None], new, c)
    return [c[i] if alive[i] else None for i in range(n_quads)]


def refine_lines(img, corners, iterations=2, min_contrast=20.0):
    """One quad's corners (4 x 2 [px]) refined as refine_lines_many does; None on failure."""
    return refine_lines_many(np.asarray(img), [corners], iterations, min_contrast)[0]


_CELL_CENTRES = np.array([(c + 1.5, r + 1.5) for r in range(BLACK_CELLS)
                          for c in range(BLACK_CELLS)])       # official image cells, 10 x 10
_SQUARE = np.array([(1.0, 1.0), (9.0, 1.0), (9.0, 9.0), (1.0, 9.0)])   # black square TL TR BR BL
_PATTERNS = {}


def tag_errors(gray, corners, tag_id, min_contrast=30.0):
    """How many of the 64 cells of the black square (its black border ring and the 6 x 6 data
    bits) at corners (4 x 2 px, official TL TR BR BL) disagree with tag_id's official image,
    read at each cell's centre against the midpoint of the expected black and white means;
    None when those means differ by less than min_contrast grey levels (no tag there).
    tag36h11 codes differ in at least 11 bits under every rotation (the family's minimum
    Hamming distance), so a count of 2 or less identifies the id and the corner order."""
    pattern = _PATTERNS.get(tag_id)
    if pattern is None:
        pattern = _PATTERNS[tag_id] = tag_bitmap(tag_id)[1:-1, 1:-1].ravel() > 127
    cv2 = _cv2()
    H = cv2.getPerspectiveTransform(_SQUARE.astype(np.float32),
                                    np.asarray(corners, dtype=np.float32))
    q = np.column_stack([_CELL_CENTRES, np.ones(len(_CELL_CENTRES))]) @ H.T
    uv = q[:, :2] / q[:, 2:3]
    h, w = gray.shape[:2]
    if not (np.all(np.isfinite(uv)) and uv.min() >= 0 and uv[:, 0].max() <= w - 1
            and uv[:, 1].max() <= h - 1):
        return None
    x0, y0 = np.minimum(uv[:, 0].astype(int), w - 2), np.minimum(uv[:, 1].astype(int), h - 2)
    fx, fy = uv[:, 0] - x0, uv[:, 1] - y0
    g = gray.astype(np.float32) if gray.dtype != np.uint8 else gray
    v = (g[y0, x0] * (1 - fx) * (1 - fy) + g[y0, x0 + 1] * fx * (1 - fy)
         + g[y0 + 1, x0] * (1 - fx) * fy + g[y0 + 1, x0 + 1] * fx * fy)
    white, black = v[pattern].mean(), v[~pattern].mean()
    if white - black < min_contrast:
        return None
    return int(np.count_nonzero((v > (white + black) / 2) != pattern))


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
        self._params = p
        self._detector = cv2.aruco.ArucoDetector(opencv_dictionary(), p)
        self._by_rate = {}        # minMarkerPerimeterRate -> ArucoDetector, for crops
        self.rejected = []        # (id, reason) of the last detect() call

    def _detector_for(self, min_side, crop_size):
        """An ArucoDetector whose smallest accepted perimeter is 4 min_side [px] in a crop of
        crop_size [px] (its longer side). ArucoDetector states the limit relative to the
        image (minMarkerPerimeterRate, default 0.03): in an 80 px crop that is 2.4 px, and
        the noise's tiny contours become candidates; with the tags' known size they are
        dropped early, which halves the cost of a crop (measured: 0.46 -> 0.23 ms at 1080p).
        Rates are rounded down to 0.05 so that few detectors are made."""
        rate = math.floor(4.0 * min_side / max(crop_size, 1) / 0.05) * 0.05   # never above
        if rate <= self._params.minMarkerPerimeterRate:
            return self._detector
        det = self._by_rate.get(rate)
        if det is None:
            cv2 = _cv2()
            p = cv2.aruco.DetectorParameters()
            for name in dir(self._params):
                if not name.startswith('_'):
                    try:
                        setattr(p, name, getattr(self._params, name))
                    except (AttributeError, TypeError):
                        pass      # methods and read-only fields
            p.minMarkerPerimeterRate = rate
            det = self._by_rate[rate] = cv2.aruco.ArucoDetector(opencv_dictionary(), p)
        return det

    def candidates(self, gray, box=None, min_side=None):
        """Decoded tags before the edge-line refinement and the shape checks: Detections in
        full-image pixels (official corner order, half-pixel shift applied), from the whole
        mono8 image or only inside box (u0, v0, u1, v1) [px, half-open] (ROI tracking,
        reference 8.2). The tracker gathers these from all its windows first, so that a tag
        seen by two windows is refined once. min_side [px]: tags whose black square's sides
        are shorter than this in the image need not be found (saves time in small crops)."""
        origin = np.zeros(2)
        if box is not None:
            u0, v0, u1, v1 = (int(b) for b in box)
            u0, v0 = max(u0, 0), max(v0, 0)
            # a contiguous copy: detectMarkers on a strided view costs more than the copy
            gray = np.ascontiguousarray(gray[v0:v1, u0:u1])
            origin = np.array([u0, v0], float)
            if gray.size == 0:
                return []
        det = self._detector if min_side is None else self._detector_for(min_side,
                                                                          max(gray.shape))
        corners, ids, _ = det.detectMarkers(gray)
        if ids is None:
            return []
        shift = _CORNER_SHIFT.get(self.refinement, 0.0) + origin
        return [Detection(int(tag_id), quad.reshape(4, 2)[_OFFICIAL].astype(float) + shift)
                for quad, tag_id in zip(corners, ids.ravel())]

    def finish(self, gray, candidates):
        """(Detections, rejected): the candidates refined ('lines', all in one batch) and
        shape-checked in the full mono8 image; rejected lists (tag id, reason)."""
        rejected, quads = [], [c.corners for c in candidates]
        if self.refinement == 'lines':
            quads = refine_lines_many(gray, quads)
        out = []
        for cand, quad in zip(candidates, quads):
            if quad is None:
                rejected.append((cand.tag_id, 'edge refinement failed'))
                continue
            reason = check_quad(quad, self.limits)
            if reason is not None:
                rejected.append((cand.tag_id, reason))
                continue
            out.append(Detection(cand.tag_id, quad))
        return out, rejected

    def detect(self, gray, box=None):
        """Detections in a mono8 image (H x W uint8), or only inside its box (u0, v0, u1, v1)
        [px, half-open] with corners still in full-image pixels (ROI tracking, reference 8.2);
        the last call's rejects in .rejected."""
        found, self.rejected = self.finish(gray, self.candidates(gray, box))
        if not self.remove_duplicates:
            return found
        counts = {}
        for det in found:
            counts[det.tag_id] = counts.get(det.tag_id, 0) + 1
        for tag_id, n in counts.items():
            if n > 1:
                self.rejected.append((tag_id, 'seen %d times' % n))
        return [det for det in found if counts[det.tag_id] == 1]
