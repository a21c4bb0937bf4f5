"""overhead_localization.detect and pose on small cases: corner order in the official
orientation, the pixel convention, quad and plane-square checks, unknown ids, heading offsets."""
import math

import numpy as np
import pytest

import cv2  # noqa: E402 (opencv-python-headless, pinned in requirements.txt)

from overhead_localization.camera import Intrinsics, PinholeCamera  # noqa: E402
from overhead_localization.detect import (QuadLimits, TagDetector, check_quad,  # noqa: E402
                                          signed_area)
from overhead_localization.pose import (Localizer, RobotTag, check_plane_quad,  # noqa: E402
                                        heading_from_plane_corners, tag_corners, wrap_angle)
from overhead_localization.render import RobotView, render  # noqa: E402

CAM = PinholeCamera.overhead(Intrinsics.centred(1280, 720, 933.0), 2.0)
SQUARE = np.array([[0, 0], [30, 0], [30, 30], [0, 30]], float)   # TL TR BR BL on screen


def test_corner_order_is_the_official_images():
    """A robot heading +y (image up) shows its tag as printed: TL is the image's top-left."""
    img = render(CAM, [RobotView(7, 0.0, 0.0, math.pi / 2, 0.05)], blur_sigma=0.5)
    dets = TagDetector('none').detect(img)
    assert [d.tag_id for d in dets] == [7]
    c = dets[0].corners
    assert np.argmin(c.sum(axis=1)) == 0          # TL: smallest u + v
    assert c[1, 0] > c[0, 0] and c[3, 1] > c[0, 1]  # TR right of TL, BL below TL
    assert signed_area(c) > 0


@pytest.mark.parametrize('refinement', ['none', 'subpix', 'contour', 'lines'])
def test_corners_use_pixel_centres_at_integers(refinement):
    """Mean corner bias against the rendered truth well below the half pixel that tells the
    conventions apart (SUBPIX's corners scatter by 0.5 px, so 0.25 px for 16 corners)."""
    robots = [RobotView(1, 0.3 + 0.00051, -0.2 + 0.00034, 0.4, 0.05),
              RobotView(100, -0.5, 0.25, -2.0, 0.05), RobotView(7, 0.5, 0.2, 1.2, 0.05),
              RobotView(586, -0.2, -0.3, 2.9, 0.05)]
    img = render(CAM, robots, blur_sigma=0.5, noise_sigma=1.0, seed=3)
    dets = {d.tag_id: d for d in TagDetector(refinement).detect(img)}
    err = np.concatenate([dets[r.tag_id].corners
                          - CAM.project(tag_corners(r.x, r.y, r.theta, 0.04, r.height))
                          for r in robots])
    print('%s corner bias %s px, rms %.3f px' % (refinement, err.mean(axis=0).round(3),
                                                 np.sqrt((err ** 2).sum(axis=1).mean())))
    assert np.all(np.abs(err.mean(axis=0)) < (0.05 if refinement == 'lines' else 0.25))


def test_apriltag_refinement_shifted_to_the_same_convention():
    """OpenCV's APRILTAG corners come half a pixel right and down; the detector undoes that.
    Slow (about 100 times NONE), so one small image."""
    small = PinholeCamera.overhead(Intrinsics.centred(320, 240, 933.0), 2.0)
    r = RobotView(0, 0.01, 0.005, 0.3, 0.05)
    img = render(small, [r], blur_sigma=0.5)
    det, = TagDetector('apriltag').detect(img)
    err = det.corners - small.project(tag_corners(r.x, r.y, r.theta, 0.04, r.height))
    print('apriltag corner bias %s px' % err.mean(axis=0).round(3))
    assert np.all(np.abs(err.mean(axis=0)) < 0.1)


def test_quad_checks_reject_bad_quads():
    assert check_quad(SQUARE) is None
    assert 'convex' in check_quad(SQUARE[[0, 2, 1, 3]])                   # bow tie
    assert 'convex' in check_quad(np.array([[0, 0], [30, 0], [10, 10], [0, 30]], float))
    assert 'mirrored' in check_quad(SQUARE[::-1])
    assert 'area' in check_quad(SQUARE / 10)
    assert 'ratio' in check_quad(np.array([[0, 0], [70, 0], [70, 30], [0, 30]], float))
    assert check_quad(SQUARE, QuadLimits(min_area=1000)) is not None
    assert check_quad(np.full((4, 2), np.nan)) is not None


def test_plane_square_check():
    s = 0.04
    sq = np.array([[s, s], [s, 0], [0, 0], [0, s]]) - s / 2
    assert check_plane_quad(sq, s) is None
    assert 'sides' in check_plane_quad(sq * 1.2, s)
    skew = sq + np.array([[0.006, 0], [0.006, 0], [0, 0], [0, 0]])       # a rhombus
    assert check_plane_quad(skew, s, tolerance=0.10) is not None
    assert check_plane_quad(np.full((4, 2), np.nan), s) is not None


def test_heading_from_edges_and_offset():
    for theta in np.linspace(-3.1, 3.1, 13):
        pts = tag_corners(0.2, -0.1, theta, 0.04, 0.0)[:, :2]
        for edges in ('forward', 'all'):
            assert wrap_angle(heading_from_plane_corners(pts, edges) - theta) \
                == pytest.approx(0.0, abs=1e-12)


def test_unknown_ids_ignored_and_offset_applied():
    robots = [RobotView(0, -0.4, 0.2, 0.5, 0.05), RobotView(7, 0.3, -0.1, 3.0, 0.05),
              RobotView(42, 0.4, 0.25, 1.0, 0.05), RobotView(300, -0.3, -0.25, -1.0, 0.05)]
    img = render(CAM, robots, blur_sigma=0.5, noise_sigma=2.5, seed=5)
    dets = TagDetector().detect(img)
    assert sorted(d.tag_id for d in dets) == [0, 7, 42, 300]
    loc = Localizer(CAM, [RobotTag('robot0', 0), RobotTag('robot1', 7, math.radians(90))],
                    0.04, 0.05)
    poses, rejected = loc.locate(dets)
    assert sorted(poses) == ['robot0', 'robot1'] and rejected == []
    assert poses['robot0'].theta == pytest.approx(0.5, abs=math.radians(0.5))
    assert wrap_angle(poses['robot1'].theta - (3.0 + math.pi / 2)) \
        == pytest.approx(0.0, abs=math.radians(0.5))
    # A wrong tag height or size in the roster makes the square the wrong size: rejected.
    poses, rejected = Localizer(CAM, [RobotTag('robot0', 0)], 0.05, 0.05).locate(dets)
    assert poses == {} and rejected and 'sides' in rejected[0][1]
    with pytest.raises(ValueError):
        Localizer(CAM, [RobotTag('a', 1), RobotTag('b', 1)], 0.04, 0.05)


def test_duplicate_ids_dropped():
    robots = [RobotView(3, -0.3, 0.0, 0.0, 0.05), RobotView(3, 0.3, 0.0, 1.0, 0.05)]
    img = render(CAM, robots, blur_sigma=0.5)
    det = TagDetector()
    assert det.detect(img) == [] and det.rejected == [(3, 'seen 2 times')]
    assert len(TagDetector(remove_duplicates=False).detect(img)) == 2


def test_bad_parameters_rejected():
    with pytest.raises(ValueError):
        TagDetector('fancy')
    with pytest.raises(ValueError):
        TagDetector(noSuchField=1)
