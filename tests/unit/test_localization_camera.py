"""overhead_localization.camera: the pinhole model, its pixel convention (centres at integers),
back-projection to the plane z = h and the plane homography (no OpenCV needed)."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from overhead_localization.camera import Intrinsics, PinholeCamera

K1080 = Intrinsics.centred(1920, 1080, 1400.0)


def test_overhead_camera_is_a_map_view():
    cam = PinholeCamera.overhead(K1080, 2.0)
    uv = cam.project([[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0, 0, 1.0]])
    assert uv[0] == pytest.approx([959.5, 539.5])        # the centre of a 1920 x 1080 image
    assert uv[1] == pytest.approx([959.5 + 70.0, 539.5])  # +x world: right, 1400 * 0.1 / 2
    assert uv[2] == pytest.approx([959.5, 539.5 - 70.0])  # +y world: up
    assert uv[3] == pytest.approx([959.5, 539.5])


@pytest.mark.parametrize('tilt', [(0, 0, 0), (2, 0, 0), (0, -2, 30), (1.5, 1.5, -100)])
def test_backprojection_inverts_projection(tilt):
    cam = PinholeCamera.overhead(K1080, 2.0, x=0.3, y=-0.2, tilt_x_deg=tilt[0],
                                 tilt_y_deg=tilt[1], yaw_deg=tilt[2])
    rng = np.random.default_rng(1)
    h = 0.05
    pts = np.column_stack([rng.uniform(-1, 1, 50), rng.uniform(-0.5, 0.5, 50), np.full(50, h)])
    uv = cam.project(pts)
    assert np.allclose(cam.backproject(uv, h), pts, atol=1e-9)
    assert np.allclose(cam.image_to_plane(uv, h), pts[:, :2], atol=1e-9)
    q = np.column_stack([pts[:, :2], np.ones(50)]) @ cam.plane_homography(h).T
    assert np.allclose(q[:, :2] / q[:, 2:], uv, atol=1e-7)


def test_tilt_moves_the_view_and_rays_miss_behind():
    cam = PinholeCamera.overhead(K1080, 2.0, tilt_x_deg=2.0)
    assert cam.backproject([[959.5, 539.5]], 0.0)[0, 0] == pytest.approx(0.0, abs=1e-12)
    assert PinholeCamera.overhead(K1080, 2.0, tilt_y_deg=2.0).backproject(
        [[959.5, 539.5]], 0.0)[0, 0] == pytest.approx(-2.0 * math.tan(math.radians(2.0)))
    centre = cam.backproject([[959.5, 539.5]], 0.0)[0]
    assert centre[1] == pytest.approx(2.0 * math.tan(math.radians(2.0)))    # about +x: +y
    assert np.isnan(cam.project([[0, 0, 3.0]])).all()                   # above the camera
    assert np.isnan(cam.backproject([[959.5, 539.5]], 2.5)).all()       # plane behind


def test_bad_camera_rejected():
    with pytest.raises(ValueError):
        Intrinsics(0.0, 1.0, 0.0, 0.0, 10, 10)
    with pytest.raises(ValueError):
        PinholeCamera(K1080, np.diag([1.0, 1.0, -1.0]))


def test_geometry_imports_without_rospy_and_cv2():
    """No module imports rospy; OpenCV is imported only inside the functions that use it."""
    code = ("import sys; sys.modules['rospy'] = None; sys.modules['cv2'] = None\n"
            "import importlib, pkgutil, overhead_localization as p\n"
            "for m in pkgutil.iter_modules(p.__path__):\n"
            "    importlib.import_module('overhead_localization.' + m.name)\n"
            "print('ok')\n")
    src = os.path.join(os.path.dirname(__file__), '..', '..', 'catkin_ws', 'src',
                       'overhead_localization', 'src')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         env=dict(os.environ, PYTHONPATH=src))
    assert out.returncode == 0 and out.stdout.strip() == 'ok', out.stderr
