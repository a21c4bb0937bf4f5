"""The runner's small bag (``--bag-topics minimal --bag-compression bz2``) through its own
master and team.launch, then read back without ROS: check_bag on it (``make check-bag``) and
the replay of its controllers and role manager (formation_sim.replay), as tests/unit/
test_replay.py does on bags/."""
import json
import os
import subprocess

import pytest
import rosbag

from formation_control import scenario as scenario_mod
from formation_sim import replay
from formation_sim.recording import SCENARIO_TOPIC
from harness import ROOT

DATA = os.path.join(ROOT, 'tests', 'data')
SMALL_KILL = os.path.join(DATA, 'small_kill.yaml')     # 3 robots, robot1 killed at 12 s, 24 s
TOL = 1e-6          # [m/s], [rad/s] as tests/unit/test_replay.py


def test_minimal_compressed_bag_is_checked_and_replayed(ros_env, tmp_path):
    out = tmp_path / 'run'
    res = subprocess.run(['rosrun', 'formation_sim', 'run_scenario', SMALL_KILL, '--out',
                          str(out), '--quiet', '--no-plots', '--bag-topics', 'minimal',
                          '--bag-compression', 'bz2', '--speedup', '2'], env=ros_env.env,
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    bag = out / 'run.bag'
    assert not os.path.exists(out / 'run.orig.bag')
    with rosbag.Bag(str(bag)) as b:
        info = b.get_type_and_topic_info()
        compression = b.get_compression_info().compression
    scn = scenario_mod.load(SMALL_KILL)
    # what the report, check_bag and the replay read, no /tf, no /rosout (/sim/contacts: none)
    want = {'/team/roles', '/team/heartbeat', '/team/leader_state', '/sim/stats', '/sim/truth',
            SCENARIO_TOPIC} | {'/%s/%s' % (r, t) for r in scn.robots for t in (
                'ground_truth', 'pose', 'mobile_base/cmd_vel', 'controller/state',
                'driver/status')}
    assert set(info.topics) == want, set(info.topics) ^ want
    assert compression == 'bz2'
    with open(out / 'report.json') as f:
        runner_report = json.load(f)
    assert runner_report['passed']

    # check_bag on it: the scenario from the bag, the runner's figures
    res = subprocess.run(['make', '-s', 'check-bag', 'BAG=%s' % bag, 'OUT=%s' % (tmp_path / 'c')],
                         cwd=ROOT, env=ros_env.env, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    assert 'scenario small_kill' in res.stdout and 'positions from ground_truth' in res.stdout
    with open(tmp_path / 'c' / 'check_bag.json') as f:
        rep = json.load(f)
    assert rep['role_changes'] == runner_report['role_changes']
    assert rep['slot_error_max_m'] == runner_report['slot_error_max_m']
    assert list(rep['detection_latency_s'].values()) == pytest.approx(list(
        runner_report['detection_latency_s'].values()), abs=1e-6)

    # the replay reproduces every recorded command and the role tables
    rec = replay.load(str(bag), scn.robots)
    for robot in scn.robots:
        ticks = replay.replay_controller(rec, scn, robot)
        bad, n = replay.compare_states(rec, robot, ticks, TOL)
        assert n > 300 and not bad, (robot, len(bad), n, bad[:3])
        assert not replay.compare_cmd_vel(rec, robot, ticks, TOL)[0], robot
    got = replay.replay_role_manager(rec, scn)
    assert [t.key() for t in got] == [t.key() for t in replay.recorded_tables(rec)]
