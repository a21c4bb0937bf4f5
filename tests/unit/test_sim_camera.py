"""The simulator's overhead camera (formation_sim.overhead_camera, render.FrameRenderer): the
images it takes are the reference render's, and the localization reads the robots back from
them (tags at the robot's pose and the tag height, a mounting offset undone by the roster's)."""
import math

import numpy as np
import pytest

from formation_control import scenario as scenario_mod
from formation_control.camera_setup import camera_setup, team_tags
from formation_control.profiles import get_profile
from formation_sim.overhead_camera import OverheadCamera
from overhead_localization.camera import Intrinsics, PinholeCamera
from overhead_localization.detect import TagDetector
from overhead_localization.pose import Localizer, RobotTag, wrap_angle
from overhead_localization.render import FrameRenderer, RobotView, render

K720 = Intrinsics.centred(1280, 720, 933.0)
ROBOTS = [RobotView(3, 0.1, -0.2, 0.4, 0.05), RobotView(9, -0.5, 0.3, -2.0, 0.05)]


@pytest.mark.parametrize('blur_sigma', [0.0, 0.5, 1.2])
def test_frames_equal_the_whole_image_render_without_noise(blur_sigma):
    cam = PinholeCamera.overhead(K720, 2.0, tilt_x_deg=2.0)
    fr = FrameRenderer(cam, blur_sigma=blur_sigma)
    for _ in range(3):   # the robots' boxes are restored between frames
        img = fr.frame(ROBOTS)
    assert np.array_equal(img, render(cam, ROBOTS, blur_sigma=blur_sigma))
    moved = [RobotView(3, 0.3, 0.1, 1.0, 0.05)]
    assert np.array_equal(fr.frame(moved), render(cam, moved, blur_sigma=blur_sigma))


def test_noise_has_its_sigma_changes_every_frame_and_exposure_scales_about_the_floor():
    cam = PinholeCamera.overhead(K720, 2.0)
    fr = FrameRenderer(cam, noise_sigma=2.5, seed=3)
    a, b = fr.frame([]).astype(float), fr.frame([]).astype(float)
    assert np.std(a) == pytest.approx(2.5, rel=0.05) and np.mean(a) == pytest.approx(128, abs=0.1)
    assert np.mean(np.abs(a - b)) > 1.0                 # a fresh window of the noise field
    bright = FrameRenderer(cam, exposure=1.5).frame(ROBOTS)
    plain = render(cam, ROBOTS)
    dark = plain < 100
    assert np.allclose(bright[dark], np.clip(np.rint((plain[dark] - 128.0) * 1.5 + 128), 0, 255),
                       atol=1)


def scenario(**camera):
    return scenario_mod.parse(dict(
        name='cam', robots=['robot0', 'robot1'], profile='epuck2',
        formation={'slots': [{'l': 0.15, 'phi_deg': 180}]},
        trajectory={'type': 'circle', 'center': [0, 0], 'radius': 0.4, 'period': 180},
        localization='camera', camera=camera, duration=30), source='cam.yaml')


def test_the_localization_reads_the_robots_back_from_the_simulators_image():
    scn = scenario(tilt_deg=[2.0, -1.0], calibrate=False)
    profile = get_profile('epuck2')
    tags = team_tags(scn, profile)
    tags = type(tags)((tags.robots[0], type(tags.robots[1])('robot1', 1, math.radians(90))),
                      tags.size, tags.height)   # robot1's tag mounted turned by 90 degrees
    cam = OverheadCamera(camera_setup(scn, profile, tags), tags, ['robot0', 'robot1'],
                         profile.radius)
    truth = [(0, 0.31, -0.12, 0.7), (1, -0.4, 0.25, -2.9)]
    img = cam.image(truth)
    assert img.shape == (1080, 1920) and img.dtype == np.uint8
    loc = Localizer(cam.camera, [RobotTag(r.name, r.tag_id, r.heading_offset)
                                 for r in tags.robots], tags.size, tags.height)
    dets = TagDetector().detect(img)
    assert sorted(d.tag_id for d in dets) == [0, 1, 583, 584, 585, 586]   # + reference tags
    poses, rejected = loc.locate(dets)
    assert not rejected
    for i, x, y, theta in truth:
        p = poses['robot%d' % i]
        assert math.hypot(p.x - x, p.y - y) < 1e-3
        assert abs(math.degrees(wrap_angle(p.theta - theta))) < 0.5
    covered = cam.image(truth[:1])   # robot1's tag covered (drop_localization): not seen
    assert sorted(d.tag_id for d in TagDetector().detect(covered)) == [0, 583, 584, 585, 586]


def test_a_robot_without_a_tag_is_refused_with_the_fix():
    scn = scenario()
    profile = get_profile('epuck2')
    tags = team_tags(scn, profile)
    with pytest.raises(ValueError, match='no tag for robot7. Fix'):
        OverheadCamera(camera_setup(scn, profile, tags), tags, ['robot0', 'robot7'], 0.035)
