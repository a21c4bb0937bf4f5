"""Scenario files: every packaged one loads; bad input names the file, the key and the fix."""
import glob
import math
import os

import pytest
import yaml

from formation_control import scenario as sc
from formation_control import team

GOOD = {'name': 'x', 'robots': ['robot0', 'robot1'], 'formation': 'rhombus',
        'trajectory': {'type': 'circle', 'center': [0, 0], 'radius': 4.0, 'period': 180},
        'duration': 10}


@pytest.mark.parametrize('path', sorted(glob.glob(os.path.join(sc.SCENARIO_DIR, '*.yaml'))))
def test_packaged_scenarios_load(path):
    s = sc.load(path)
    assert s.name == os.path.basename(path)[:-5]
    for r in s.robots:
        assert all(math.isfinite(v) for v in s.initial_pose(r))


def test_default_initial_poses_are_on_the_slots():
    s = sc.parse(dict(GOOD, robots=['a', 'b', 'c', 'd']))
    x0, y0, th0 = s.initial_pose('a')
    assert (x0, y0) == pytest.approx((4.0, 0.0)) and th0 == pytest.approx(math.pi / 2)
    for name, slot in zip('bcd', s.slots):
        x, y, _ = s.initial_pose(name)
        assert math.hypot(x - x0, y - y0) == pytest.approx(slot.l)
        assert math.atan2(y - y0, x - x0) == pytest.approx(
            math.atan2(math.sin(slot.phi + th0), math.cos(slot.phi + th0)))


