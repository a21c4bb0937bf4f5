"""Image replay (issue 13): the overhead camera's images recorded in bags/e4_camera.bag (E4 in
camera mode, read without ROS through formation_sim.bagio) fed to the localization as its node
runs it (camera_info's intrinsics, the camera's pose calibrated from the scenario's reference
tags on the first image, node_setup.make_tracker) give poses within the localization's accuracy
goals of the recorded ground truth: position error median <= 1 mm and p99 <= 5 mm, heading
error p95 <= 0.5 deg and max <= 1.5 deg, every robot found in every image."""
import math
import os

import numpy as np
import pytest

from formation_control.camera_setup import camera_setup, team_tags
from formation_control.profiles import get_profile
from formation_sim.bagcheck import load_scenario
from formation_sim.bagio import read_messages, stamp, topics
from overhead_localization import calibration, node_setup
from overhead_localization.camera_info import gray_from_image, intrinsics_from_camera_info

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BAG = os.path.join(ROOT, 'bags', 'e4_camera.bag')


def replay(bag=BAG, tag_height=None):
    """{robot: [(stamp, x, y, theta, gt x, gt y, gt theta)]} and the image count; the tag height
    may be changed (a deliberate break)."""
    scn = load_scenario(bag, topics(bag))
    profile = get_profile(scn.profile)
    tags = team_tags(scn, profile)
    setup = camera_setup(scn, profile, tags)
    roster = node_setup.roster_from_params(
        {r.name: {'tag_id': r.tag_id, 'heading_offset_deg': math.degrees(r.heading_offset)}
         for r in tags.robots}, tags.size, tags.height if tag_height is None else tag_height)
    gt, images, info = {}, [], None
    for topic, m, _ in read_messages(bag, lambda t: t.endswith('ground_truth') or
                                     t.startswith('/overhead_camera/')):
        if topic.endswith('camera_info'):
            info = info or m
        elif topic.endswith('image_raw'):
            images.append(m)
        else:
            q = m.pose.pose.orientation
            gt[(topic.split('/')[1], round(stamp(m.header.stamp), 6))] = (
                m.pose.pose.position.x, m.pose.pose.position.y, 2 * math.atan2(q.z, q.w))
    intr, D = intrinsics_from_camera_info(info.k if hasattr(info, 'k') else info.K,
                                          info.d if hasattr(info, 'd') else info.D,
                                          info.width, info.height)
    first = gray_from_image(images[0].encoding, images[0].width, images[0].height,
                            images[0].step, bytes(images[0].data))
    refs = calibration.parse_reference_tags(
        [dict(id=t.id, x=t.x, y=t.y, size=t.size) for t in setup.reference_tags])
    cam = calibration.calibrate_image(first, refs, intr, None).camera(intr)
    tracker = node_setup.make_tracker(cam, roster)
    out = {r.name: [] for r in roster.robots}
    for m in images:
        t = stamp(m.header.stamp)
        res = tracker.process(t, gray_from_image(m.encoding, m.width, m.height, m.step,
                                                 bytes(m.data)))
        for name, p in res.poses.items():
            g = gt.get((name, round(t, 6)))
            if g is not None:
                out[name].append((t, p.x, p.y, p.theta) + g)
    return out, len(images)


@pytest.fixture(scope='module')
def replayed():
    return replay()


def errors(out):
    pos, head = [], []
    for rows in out.values():
        for _, x, y, th, gx, gy, gth in rows:
            pos.append(math.hypot(x - gx, y - gy))
            head.append(abs(math.degrees(math.remainder(th - gth, 2 * math.pi))))
    return np.array(pos), np.array(head)


def test_the_camera_bag_is_small_and_holds_its_images():
    assert os.path.getsize(BAG) <= 5 * 2 ** 20
    bags = [os.path.join(ROOT, 'bags', f) for f in os.listdir(os.path.join(ROOT, 'bags'))
            if f.endswith('.bag')]
    assert sum(os.path.getsize(b) for b in bags) <= 20 * 2 ** 20
    present = topics(BAG)
    assert '/overhead_camera/image_raw' in present and '/overhead_camera/camera_info' in present


def test_recorded_images_give_poses_within_the_accuracy_goals(replayed):
    out, n = replayed
    assert n >= 300
    for name, rows in out.items():      # every robot localized in every image (after the first
        assert len(rows) >= n - 2, (name, len(rows), n)   # two, which set up its filter)
    pos, head = errors(out)
    print('image replay: %d poses; position median %.3f / p99 %.3f mm; heading p95 %.3f / max '
          '%.3f deg' % (len(pos), 1e3 * np.median(pos), 1e3 * np.percentile(pos, 99),
                        np.percentile(head, 95), head.max()))
    assert np.median(pos) <= 0.001 and np.percentile(pos, 99) <= 0.005
    assert np.percentile(head, 95) <= 0.5 and head.max() <= 1.5


def test_a_wrong_tag_height_misses_the_goals():
    """The deliberate break: the tags taken to lie on the floor (h = 0 instead of 5 cm)."""
    pos, _ = errors(replay(tag_height=0.0)[0])
    assert np.median(pos) > 0.001
