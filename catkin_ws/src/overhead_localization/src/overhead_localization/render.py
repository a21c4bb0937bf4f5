"""A synthetic overhead image: a grey floor seen by a PinholeCamera, each robot a dark disc
with its tag36h11 tag on top (no ROS).

The setup of the reference's experiment (overhead_localization.md section 7): each tag is
supersampled (default 4x) inside its own bounding box only, then area-averaged to the image,
the whole image blurred with a Gaussian of sigma [px] and given Gaussian noise of sigma
[grey levels] from a seeded generator.

A tag is the official image (tags.tag_bitmap, white border included; the image's "up" along the
robot's forward) warped by cv2.warpPerspective through the homography bitmap pixel -> tag plane
-> image (camera.plane_homography). Bitmap and image both put pixel centres at integers
(OpenCV's warp convention), so the rendered black square's corners are where
camera.project(pose.tag_corners(...)) puts them.
"""
import math
from dataclasses import dataclass

import numpy as np

from .pose import tag_corners
from .tags import BLACK_CELLS, TAG36H11_CELLS, tag_bitmap

SUPERSAMPLE = 4      # sub-pixels per pixel along each axis inside a tag's box
CELL_PX = 16         # bitmap pixels per tag cell (a 36 px tag at 4x is 14 px per cell)
PAD_PX = 3           # [px] box margin around a tag, for the blur and the disc's edge


@dataclass(frozen=True)
class RobotView:
    """What the renderer draws for one robot: tag id, planar pose [m, m, rad], tag height [m]."""
    tag_id: int
    x: float
    y: float
    theta: float
    height: float


@dataclass(frozen=True)
class Scene:
    """Grey levels, tag size (black square edge) [m], robot disc radius [m] (0: none)."""
    tag_size: float = 0.04
    floor: float = 128.0
    disc: float = 40.0
    disc_radius: float = 0.035
    black: float = 0.0
    white: float = 255.0


def _cv2():
    import cv2
    return cv2


_BITMAPS = {}


def _bitmap(tag_id, scene):
    key = (tag_id, scene.black, scene.white)
    bm = _BITMAPS.get(key)
    if bm is None:
        raw = tag_bitmap(tag_id, CELL_PX).astype(np.float32) / 255.0
        bm = scene.black + raw * (scene.white - scene.black)
        _BITMAPS[key] = bm
    return bm


def _bitmap_to_tag(size):
    """Affine map bitmap pixel (col, row, 1) -> tag frame (forward, left, 1) [m]: row 0 is the
    front, column 0 the left side (the printed face, seen from above)."""
    n = TAG36H11_CELLS * CELL_PX
    full = size * TAG36H11_CELLS / BLACK_CELLS       # white border included
    k = full / n
    return np.array([[0.0, -k, full / 2 - 0.5 * k], [-k, 0.0, full / 2 - 0.5 * k],
                     [0.0, 0.0, 1.0]])


def _tag_to_plane(x, y, theta):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def _draw(img, camera, r, scene, S):
    """Draw robot ``r`` (RobotView: its disc, then its tag) into the float32 image ``img`` in
    place, supersampled S x S inside its box; returns the box (u0, v0, u1, v1) or None when it
    is not in view."""
    cv2 = _cv2()
    H, W = img.shape
    full = scene.tag_size * TAG36H11_CELLS / BLACK_CELLS
    outline = tag_corners(r.x, r.y, r.theta, max(full, 2 * scene.disc_radius), r.height)
    uv = camera.project(outline)
    if not np.all(np.isfinite(uv)):
        return None
    u0 = max(int(math.floor(uv[:, 0].min())) - PAD_PX, 0)
    v0 = max(int(math.floor(uv[:, 1].min())) - PAD_PX, 0)
    u1 = min(int(math.ceil(uv[:, 0].max())) + PAD_PX + 1, W)
    v1 = min(int(math.ceil(uv[:, 1].max())) + PAD_PX + 1, H)
    if u1 <= u0 or v1 <= v0:
        return None
    roi = img[v0:v1, u0:u1]
    ss = cv2.resize(roi, None, fx=S, fy=S, interpolation=cv2.INTER_NEAREST)
    # Full-resolution pixel u = u0 + (p + 0.5) / S - 0.5 for sub-pixel p; Ainv: its inverse.
    Ainv = np.array([[S, 0.0, 0.5 * (S - 1) - S * u0], [0.0, S, 0.5 * (S - 1) - S * v0],
                     [0.0, 0.0, 1.0]])
    Hh = camera.plane_homography(r.height)
    if scene.disc_radius > 0:
        a = np.linspace(0.0, 2 * math.pi, 96, endpoint=False)
        ring = np.column_stack([r.x + scene.disc_radius * np.cos(a),
                                r.y + scene.disc_radius * np.sin(a), np.ones_like(a)])
        q = ring @ (Ainv @ Hh).T
        pts = np.round(q[:, :2] / q[:, 2:3] * 16).astype(np.int32)
        cv2.fillPoly(ss, [pts], float(scene.disc), lineType=cv2.LINE_8, shift=4)
    M = Ainv @ Hh @ _tag_to_plane(r.x, r.y, r.theta) @ _bitmap_to_tag(scene.tag_size)
    cv2.warpPerspective(_bitmap(r.tag_id, scene), M, (ss.shape[1], ss.shape[0]), dst=ss,
                        flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_TRANSPARENT)
    img[v0:v1, u0:u1] = cv2.resize(ss, (u1 - u0, v1 - v0), interpolation=cv2.INTER_AREA)
    return u0, v0, u1, v1


