"""nodes/calibrate --ros: one frame and its camera_info from the camera's topics (latched here,
as a camera driver's are not: the command subscribes before it waits), converted without
cv_bridge, calibrated, written as the camera-pose YAML."""
import math
import os
import sys
import time

import numpy as np
import pytest

pytest.importorskip('cv2', reason='needs opencv-python-headless')

from overhead_localization.calibration import ReferenceTag, load_camera_pose  # noqa: E402
from overhead_localization.camera import Intrinsics, PinholeCamera  # noqa: E402
from overhead_localization.render import RobotView, Scene, render  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CALIBRATE = os.path.join(ROOT, 'catkin_ws', 'src', 'overhead_localization', 'nodes', 'calibrate')


@pytest.mark.parametrize('encoding', ['mono8', 'bgr8'])
def test_calibrate_from_the_camera_topics(ros, tmp_path, encoding):
    import rospy
    from sensor_msgs.msg import CameraInfo, Image
    intr = Intrinsics.centred(1280, 720, 933.0)
    cam = PinholeCamera.overhead(intr, 2.0, x=0.02, tilt_x_deg=1.0, tilt_y_deg=-1.5)
    uv = np.array([(100, 80), (1180, 80), (100, 640), (1180, 640), (640, 360)], float)
    xy = cam.backproject(uv, 0.0)[:, :2]
    refs = [ReferenceTag(30 + i, round(float(x), 3), round(float(y), 3), 0.1, 0.4 * i)
            for i, (x, y) in enumerate(xy)]
    gray = render(cam, [RobotView(r.id, r.x, r.y, r.theta, 0.0) for r in refs],
                  Scene(tag_size=0.1, disc_radius=0.0), blur_sigma=0.5, noise_sigma=2.5, seed=3)
    suffix = encoding
    img = Image(height=720, width=1280, encoding=encoding, is_bigendian=0)
    img.header.frame_id = 'overhead_camera'
    if encoding == 'mono8':
        img.step, img.data = 1280, gray.tobytes()
    else:
        img.step, img.data = 1280 * 3, np.repeat(gray[..., None], 3, axis=2).tobytes()
    info = CameraInfo(height=720, width=1280, distortion_model='plumb_bob', D=[0.0] * 5,
                      K=intr.K.ravel().tolist())
    info.header.frame_id = 'overhead_camera'
    ns = '/cal_%s' % suffix
    pubs = [rospy.Publisher(ns + '/image_raw', Image, queue_size=1, latch=True),
            rospy.Publisher(ns + '/camera_info', CameraInfo, queue_size=1, latch=True)]
    pubs[0].publish(img)
    pubs[1].publish(info)
    refs_path = tmp_path / 'refs.yaml'
    refs_path.write_text(''.join('- {id: %d, x: %r, y: %r, size: %r, theta: %r}\n'
                                 % (r.id, r.x, r.y, r.size, r.theta) for r in refs))
    out = tmp_path / 'camera_pose.yaml'
    p = ros.start([sys.executable, CALIBRATE, '--ros', '--references', str(refs_path),
                   '--out', str(out), '--image-topic', ns + '/image_raw',
                   '--camera-info-topic', ns + '/camera_info', '--timeout', '20'],
                  'calibrate_' + suffix)
    deadline = time.monotonic() + 60
    while p.alive() and time.monotonic() < deadline:
        time.sleep(0.2)
    print(p.output())
    assert not p.alive() and p.popen.returncode == 0, p.output()
    pose = load_camera_pose(str(out), intr)
    assert np.linalg.norm(pose.C - cam.C) < 1e-3
    assert math.degrees(math.acos(min(1.0, (np.trace(pose.R.T @ cam.R) - 1) / 2))) < 0.02
    for pub in pubs:
        pub.unregister()


def test_calibrate_without_a_camera_says_so(ros, tmp_path):
    refs_path = tmp_path / 'refs.yaml'
    refs_path.write_text(''.join('- {id: %d, x: %d, y: %d, size: 0.1}\n' % (i, i % 2, i // 2)
                                 for i in range(4)))
    p = ros.start([sys.executable, CALIBRATE, '--ros', '--references', str(refs_path),
                   '--out', str(tmp_path / 'x.yaml'), '--image-topic', '/nothing/image_raw',
                   '--camera-info-topic', '/nothing/camera_info', '--timeout', '1'],
                  'calibrate_none')
    deadline = time.monotonic() + 30
    while p.alive() and time.monotonic() < deadline:
        time.sleep(0.2)
    assert p.popen.returncode == 1
    assert 'is the camera running and publishing /nothing/image_raw' in p.output()