@pytest.mark.parametrize('change,words', [
    ({'colour': 'red'}, ['colour', 'unknown key']),
    ({'robots': ['robot0', 'robot0']}, ['robots', 'duplicate robot']),
    ({'duration': None}, ['duration']),
    ({'formation': 'hexagon'}, ['formation', 'unknown formation']),
    ({'formation': {'slots': [{'l': 0.1, 'phi_deg': 0}]}}, ['formation.slots', 'closer than']),
    ({'formation': {'slots': [{'l': 1.0}]}}, ['formation.slots[0]', 'phi_deg']),
    ({'events': [{'t': 5, 'kill': 'robot7'}]}, ['events[0].kill', 'unknown robot']),
    ({'events': [{'t': 5, 'explode': 'robot0'}]}, ['events[0]', 'explode']),
    ({'trajectory': {'type': 'spiral'}}, ['trajectory']),
    ({'profile': 'tank'}, ['profile', 'unknown robot profile']),
    ({'mode': 'chaos'}, ['mode']),
    ({'sim': {'warp': 9}}, ['sim.warp', 'unknown key']),
    ({'controller': {'approach_share': 1.5}},
     ['controller.approach_share', 'a share of the top speed, got 1.5', '(0, 1]']),
    ({'controller': {'approach_share': 'fast'}}, ['controller.approach_share', 'number']),
    # every controller value is checked at load, not by a controller node that dies at start
    ({'controller': {'eps': 'fast'}}, ['controller.eps', "expected a number, got 'fast'"]),
    ({'controller': {'eps': 0}}, ['controller.eps', 'must be > 0, got 0', 'leave eps out']),
    ({'controller': {'b': -1}}, ['controller.b', 'must be > 0, got -1']),
    ({'controller': {'v_avoid': float('nan')}}, ['controller.v_avoid', 'expected a number']),
    ({'controller': {'heartbeat_rate': 0}}, ['controller.heartbeat_rate', 'must be > 0']),
    ({'controller': {'approach': -0.1}}, ['controller.approach', 'must be >= 0, got -0.1']),
    ({'controller': {'stop_gap': -0.01}}, ['controller.stop_gap', 'must be >= 0']),
    ({'controller': {'literal_avoidance': 1}},
     ['controller.literal_avoidance', 'expected true or false, got 1']),
    ({'controller': {'delta': 0.05, 'eps_c': 0.1}},
     ['controller:', 'eq. 3.19 needs eps_c < delta, got eps_c = 0.1, delta = 0.05']),
    ({'role_manager': {'failure_timeout': 'long'}},
     ['role_manager.failure_timeout', "expected a number, got 'long'"]),
    ({'role_manager': {'failure_timeout': 0}}, ['role_manager.failure_timeout', 'must be > 0']),
    ({'expect': [{'t': 3, 'roles': ['robot9']}]}, ['expect[0].roles', 'robot9']),
    ({'expect': [{'detected_within': 0.3}]}, ['expect[0]', 'detected_within needs after']),
    ({'expect': [{'after': 5, 'detected_within': 0.3}]}, ['expect[0]', 'no kill event at t = 5']),
    ({'events': [{'t': 5, 'kill': 'robot1'}], 'expect': [{'after': 5, 'joined_within': 1}]},
     ['expect[0]', 'no launch event at t = 5']),
    ({'expect': [{'after': 5, 'tolerance': 0.1}]}, ['expect[0].tolerance', 'reformed_within']),
    ({'expect': [{'after': 5, 'reformed_within': 9, 'tolerance': 0}]},
     ['expect[0].tolerance', '> 0']),
    ({'expect': [{'always': {'min_distance': 'generic'}}]},
     ['expect[0].always.min_distance', 'min_distance: profile', '0.23 m']),
    ({'expect': [{'after': 300, 'max_switches_per_min': -1}]},
     ['expect[0].max_switches_per_min', 'must be >= 0', 'got -1', 'max_switches_per_min: 2']),
    ({'expect': [{'max_switches_per_min': 'often'}]},
     ['expect[0].max_switches_per_min', "expected a number of switches per minute, got 'often'"]),
    ({'expect': [{'max_switches_per_min': True}]},
     ['expect[0].max_switches_per_min', 'expected a number', 'got True']),
    ({'expect': [{'robot': 'robot7', 'max_switches_per_min': 2}]},
     ['expect[0].robot', "unknown robot 'robot7'", 'robot0']),
    ({'expect': [{'after': 300, 'until': 'end', 'max_switches_per_min': 2}]},
     ['expect[0].until', 'expected a number']),
    ({'expect': [{'always': {'max_reverse': -2}}]},
     ['expect[0].always.max_reverse', 'must be >= 0 seconds', 'reverse_distance (0.5 m for '
      'generic)', 'always: {max_reverse: 2}']),
    ({'expect': [{'always': {'max_reverse': '2 s'}}]},
     ['expect[0].always.max_reverse', "expected a number of seconds, got '2 s'"]),
    ({'expect': [{'always': {'max_reversing': 2}}]},
     ['expect[0].always.max_reversing', 'unknown key', 'max_reverse']),
    ({'expect': [{'after': 300}]}, ['expect[0]', 'nothing to check', 'max_switches_per_min']),
])
def test_bad_scenarios_name_the_key_and_the_fix(tmp_path, change, words):
    data = dict(GOOD, **change)
    if change.get('duration', 1) is None:
        del data['duration']
    p = tmp_path / 'bad.yaml'
    p.write_text(yaml.safe_dump(data))
    with pytest.raises(sc.ScenarioError) as e:
        sc.load(str(p))
    msg = str(e.value)
    assert str(p) in msg and 'Fix:' in msg
    for w in words:
        assert w in msg


def test_failure_checks_and_the_profiles_distance_bound():
    s = sc.parse(dict(GOOD, events=[{'t': 5, 'kill': 'robot1'}, {'t': 9, 'launch': 'robot1'}],
                      expect=[{'after': 5, 'detected_within': 0.3},
                              {'after': 9, 'joined_within': 1},
                              {'after': 3, 'robot': 'robot0', 'detected_within': 0.3},
                              {'after': 5, 'reformed_within': 9, 'tolerance': 0.1},
                              {'always': {'min_distance': 'profile'}}]))
    assert s.expect[-1] == {'always': {'min_distance': pytest.approx(0.23)}}    # 2 Rr + 2 cm
    e = sc.parse(dict(GOOD, profile='epuck2', formation={'slots': [{'l': 0.15, 'phi_deg': 180}]},
                      expect=[{'always': {'min_distance': 'profile'}}]))
    assert e.expect[0]['always']['min_distance'] == pytest.approx(0.08)         # 2 Rr + 1 cm


