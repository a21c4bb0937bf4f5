"""overhead_localization.node_setup: the node's parameters checked, errors naming the fix."""
import math

import pytest

from overhead_localization.camera import Intrinsics
from overhead_localization.node_setup import PoseSource, roster_from_params


def test_the_roster_from_the_nodes_parameters():
    r = roster_from_params({'robot1': {'tag_id': 4, 'heading_offset_deg': 90},
                            'robot0': {'tag_id': 2}}, 0.04, 0.05)
    assert [(t.name, t.tag_id) for t in r.robots] == [('robot0', 2), ('robot1', 4)]
    assert r.robots[1].heading_offset == pytest.approx(math.pi / 2)
    assert (r.tag_size, r.tag_height) == (0.04, 0.05)


@pytest.mark.parametrize('robots, size, height, words', [
    (None, 0.04, 0.05, '~robots: expected {robot: {tag_id'),
    ({'a': {'tag_id': 1}, 'b': {'tag_id': 1}}, 0.04, 0.05, "tag_id 1 is also a's"),
    ({'a': {'tag_id': 900}}, 0.04, 0.05, 'tag_id 900 is not a tag36h11 id'),
    ({'a': {'tag': 1}}, 0.04, 0.05, '~robots.a.tag: unknown key'),
    ({'a': {'tag_id': 1, 'size': 2}}, 0.04, 0.05, '~robots.a.size: unknown key'),
    ({'a': {'tag_id': 1}}, None, 0.05, 'tag_size None must be a number > 0'),
    ({'a': {'tag_id': 1}}, 0.04, -1.0, 'tag_height -1.0 must be a number >= 0'),
])
def test_bad_robot_parameters_are_refused_with_the_fix(robots, size, height, words):
    with pytest.raises(ValueError) as e:
        roster_from_params(robots, size, height)
    assert words in str(e.value) and 'Fix' in str(e.value)


def test_the_camera_pose_by_hand_and_the_errors_of_its_sources():
    src = PoseSource.from_params('', {'position': [0.1, 0.2, 2.0], 'tilt_deg': [2, 0]}, None)
    cam = src.camera(Intrinsics.centred(640, 480, 500.0), None, None)
    assert cam.C == pytest.approx([0.1, 0.2, 2.0])
    with pytest.raises(ValueError, match='none given. Fix'):
        PoseSource.from_params('', None, None)
    with pytest.raises(ValueError, match='both given'):
        PoseSource.from_params('cam.yaml', {'position': [0, 0, 2]}, None)
    with pytest.raises(ValueError, match='~camera_pose.roll: unknown key'):
        PoseSource.from_params('', {'position': [0, 0, 2], 'roll': 1}, None)
