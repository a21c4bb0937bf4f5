"""formation_control.camera_setup: the scenario's overhead camera and the tags it sees, and
launch_modes.localization_params (what bringup gives /overhead_localization)."""
import math

import pytest
import yaml

from formation_control import scenario as scenario_mod
from formation_control.camera_setup import REFERENCE_IDS, camera_setup, team_tags
from formation_control.launch_modes import LaunchModeError, Modes, localization_params
from formation_control.profiles import get_profile
from formation_control.roster import load_roster
from formation_control.schema import ScenarioError

BASE = dict(name='cam', robots=['robot0', 'robot1'], profile='epuck2',
            formation={'slots': [{'l': 0.15, 'phi_deg': 180}]},
            trajectory={'type': 'circle', 'center': [0.5, -0.2], 'radius': 0.4, 'period': 180},
            localization='camera', duration=30)
EPUCK2 = get_profile('epuck2')


def scn(**camera):
    return scenario_mod.parse(dict(BASE, camera=camera) if camera else dict(BASE),
                              source='cam.yaml')


def setup(**camera):
    s = scn(**camera)
    return camera_setup(s, EPUCK2, team_tags(s, EPUCK2))


def test_the_default_camera_is_the_issues_render_over_the_paths_centre():
    c = setup()
    assert c.position == pytest.approx((0.5, -0.2, 2.0))
    assert (c.resolution, c.f, c.rate, c.blur, c.noise) == ((1920, 1080), 1400.0, 30.0, 0.5, 2.5)
    assert c.calibrate and [t.id for t in c.reference_tags] == list(REFERENCE_IDS)
    # four reference tags in view, at 70 % of the level camera's half field of view
    half_w, half_h = 2.0 * 960 / 1400, 2.0 * 540 / 1400
    xs = sorted(round(t.x - 0.5, 3) for t in c.reference_tags)
    ys = sorted(round(t.y + 0.2, 3) for t in c.reference_tags)
    assert xs[0] == pytest.approx(-0.7 * half_w, abs=1e-3) and xs[-1] == pytest.approx(
        0.7 * half_w, abs=1e-3)
    assert ys[0] == pytest.approx(-0.7 * half_h, abs=1e-3)


def test_a_720p_camera_scales_the_focal_length_with_the_width():
    assert setup(resolution=[1280, 720]).f == pytest.approx(1400 * 1280 / 1920)


def test_robots_wear_tag_k_without_a_roster_and_the_rosters_tags_with_one(tmp_path):
    s = scn()
    tags = team_tags(s, EPUCK2)
    assert [(r.name, r.tag_id) for r in tags.robots] == [('robot0', 0), ('robot1', 1)]
    assert (tags.size, tags.height) == (0.04, 0.05)
    path = tmp_path / 'lab.yaml'
    path.write_text(yaml.safe_dump({'robots': [
        {'name': 'robot0', 'tag_id': 17, 'address': '10.0.0.1', 'heading_offset_deg': 90},
        {'name': 'robot1', 'tag_id': 5, 'address': '10.0.0.2'}], 'tag_size': 0.05,
        'tag_height': 0.06}))
    tags = team_tags(s, EPUCK2, load_roster(str(path)))
    assert [(r.name, r.tag_id) for r in tags.robots] == [('robot0', 17), ('robot1', 5)]
    assert tags.robots[0].heading_offset == pytest.approx(math.pi / 2)
    assert (tags.size, tags.height) == (0.05, 0.06)


@pytest.mark.parametrize('camera, words', [
    ({'resolution': [1920]}, 'camera.resolution: expected [width, height] in pixels'),
    ({'position': [0, 0, -1]}, 'camera.position[2]: the camera must be above the floor'),
    ({'zoom': 2}, "camera.zoom: unknown key"),
    ({'rate': 500}, 'camera.rate: 500 Hz is not a camera rate'),
    ({'noise': -1}, 'camera.noise: must be >= 0'),
    ({'calibrate': 'yes'}, 'camera.calibrate: expected true or false'),
    ({'reference_tags': [{'id': 1, 'x': 0, 'y': 0, 'size': 0.04}]},
     "camera.reference_tags: tag 1 is both a robot's and a reference tag"),
    ({'reference_tags': [{'id': 500 + k, 'x': k, 'y': 0, 'size': 0.04} for k in range(3)]},
     'camera.reference_tags: 3 reference tags; the calibration needs at least 4'),
    ({'reference_tags': [{'id': 600, 'x': 0, 'y': 0, 'size': 0.04}]},
     'expected a tag36h11 id 0..586, got 600'),
])
def test_a_bad_camera_key_is_an_error_naming_it_and_the_fix(camera, words):
    with pytest.raises(ScenarioError) as e:
        scn(**camera)
    assert words in str(e.value) and 'Fix:' in str(e.value) and 'cam.yaml' in str(e.value)


def test_the_localization_calibrates_from_the_reference_tags_or_takes_the_pose_given():
    s = scn()
    params = localization_params(Modes('true', 'camera'), s, EPUCK2)
    assert params['robots'] == {'robot0': {'tag_id': 0, 'heading_offset_deg': 0.0},
                                'robot1': {'tag_id': 1, 'heading_offset_deg': 0.0}}
    assert len(params['reference_tags']) == 4 and 'camera_pose' not in params
    by_hand = localization_params(Modes('true', 'camera'), scn(calibrate=False), EPUCK2)
    assert by_hand['camera_pose'] == {'position': [0.5, -0.2, 2.0], 'tilt_deg': [0.0, 0.0],
                                      'yaw_deg': 0.0}
    from_file = localization_params(Modes('true', 'camera'), scn(calibrate=False), EPUCK2,
                                    camera_pose_file='/lab/cam.yaml')
    assert from_file['camera_pose_file'] == '/lab/cam.yaml' and 'camera_pose' not in from_file


def test_real_robots_need_a_roster_for_their_tags():
    with pytest.raises(LaunchModeError, match='Fix: give roster:=FILE'):
        localization_params(Modes('false', 'camera'), scn(), EPUCK2)