def test_chattering_and_reverse_checks_parse():
    s = sc.parse(dict(GOOD, expect=[{'after': 300, 'until': 480, 'max_switches_per_min': 2},
                                    {'robot': 'robot1', 'max_switches_per_min': 0},
                                    {'always': {'max_reverse': 2, 'min_distance': 'profile'}}]))
    assert s.expect == [{'after': 300, 'until': 480, 'max_switches_per_min': 2.0},
                        {'robot': 'robot1', 'max_switches_per_min': 0.0},
                        {'always': {'max_reverse': 2.0, 'min_distance': pytest.approx(0.23)}}]
    e = sc.parse(dict(GOOD, profile='epuck2', formation={'slots': [{'l': 0.15, 'phi_deg': 180}]},
                      expect=[{'always': {'max_reverse': 0}}]), source='e.yaml')
    assert e.expect == [{'always': {'max_reverse': 0.0}}]
    with pytest.raises(sc.ScenarioError, match=r'reverse_distance \(0.1 m for epuck2\)'):
        sc.parse(dict(GOOD, profile='epuck2', formation={'slots': [{'l': 0.15, 'phi_deg': 180}]},
                      expect=[{'always': {'max_reverse': -1}}]))


def test_unknown_scenario_name_lists_the_packaged_ones():
    with pytest.raises(sc.ScenarioError, match='s4_nominal'):
        sc.load('no_such_scenario')


def test_robot_count_override():
    s = team.with_robot_count(sc.load('s4_nominal'), 6)
    assert s.robots == ['robot%d' % i for i in range(6)]
    assert len({tuple(round(v, 6) for v in s.initial_pose(r)[:2]) for r in s.robots}) == 6


# -- the link and localization faults -----------------------------------------------------------
THREE = dict(GOOD, robots=['robot0', 'robot1', 'robot2'])


@pytest.mark.parametrize('kind', ['cut_link', 'drop_localization'])
def test_a_robot_fault_for_a_duration_parses(kind):
    s = sc.parse(dict(THREE, events=[{'t': 60, kind: {'robot': 'robot2', 'for': 3}},
                                     {'t': 5, 'kill': 'robot0'}]))
    assert [(e.t, e.kind) for e in s.events] == [(5.0, 'kill'), (60.0, kind)]   # in time order
    assert s.events[1].target == {'robot': 'robot2', 'for': 3}


@pytest.mark.parametrize('kind', ['cut_link', 'drop_localization'])
@pytest.mark.parametrize('target, words', [
    ({'robot': 'robot2'}, ["events[0].%s", "missing field 'for'"]),
    ({'robot': 'robot2', 'for': -3}, ['events[0].%s.for', 'must be > 0, got -3']),
    ({'robot': 'robot2', 'for': 0}, ['events[0].%s.for', 'must be > 0, got 0']),
    ({'robot': 'robot2', 'for': 'long'}, ['events[0].%s.for', "expected a number, got 'long'"]),
    ({'robot': 'robot7', 'for': 3}, ['events[0].%s', "unknown robot 'robot7'", 'robot2']),
    ({'for': 3}, ['events[0].%s', "missing field 'robot'"]),
    ({'robot': 'robot2', 'for': 3, 'until': 9}, ['events[0].%s.until', 'unknown key']),
    ('robot2', ['events[0].%s', 'expected a mapping']),
])
def test_a_bad_robot_fault_is_refused_naming_the_key(kind, target, words):
    with pytest.raises(sc.ScenarioError) as e:
        sc.parse(dict(THREE, events=[{'t': 60, kind: target}]), source='f.yaml')
    msg = str(e.value)
    assert msg.startswith('f.yaml: ') and 'Fix: ' in msg
    for w in words:
        assert (w % kind if '%s' in w else w) in msg
