"""check_bag (formation_sim.bagcheck, nodes/check_bag) on real bags, without ROS: a bag of
bags/ checked and summarised; without ground truth it measures the poses and says so; bad
input (not a bag, a bag without the team's topics, no scenario) is refused naming the fix."""
import json
import os
import subprocess
import sys

import pytest

from formation_sim import bagcheck
from formation_sim.bagio import BagError, stamp, topics

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
S4 = os.path.join(ROOT, 'bags', 's4_leader_failure.bag')
SMALL_KILL = os.path.join(ROOT, 'tests', 'data', 'small_kill.bag')      # no /run/scenario
SMALL_KILL_YAML = os.path.join(ROOT, 'tests', 'data', 'small_kill.yaml')
NODE = os.path.join(ROOT, 'catkin_ws', 'src', 'formation_sim', 'nodes', 'check_bag')
PLOTS = ('paths.png', 'errors_inputs.png', 'roles.png', 'min_distance.png')


def write_filtered(src, dst, keep):
    """A copy of bag ``src`` with only the topics for which ``keep(topic)`` is true, written
    with rosbags (a real bag file, as `rosbag filter` writes it)."""
    from pathlib import Path
    from rosbags.highlevel import AnyReader
    from rosbags.rosbag1 import Writer
    with AnyReader([Path(src)]) as reader, Writer(Path(dst)) as writer:
        conns = {}
        for c in reader.connections:
            if keep(c.topic):
                conns[c.id] = writer.add_connection(c.topic, c.msgtype, msgdef=c.msgdef.data,
                                                    md5sum=c.digest)
        for c, t, raw in reader.messages([c for c in reader.connections if c.id in conns]):
            writer.write(conns[c.id], t, raw)


@pytest.fixture(scope='module')
def s4_checked(tmp_path_factory):
    out = tmp_path_factory.mktemp('s4')
    return bagcheck.check(S4, out=str(out)), out


def test_a_bag_of_bags_is_checked_and_summarised_with_the_runners_plots(s4_checked):
    checked, out = s4_checked
    rep = checked.report
    assert rep['positions_from'] == 'ground_truth' and rep['passed']
    assert 'positions from ground_truth (simulator)' in checked.lines
    # S4 shortened: robot0 (the leader) dropped once, detected within the scenario's bound
    (what, latency), = rep['detection_latency_s'].items()
    assert what.startswith('robot0 dropped at 60.') and 0 < latency <= 0.3
    assert [c['roles'] for c in rep['role_changes']] == [
        ['robot0', 'robot1', 'robot2', 'robot3'], ['robot1', 'robot2', 'robot3', ''],
        ['robot1', 'robot2', 'robot3', 'robot0']]
    assert 0.23 <= rep['min_inter_robot_distance_m'] < 0.5
    assert all(g['count'] == 0 for g in rep['localization_gaps'].values())
    assert any('re-formed' in c['check'] and c['ok'] for c in rep['checks'])
    assert any(line.startswith('switches per minute with a role') for line in checked.lines)
    assert any(line.startswith('longest reverse drive further than 0.5 m') for line in
               checked.lines)
    assert sorted(rep['switches']) == ['robot0', 'robot1', 'robot2', 'robot3']
    with open(out / 'check_bag.json') as f:
        assert json.load(f)['scenario'] == 's4_leader_failure_short'
    for p in PLOTS:
        assert os.path.getsize(out / p) > 10000, p


def test_without_ground_truth_the_poses_are_measured_and_it_says_so(tmp_path, s4_checked):
    bag = str(tmp_path / 'no_gt.bag')
    write_filtered(S4, bag, lambda t: not t.endswith('/ground_truth') and t != '/sim/truth')
    assert not any(t.endswith('/ground_truth') or t == '/sim/truth' for t in topics(bag))
    checked = bagcheck.check(bag)
    assert checked.report['positions_from'] == 'pose'
    assert any("the localization's pose topics" in line for line in checked.lines)
    # ideal localization: the poses are the ground truth, so the figures agree
    gt = s4_checked[0].report
    assert checked.report['slot_error_max_m'] == pytest.approx(gt['slot_error_max_m'], abs=1e-3)
    assert checked.report['detection_latency_s'] == gt['detection_latency_s']


def test_a_gap_in_localization_is_found(tmp_path):
    bag = str(tmp_path / 'gap.bag')
    from pathlib import Path
    from rosbags.highlevel import AnyReader
    from rosbags.rosbag1 import Writer
    with AnyReader([Path(S4)]) as reader, Writer(Path(bag)) as writer:
        conns = {c.id: writer.add_connection(c.topic, c.msgtype, msgdef=c.msgdef.data,
                                             md5sum=c.digest) for c in reader.connections}
        for c, t, raw in reader.messages():
            msg = reader.deserialize(raw, c.msgtype) if c.topic == '/robot2/pose' else None
            if msg is not None and 30.0 <= stamp(msg.header.stamp) < 32.0:
                continue        # robot2's localization lost for 2 s
            writer.write(conns[c.id], t, raw)
    rep = bagcheck.check(bag).report
    g = rep['localization_gaps']['robot2']
    assert g['count'] == 1 and g['longest_s'] == pytest.approx(2.0, abs=0.05)
    assert g['longest'][0]['t'] == pytest.approx(30.0, abs=0.05)
    assert rep['localization_gaps']['robot1']['count'] == 0


def test_a_bag_without_scenario_needs_one_given(tmp_path):
    with pytest.raises(BagError, match=r'does not say which scenario.*Fix: give it.*SCENARIO='):
        bagcheck.check(SMALL_KILL)
    rep = bagcheck.check(SMALL_KILL, scenario=SMALL_KILL_YAML).report
    assert rep['scenario'] == 'small_kill' and rep['passed']


def run_node(*args):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    return subprocess.run([sys.executable, NODE] + list(args), capture_output=True, text=True,
                          timeout=300, cwd=ROOT, env=env)


def test_not_a_bag_is_refused_with_the_fix(tmp_path):
    junk = tmp_path / 'notes.bag'
    junk.write_text('not a bag\n')
    res = run_node(str(junk))
    assert res.returncode == 2
    assert 'notes.bag: not a readable ROS 1 bag' in res.stderr and 'Fix:' in res.stderr
    res = run_node(str(tmp_path / 'missing.bag'))
    assert res.returncode == 2 and 'no such file. Fix:' in res.stderr


def test_a_bag_without_the_team_topics_is_refused_with_the_fix(tmp_path):
    bag = str(tmp_path / 'other.bag')
    write_filtered(S4, bag, lambda t: t == '/sim/stats' or t == '/run/scenario')
    res = run_node(bag)
    assert res.returncode == 2, res.stdout + res.stderr
    assert 'not a recorded run of the team: it has no /team/roles, /team/heartbeat' in res.stderr
    assert 'Fix: record' in res.stderr


def test_the_node_prints_the_summary_and_exits_0(tmp_path):
    res = run_node(S4, '--out', str(tmp_path))
    assert res.returncode == 0, res.stdout + res.stderr
    assert 'check_bag: every check holds' in res.stdout
    assert 'detection latency, robot0 dropped at 60.' in res.stdout
    assert os.path.exists(tmp_path / 'check_bag.json')
