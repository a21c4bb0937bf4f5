"""The overhead localization through ROS (part of ``make bench``; benchmarks/run.py calls these):

  image stamp -> TF: the /overhead_localization node (rosrun, its own process) is fed rendered
      1080p images of 4 moving e-puck2 tags at 15 Hz of wall time (no simulator: wall time, as
      on the real camera), each stamped with the wall time it is published at; the row is the
      time from that stamp to the arrival of the TF world -> robot0/base_link carrying it here
      (median and p99; both halves of the run are compared for a growing lag);
  E4 in camera mode: the real-time factor of e4_leader_failure with localization camera (the
      simulator renders the camera, the node localizes, the controllers use its poses) against
      ideal mode, one run each; counted only when both runs pass.
"""
import math
import os
import statistics
import sys
import time

from runs import ratio_row, scenario_rtf

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.append(os.path.join(HERE, '..', 'catkin_ws', 'src', 'overhead_localization', 'src'))

ROBOTS = 4
RATE = 15.0          # [Hz wall] images
SECONDS = 10.0       # [s wall] of images


def percentile(values, q):
    s = sorted(values)
    return s[min(len(s) - 1, int(round(q / 100.0 * (len(s) - 1))))]


def frames(n):
    """n rendered 1080p images of ROBOTS tags on a 0.4 m circle, moving 2 mm per frame."""
    from overhead_localization.camera import Intrinsics, PinholeCamera
    from overhead_localization.render import FrameRenderer, RobotView, Scene
    cam = PinholeCamera.overhead(Intrinsics.centred(1920, 1080, 1400.0), 2.0)
    fr = FrameRenderer(cam, Scene(0.04), blur_sigma=0.5, noise_sigma=2.5, seed=1)
    out = []
    for k in range(n):
        a = [2 * math.pi * i / ROBOTS + 0.005 * k for i in range(ROBOTS)]
        out.append(fr.frame([RobotView(i, 0.4 * math.cos(x), 0.4 * math.sin(x), x + math.pi / 2,
                                       0.05) for i, x in enumerate(a)]))
    return cam, out


def bench_stamp_to_tf(env, row):
    import rospy
    from sensor_msgs.msg import CameraInfo, Image
    from tf2_msgs.msg import TFMessage
    rospy.set_param('/use_sim_time', False)
    cam, imgs = frames(int(RATE * SECONDS))
    rospy.set_param('/overhead_localization', {
        'robots': {'robot%d' % i: {'tag_id': i} for i in range(ROBOTS)},
        'tag_size': 0.04, 'tag_height': 0.05,
        'camera_pose': {'position': [0.0, 0.0, 2.0], 'tilt_deg': [0.0, 0.0], 'yaw_deg': 0.0}})
    # its own process group, stopped as a whole (rosrun's child outlives a terminated rosrun)
    node = env.start(['rosrun', 'overhead_localization', 'overhead_localization'], 'loc_bench')
    arrived, processing = {}, []
    from overhead_localization.msg import LocalizedFrame

    def on_frame(msg):
        processing.append(msg.processing_time * 1e3)

    def on_tf(msg):
        now = time.time()
        for t in msg.transforms:
            if t.child_frame_id == 'robot0/base_link':
                arrived.setdefault(t.header.stamp.to_nsec(), now)
    info = rospy.Publisher('/overhead_camera/camera_info', CameraInfo, queue_size=1, latch=True)
    # synchronous, as a camera driver's (roscpp) publisher: no hand-off to a writer thread
    pub = rospy.Publisher('/overhead_camera/image_raw', Image, queue_size=None)
    sub = rospy.Subscriber('/tf', TFMessage, on_tf, queue_size=100, tcp_nodelay=True)
    frames_sub = rospy.Subscriber('/overhead_localization/frames', LocalizedFrame, on_frame,
                                  queue_size=100)
    m = CameraInfo(width=1920, height=1080, distortion_model='plumb_bob', D=[0.0] * 5,
                   K=[float(v) for v in cam.K.ravel()])
    info.publish(m)
    deadline = time.monotonic() + 30
    while pub.get_num_connections() == 0 or sub.get_num_connections() == 0:
        if time.monotonic() > deadline or not node.alive():
            break
        time.sleep(0.05)
    sent = []
    period = 1.0 / RATE
    t_next = time.monotonic()
    for img in imgs:
        msg = Image(height=img.shape[0], width=img.shape[1], encoding='mono8',
                    step=img.shape[1], data=img.tobytes())
        msg.header.stamp = rospy.Time.from_sec(time.time())
        msg.header.frame_id = 'overhead_camera'
        sent.append(msg.header.stamp.to_nsec())
        pub.publish(msg)
        t_next += period
        time.sleep(max(0.0, t_next - time.monotonic()))
    time.sleep(1.0)
    sub.unregister()
    frames_sub.unregister()
    node.stop()
    lat = [(arrived[s] - s * 1e-9) * 1e3 for s in sent if s in arrived]
    if len(lat) < 10:
        row('localization: image stamp -> TF', 'failed', 'ms', 'only %d of %d images gave a TF'
            % (len(lat), len(sent)), '<= 10 median', False)
        return
    half = len(lat) // 2
    med, p99 = statistics.median(lat), percentile(lat, 99)
    row('localization: image stamp -> TF', '%.1f / %.1f' % (med, p99), 'ms',
        'median / p99; 1080p, %d tags, %g Hz wall, %d of %d images; halves %.1f / %.1f ms; '
        'in the node (arrival to poses) median %.1f ms, the rest is the image\'s transport'
        % (ROBOTS, RATE, len(lat), len(sent), statistics.median(lat[:half]),
           statistics.median(lat[half:]), statistics.median(processing) if processing else -1),
        '<= 10 median', med <= 10.0)


def bench_e4_camera(row):
    counted, ratio, value, cond = ratio_row(
        row, ('camera', 'ideal'), scenario_rtf('e4_leader_failure', '--localization', 'camera'),
        scenario_rtf('e4_leader_failure', '--localization', 'ideal'),
        '1080p 30 Hz rendered and localized, one run each')
    row('E4 run RTF, camera / ideal', value, '', 'ratio %.2f; %s' % (ratio, cond), '', None)
