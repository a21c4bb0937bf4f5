"""The /overhead_localization node through ROS (wall time, no simulator): real rendered images
of tagged robots published on /overhead_camera/image_raw with camera_info, the poses, TF,
reports, overlay and diagnostics it publishes, a robot covered then seen again, an id seen
twice, the calibration from reference tags on its first image, and parameters it refuses.
"""
import math
import time

import numpy as np
import pytest
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage

from harness import Recorder, wait_until
from overhead_localization.camera import Intrinsics, PinholeCamera
from overhead_localization.msg import LocalizedFrame
from overhead_localization.render import FrameRenderer, RobotView, Scene

NODE = '/overhead_localization'
START = 60          # [s] generous: a node's start on a loaded machine
WAIT = 20
CAM = PinholeCamera.overhead(Intrinsics.centred(1920, 1080, 1400.0), 2.0, 0.05, -0.02,
                             tilt_x_deg=1.5, tilt_y_deg=-1.0)
REFS = [{'id': 583 + k, 'x': x, 'y': y, 'size': 0.04}
        for k, (x, y) in enumerate([(-0.9, -0.5), (0.9, -0.5), (0.9, 0.5), (-0.9, 0.5)])]
ROBOTS = {'robot0': {'tag_id': 0}, 'robot1': {'tag_id': 5, 'heading_offset_deg': 90.0}}


class Camera:
    """The camera's side: rendered images (the reference tags on the floor) published with a
    wall-time stamp, and its camera_info."""

    def __init__(self):
        floor = [(RobotView(r['id'], r['x'], r['y'], 0.0, 0.0), r['size']) for r in REFS]
        self.renderer = FrameRenderer(CAM, Scene(0.04), blur_sigma=0.5, noise_sigma=2.5,
                                      seed=2, floor_tags=floor)
        self.info = rospy.Publisher('/overhead_camera/camera_info', CameraInfo, queue_size=1,
                                    latch=True)
        self.pub = rospy.Publisher('/overhead_camera/image_raw', Image, queue_size=10)
        self.info.publish(CameraInfo(width=1920, height=1080, distortion_model='plumb_bob',
                                     D=[0.0] * 5, K=[float(v) for v in CAM.K.ravel()]))

    def publish(self, views):
        img = self.renderer.frame(views)
        m = Image(height=1080, width=1920, encoding='mono8', step=1920, data=img.tobytes())
        m.header.stamp = rospy.Time.now()
        m.header.frame_id = 'overhead_camera'
        self.pub.publish(m)
        return m.header.stamp


def views(t):
    """robot0 (tag 0) driving on a circle, robot1 (tag 5, mounted turned by +90 degrees: the
    tag's forward is the robot's left) still."""
    a = 0.3 * t
    return [RobotView(0, 0.3 * math.cos(a), 0.3 * math.sin(a), a + math.pi / 2, 0.05),
            RobotView(5, -0.4, 0.2, 0.3 - math.pi / 2, 0.05)]


@pytest.fixture
def node(ros):
    rospy.set_param('/use_sim_time', False)
    rospy.set_param(NODE, {'robots': ROBOTS, 'tag_size': 0.04, 'tag_height': 0.05,
                           'reference_tags': REFS, 'stale_after': 0.5})
    proc = ros.start(['rosrun', 'overhead_localization', 'overhead_localization'], 'loc')
    cam = Camera()
    wait_until(lambda: cam.pub.get_num_connections() > 0, START, what='the node subscribing')
    yield proc, cam
    rospy.delete_param(NODE)


def yaw(q):
    return 2 * math.atan2(q.z, q.w)


def test_poses_and_tf_stamped_with_the_image_and_a_report_after_them(node):
    proc, cam = node
    poses = {n: Recorder('/%s/pose' % n, PoseStamped) for n in ROBOTS}
    tf, frames = Recorder('/tf', TFMessage), Recorder(NODE + '/frames', LocalizedFrame)
    stamps = []
    for k in range(40):
        stamps.append(cam.publish(views(0.1 * k)))
        time.sleep(0.1)
    frames.wait_count(20, WAIT)
    time.sleep(0.5)
    got = poses['robot0'].snapshot()
    assert len(got) >= 20
    sent = {s.to_nsec(): k for k, s in enumerate(stamps)}
    for m in got:                           # each pose is an image's, at its stamp
        k = sent[m.header.stamp.to_nsec()]
        v = views(0.1 * k)[0]
        assert m.header.frame_id == 'world'
        assert math.hypot(m.pose.position.x - v.x, m.pose.position.y - v.y) < 0.002
        assert abs(math.remainder(yaw(m.pose.orientation) - v.theta, 2 * math.pi)) < math.radians(1)
    r1 = poses['robot1'].snapshot()[-1]      # the mounting offset undone: the robot's heading
    assert abs(math.remainder(yaw(r1.pose.orientation) - 0.3, 2 * math.pi)) < math.radians(1)
    children = {t.child_frame_id: t.header.stamp.to_nsec() for m in tf.snapshot()
                for t in m.transforms}
    assert set(children) == {'robot0/base_link', 'robot1/base_link'}
    assert all(s in sent for s in children.values())
    f = frames.snapshot()[-1]
    assert f.robots == ['robot0', 'robot1'] and f.detected == ['robot0', 'robot1']
    assert 'calibrated from reference tags 583 584 585 586' in proc.output()


