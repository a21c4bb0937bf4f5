"""overhead_localization.baseline (benchmark comparison only): apriltag_ros's pose (one
SOLVEPNP_ITERATIVE solution, tag frame x right / y up / z out, yaw from 'sxyz' Euler angles),
and apriltag_lib's corner convention (official order, -0.5 px) when pupil-apriltags imports."""
import math

import numpy as np
import pytest

import cv2  # noqa: E402 (opencv-python-headless, pinned in requirements.txt)

from overhead_localization import apriltag_lib  # noqa: E402
from overhead_localization.baseline import baseline_pose, euler_sxyz  # noqa: E402
from overhead_localization.camera import Intrinsics, PinholeCamera, rot_x, rot_y, rot_z  # noqa
from overhead_localization.pose import tag_corners, wrap_angle  # noqa: E402
from overhead_localization.render import RobotView, render  # noqa: E402

K1080 = Intrinsics.centred(1920, 1080, 1400.0)


def test_euler_sxyz():
    R = rot_z(0.7) @ rot_y(-0.2) @ rot_x(0.1)
    assert euler_sxyz(R) == pytest.approx((0.1, -0.2, 0.7))


@pytest.mark.parametrize('tilt', [(0, 0), (2, -1)])
def test_baseline_is_exact_on_exact_corners(tilt):
    """The conventions (object points, corner order, heading = yaw + 90 deg): exact corners
    give the exact pose, tag flat (roll, pitch 0) at its height."""
    cam = PinholeCamera.overhead(K1080, 2.0, 0.05, 0.02, *tilt)
    for x, y, th in [(0.3, 0.2, 0.5), (-0.9, -0.5, 2.0), (1.2, 0.6, -3.0)]:
        b = baseline_pose(cam, cam.project(tag_corners(x, y, th, 0.04, 0.05)), 0.04)
        assert (b.x, b.y, b.z) == pytest.approx((x, y, 0.05), abs=1e-6)
        assert abs(wrap_angle(b.theta - th)) < 1e-6
        assert abs(b.roll) < 1e-6 and abs(b.pitch) < 1e-6


@pytest.mark.skipif(not apriltag_lib.available(), reason='pupil-apriltags not installed '
                    '(optional; requirements.txt)')
def test_apriltag_library_corners_are_official_and_centred():
    cam = PinholeCamera.overhead(K1080, 2.0)
    robots = [RobotView(7, 0.3, 0.2, 0.5, 0.05), RobotView(100, -0.9, -0.5, 2.0, 0.05)]
    img = render(cam, robots, blur_sigma=0.5, noise_sigma=2.5, seed=0)
    dets = {d.tag_id: d for d in apriltag_lib.AprilTagLibDetector().detect(img)}
    assert sorted(dets) == [7, 100]
    for r in robots:
        true = cam.project(tag_corners(r.x, r.y, r.theta, 0.04, r.height))
        err = dets[r.tag_id].corners - true
        print('tag %d: AprilTag library corner error mean %s px, rms %.3f px' % (
            r.tag_id, np.round(err.mean(axis=0), 3), math.sqrt(np.mean(np.sum(err ** 2, 1)))))
        assert np.all(np.abs(err.mean(axis=0)) < 0.1)
        assert np.max(np.hypot(*err.T)) < 0.3
