"""tag36h11 detection with the AprilTag C library through its pupil-apriltags binding (optional;
no ROS), with the same interface and conventions as detect.TagDetector.

Reference overhead_localization.md sections 2, 6 and 8.2: ``pupil_apriltags.Detector(families,
nthreads, quad_decimate, quad_sigma, refine_edges, decode_sharpening)``, ``detect(gray)`` gives
detections with tag_id, hamming, decision_margin and corners. The library's corners are the
official image's bottom-left, bottom-right, top-right, top-left (its own rendering is the
official images), so they are reversed to TL TR BR BL; and the library puts (0, 0) at the
top-left corner of the top-left pixel, so 0.5 px is subtracted (pixel centres at integers,
camera.py). Measured here on pupil-apriltags 1.0.4.post11 on the issue's render: +0.50, +0.51 px
before the shift, 0.05 px rms after it.

pupil-apriltags 1.0.4.post11 installs against Debian's numpy 1.24 (NOTES.md). Import errors are
raised only when an AprilTagLibDetector is made.
"""
import numpy as np

from .detect import Detection, QuadLimits, check_quad

PIXEL_SHIFT = -0.5             # [px] library corners to pixel centres at integers
LIB_TO_OFFICIAL = [3, 2, 1, 0]  # library BL BR TR TL -> official TL TR BR BL


def available():
    """True when pupil_apriltags imports."""
    try:
        import pupil_apriltags  # noqa: F401
    except ImportError:
        return False
    return True


class AprilTagLibDetector:
    """The AprilTag library's tag36h11 detector; detect(gray, box=None) -> [Detection] as
    detect.TagDetector (shape checks, ids seen twice dropped, .rejected)."""

    def __init__(self, nthreads=1, quad_decimate=2.0, quad_sigma=0.0, refine_edges=True,
                 decode_sharpening=0.25, max_hamming=1, limits=QuadLimits(),
                 remove_duplicates=True):
        try:
            import pupil_apriltags
        except ImportError as e:
            raise ImportError('the AprilTag library backend needs pupil-apriltags '
                              '(pip install pupil-apriltags==1.0.4.post11): %s' % e)
        self._detector = pupil_apriltags.Detector(
            families='tag36h11', nthreads=int(nthreads), quad_decimate=float(quad_decimate),
            quad_sigma=float(quad_sigma), refine_edges=int(bool(refine_edges)),
            decode_sharpening=float(decode_sharpening))
        self.max_hamming = int(max_hamming)
        self.limits = limits
        self.remove_duplicates = remove_duplicates
        self.refinement = 'apriltag-lib'
        self.rejected = []

    def detect(self, gray, box=None):
        origin = np.zeros(2)
        if box is not None:
            u0, v0, u1, v1 = (int(b) for b in box)
            u0, v0 = max(u0, 0), max(v0, 0)
            gray = gray[v0:v1, u0:u1]
            origin = np.array([u0, v0], float)
        self.rejected = []
        found = {}
        for d in self._detector.detect(np.ascontiguousarray(gray, dtype=np.uint8)):
            if d.hamming > self.max_hamming:
                self.rejected.append((int(d.tag_id), 'hamming %d' % d.hamming))
                continue
            c = np.asarray(d.corners, dtype=float)[LIB_TO_OFFICIAL] + PIXEL_SHIFT + origin
            reason = check_quad(c, self.limits)
            if reason is not None:
                self.rejected.append((int(d.tag_id), reason))
                continue
            found.setdefault(int(d.tag_id), []).append(c)
        out = []
        for tag_id, quads in found.items():
            if len(quads) > 1 and self.remove_duplicates:
                self.rejected.append((tag_id, 'seen %d times' % len(quads)))
                continue
            out.extend(Detection(tag_id, q) for q in quads)
        return out