def show_one_by_one(cam, frames, ks, first=0):
    """The images of ``views(0.1 k)[first:]`` for k in ``ks``, at least 0.1 s apart, each
    once the node has reported on the one before: it keeps the newest image only, and with the
    other test worker rendering a camera scenario it lost some of a 10 Hz burst (17 of 20)."""
    stamps = []
    for k in ks:
        n = len(frames.snapshot())
        stamps.append(cam.publish(views(0.1 * k)[first:]).to_sec())
        frames.wait_count(n + 1, WAIT)
        time.sleep(0.1)
    return stamps


def test_a_covered_robot_goes_stale_then_is_found_again(node):
    _, cam = node
    frames = Recorder(NODE + '/frames', LocalizedFrame)
    for k in range(10):                      # (the first images may come before the link)
        cam.publish(views(0.1 * k))
        time.sleep(0.1)
    frames.wait_count(8, WAIT)
    frames.clear()
    covered = show_one_by_one(cam, frames, range(10, 30), first=1)   # robot0 covered, 2 s+
    t_cover = covered[0]
    seen = [('robot0' in f.robots, f.header.stamp.to_sec()) for f in frames.snapshot()
            if f.header.stamp.to_sec() >= t_cover]        # (not a late report from before)
    assert len(seen) == 20
    assert not any(s for s, t in seen if t > t_cover + 0.6), seen   # stale after 0.5 s
    frames.clear()
    show_one_by_one(cam, frames, range(30, 40))
    assert 'robot0' in frames.snapshot()[-1].robots


def test_an_id_seen_twice_is_not_trusted_and_named(node):
    proc, cam = node
    frames = Recorder(NODE + '/frames', LocalizedFrame)
    for k in range(10):
        cam.publish(views(0.1 * k) + [RobotView(0, 0.5, -0.3, 0.0, 0.05)])   # a second tag 0
        time.sleep(0.1)
    frames.wait_count(8, WAIT)
    assert all('robot0' not in f.robots for f in frames.snapshot()[2:])
    assert all('robot1' in f.robots for f in frames.snapshot()[2:])
    wait_until(lambda: 'tag id 0' in proc.output() or 'tag 0' in proc.output(), WAIT,
               what='a warning naming tag 0')


def test_the_overlay_only_while_someone_listens_and_diagnostics(node):
    _, cam = node
    diag = Recorder('/diagnostics', DiagnosticArray)
    for k in range(5):
        cam.publish(views(0.1 * k))
        time.sleep(0.1)
    overlay = Recorder(NODE + '/overlay', Image)
    wait_until(lambda: overlay.sub.get_num_connections() > 0, WAIT, what='overlay link')
    for k in range(5, 25):
        cam.publish(views(0.1 * k))
        time.sleep(0.1)
    overlay.wait_count(3, WAIT)
    m = overlay.snapshot()[-1]
    assert (m.width, m.height, m.encoding) == (1920, 1080, 'bgr8')
    diag.wait_count(1, WAIT)
    st = [s for a in diag.snapshot() for s in a.status if s.name == 'overhead_localization'][-1]
    values = {kv.key: kv.value for kv in st.values}
    assert float(values['fps']) > 2 and 'seen/robot0' in values


@pytest.mark.parametrize('params, words', [
    ({'tag_size': 0.04, 'tag_height': 0.05, 'reference_tags': REFS},
     '~robots: expected {robot: {tag_id'),
    ({'robots': ROBOTS, 'tag_size': 0.04, 'tag_height': 0.05}, "the camera's pose: none given"),
    ({'robots': {'a': {'tag_id': 1}, 'b': {'tag_id': 1}}, 'tag_size': 0.04, 'tag_height': 0.05,
      'reference_tags': REFS}, "tag_id 1 is also a's"),
])
def test_bad_parameters_stop_the_node_with_the_fix(ros, params, words):
    rospy.set_param(NODE, params)
    proc = ros.start(['rosrun', 'overhead_localization', 'overhead_localization'], 'loc_bad')
    wait_until(lambda: not proc.alive(), START, what='the node to exit')
    assert proc.popen.returncode != 0
    assert words in proc.output() and 'Fix' in proc.output()
    rospy.delete_param(NODE)


def test_an_image_it_cannot_read_is_named_and_still_answered(node):
    """An encoding the node does not read: a warning naming it and the fix, no pose, and the
    image's report all the same (the simulator's lockstep waits for it). The image is sent
    until a report comes: a subscriber counts its link before the TCP connection is made
    (rospy's create_transport), so a single image's report can go out before the link."""
    proc, cam = node
    frames = Recorder(NODE + '/frames', LocalizedFrame)
    stamps = set()
    deadline = time.monotonic() + WAIT
    while not frames.snapshot() and time.monotonic() < deadline:
        m = Image(height=4, width=4, encoding='16UC1', step=8, data=bytes(32))
        m.header.stamp = rospy.Time.now()
        stamps.add(m.header.stamp)
        cam.pub.publish(m)
        time.sleep(0.2)
    frames.wait_count(1, 1.0)
    assert all(f.robots == [] and f.header.stamp in stamps for f in frames.snapshot())
    wait_until(lambda: "'16UC1' is not supported: publish mono8 or bgr8" in proc.output(), WAIT,
               what='the warning naming the encoding')