def render_clean(camera, robots, scene=Scene(), supersample=SUPERSAMPLE):
    """The noise-free, unblurred image (float32, H x W) of ``robots`` (RobotView list)."""
    img = np.full((camera.height, camera.width), scene.floor, np.float32)
    for r in robots:
        _draw(img, camera, r, scene, int(supersample))
    return img


def blur(img, sigma):
    """Gaussian blur of sigma [px] (none for sigma <= 0)."""
    if sigma <= 0:
        return img
    return _cv2().GaussianBlur(img, (0, 0), sigmaX=sigma, sigmaY=sigma,
                               borderType=_cv2().BORDER_REPLICATE)


def add_noise(img, sigma, rng):
    """uint8 image of img plus Gaussian noise of sigma [grey levels] from rng, rounded and
    clipped to 0..255."""
    out = img
    if sigma > 0:
        out = img + rng.standard_normal(img.shape, dtype=np.float32) * np.float32(sigma)
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def render(camera, robots, scene=Scene(), blur_sigma=0.0, noise_sigma=0.0, seed=None,
           supersample=SUPERSAMPLE):
    """The mono8 image (H x W uint8) of ``robots`` (RobotView list), blurred and noisy."""
    clean = blur(render_clean(camera, robots, scene, supersample), blur_sigma)
    return add_noise(clean, noise_sigma, np.random.default_rng(seed))


class FrameRenderer:
    """The images of one camera at a frame rate (the simulator's overhead camera): what
    ``render`` draws, made cheap enough for a sequence. The static floor (with its reference
    tags, ``floor_tags``: (RobotView, tag size [m]) pairs, drawn without a disc) is rendered and
    blurred once. Noise of sigma [grey levels] is cut at a random offset from one seeded field
    of Gaussian noise larger than the image (a fresh draw per frame would cost more than the
    rest), and the uniform floor with that noise is rounded once: a frame copies its window and
    recomputes in floating point only the boxes of the floor tags and the robots (drawn, blurred
    in their box: the blur of a uniform floor is the floor, so this equals a whole-image blur;
    grey levels scaled about the floor's by ``exposure``; noise; rounding)."""

    NOISE_MARGIN = 64   # [px] the noise field's extra rows and columns: the offsets' range

    def __init__(self, camera, scene=Scene(), blur_sigma=0.0, noise_sigma=0.0, exposure=1.0,
                 seed=0, floor_tags=(), supersample=SUPERSAMPLE):
        self.camera, self.scene, self.S = camera, scene, int(supersample)
        self.blur_sigma, self.exposure = blur_sigma, np.float32(exposure)
        self.rng = np.random.default_rng(seed)
        H, W, m = camera.height, camera.width, self.NOISE_MARGIN
        self.pad = int(math.ceil(3 * blur_sigma)) + 1 if blur_sigma > 0 else 0
        floor = np.full((H, W), scene.floor, np.float32)
        self.static_boxes = []
        for view, size in floor_tags:
            box = _draw(floor, camera, view, Scene(size, scene.floor, scene.disc, 0.0,
                                                   scene.black, scene.white), self.S)
            if box is not None:
                self.static_boxes.append(self._padded(box))
        self.floor = blur(floor, blur_sigma)     # clean, blurred: what each box starts from
        self.work = self.floor.copy()            # robots drawn here, their boxes then restored
        self.noise = (self.rng.standard_normal((H + m, W + m), dtype=np.float32)
                      * np.float32(noise_sigma)) if noise_sigma > 0 else np.zeros((H + m, W + m),
                                                                                   np.float32)
        self.noisy_floor = np.clip(np.rint(self.noise + np.float32(scene.floor)), 0, 255) \
            .astype(np.uint8)

    def _padded(self, box):
        u0, v0, u1, v1 = box
        return (max(u0 - self.pad, 0), max(v0 - self.pad, 0),
                min(u1 + self.pad, self.camera.width), min(v1 + self.pad, self.camera.height))

    def frame(self, robots):
        """The mono8 image (H x W uint8) of ``robots`` (RobotView list) on the floor."""
        H, W = self.work.shape
        du, dv = (int(x) for x in self.rng.integers(0, self.NOISE_MARGIN + 1, size=2))
        img = self.noisy_floor[dv:dv + H, du:du + W].copy()
        boxes = list(self.static_boxes)
        for r in robots:
            box = _draw(self.work, self.camera, r, self.scene, self.S)
            if box is not None:
                boxes.append(self._padded(box))
        for u0, v0, u1, v1 in boxes:
            patch = blur(np.ascontiguousarray(self.work[v0:v1, u0:u1]), self.blur_sigma)
            if self.exposure != 1.0:
                patch = (patch - self.scene.floor) * self.exposure + self.scene.floor
            patch = patch + self.noise[dv + v0:dv + v1, du + u0:du + u1]
            img[v0:v1, u0:u1] = np.clip(np.rint(patch), 0, 255).astype(np.uint8)
        for u0, v0, u1, v1 in boxes[len(self.static_boxes):]:
            self.work[v0:v1, u0:u1] = self.floor[v0:v1, u0:u1]
        return img
