"""Scenarios end to end through the runner: its own master, team.launch, rosbag, report."""
import json
import os
import subprocess

import numpy as np
import pytest
import rosbag

from harness import ROOT

DATA = os.path.join(ROOT, 'tests', 'data')


def run_scenario(ros_env, scenario, out, timeout=900):
    return subprocess.run(['rosrun', 'formation_sim', 'run_scenario', scenario, '--out',
                           str(out), '--quiet'], env=ros_env.env, capture_output=True, text=True,
                          timeout=timeout)


def report(out):
    with open(os.path.join(str(out), 'report.json')) as f:
        return json.load(f)


AVOIDANCE = ['s3_1', 's3_2', 's3_3', 'e3_1']


@pytest.mark.parametrize('name', AVOIDANCE)
def test_avoidance_scenarios_meet_their_expectations(ros_env, tmp_path, name):
    res = run_scenario(ros_env, name, tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    rep = report(tmp_path)
    assert rep['passed'] and rep['contacts'] == 0
    assert rep['min_obstacle_clearance_m'] > 0.0          # never closer than Ro + Rr
    assert all(c['ok'] for c in rep['checks']) and len(rep['checks']) >= 3
    assert os.path.getsize(tmp_path / 'paths.png') > 10000


def test_s4_rhombus_holds_its_slots_and_records_the_bag(ros_env, tmp_path):
    res = run_scenario(ros_env, 's4_nominal', tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    rep = report(tmp_path)
    assert rep['leader_tracking_error_rms_m'] <= 0.005
    assert rep['slot_error_rms_m'] <= 0.01
    assert rep['min_inter_robot_distance_m'] > 0.9
    with rosbag.Bag(str(tmp_path / 'run.bag')) as bag:
        info = bag.get_type_and_topic_info().topics
    for r in ('robot0', 'robot1', 'robot2', 'robot3'):
        for t in ('ground_truth', 'pose', 'mobile_base/cmd_vel'):
            assert info['/%s/%s' % (r, t)].message_count > 1000, (r, t)
    for t in ('/team/heartbeat', '/team/leader_state', '/tf'):
        assert info[t].message_count > 1000, t
    assert info['/team/heartbeat'].msg_type == 'formation_control/Heartbeat'


def test_kill_and_launch_events_run_in_paused_time(ros_env, tmp_path):
    res = run_scenario(ros_env, os.path.join(DATA, 'kill_launch.yaml'), tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    beats = []
    gt = []
    with rosbag.Bag(str(tmp_path / 'run.bag')) as bag:
        for topic, msg, _ in bag.read_messages(['/team/heartbeat', '/robot3/ground_truth']):
            if topic == '/team/heartbeat' and msg.robot == 'robot3':
                beats.append(msg.header.stamp.to_sec())
            elif topic == '/robot3/ground_truth':
                gt.append((msg.header.stamp.to_sec(), msg.pose.pose.position.x))
    beats = np.array(beats)
    before = beats[beats <= 20.0]
    after = beats[beats > 20.0]
    # killed at t = 20 with time paused: its last heartbeat is within one period of 20 s
    assert 20.0 - before.max() <= 0.06
    # back at t = 40 (time held while it started): heartbeats again from 40 s on
    assert after.min() >= 40.0 - 1e-6 and after.min() <= 40.1
    # a killed robot stops where it is
    xs = [x for t, x in gt if 20.6 <= t <= 39.9]
    assert max(xs) - min(xs) < 1e-9
    assert report(tmp_path)['passed']


def test_bad_scenario_stops_before_anything_starts(ros_env, tmp_path):
    res = run_scenario(ros_env, os.path.join(DATA, 'bad_unknown_key.yaml'), tmp_path, timeout=60)
    assert res.returncode == 2
    assert 'bad_unknown_key.yaml' in res.stderr and 'colour' in res.stderr
    assert 'Fix:' in res.stderr
    assert not os.path.exists(tmp_path / 'logs')     # no master, no launch


def roles_in_bag(path):
    with rosbag.Bag(str(path)) as bag:
        return [(m.header.stamp.to_sec(), m.epoch, list(m.slots), list(m.standby))
                for _, m, _ in bag.read_messages(['/team/roles'])]


def test_s4_leader_failure_and_recovery(ros_env, tmp_path):
    """Thesis S4: the leader killed at t = 259 s is replaced by role 1 within 0.3 s; it comes
    back at 400 s as a new robot on role 3; nobody comes closer than 2 Rr."""
    res = run_scenario(ros_env, 's4_leader_failure', tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    rep = report(tmp_path)
    tables = roles_in_bag(tmp_path / 'run.bag')
    seq = [slots for _, _, slots, _ in tables]
    assert seq == [['robot0', 'robot1', 'robot2', 'robot3'],
                   ['robot1', 'robot2', 'robot3', ''],
                   ['robot1', 'robot2', 'robot3', 'robot0']]
    epochs = [e for _, e, _, _ in tables]
    assert epochs == sorted(set(epochs))
    latency = rep['detection_latency_s']['kill robot0 at 259']
    assert latency is not None and 0.0 < latency <= 0.3
    assert rep['min_inter_robot_distance_m'] >= 2 * 0.105
    assert rep['contacts'] == 0
    assert rep['reformation_time_s']['kill robot0 at 259'] is not None


def test_role_manager_restart_changes_no_role(ros_env, tmp_path):
    res = run_scenario(ros_env, os.path.join(DATA, 'manager_restart.yaml'), tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    tables = roles_in_bag(tmp_path / 'run.bag')
    assert len(tables) >= 2, 'the respawned role manager published its table'
    assert all(slots == ['robot0', 'robot1', 'robot2', 'robot3'] for _, _, slots, _ in tables)
    epochs = [e for _, e, _, _ in tables]
    assert epochs == sorted(epochs)
    with open(os.path.join(str(tmp_path), 'logs', 'team.log'), errors='replace') as f:
        assert f.read().count('role_manager: epoch') >= 2


def test_s3_4_periodic_leader_switch(ros_env, tmp_path):
    """S3-4: every 60 s role 1 takes the lead and the former leader goes last; the formation
    re-forms after each switch and nobody comes closer than 2 Rr."""
    res = run_scenario(ros_env, 's3_4', tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    tables = [t for t in roles_in_bag(tmp_path / 'run.bag') if t[0] < 179.0]   # (180 = end)
    assert [slots[0] for _, _, slots, _ in tables] == ['robot0', 'robot1', 'robot2']
    assert [round(t) for t, _, _, _ in tables] == [0, 60, 120]
    assert all(t[3] == [] for t in tables)
    assert report(tmp_path)['min_inter_robot_distance_m'] >= 0.21


S4_FAILURES = {
    # scenario: the role tables in order (thesis section 4.3, docs/thesis_model.md section 5)
    's4_fail_role1': [['robot0', 'robot1', 'robot2', 'robot3'],
                      ['robot0', 'robot2', 'robot3', '']],
    's4_fail_role2': [['robot0', 'robot1', 'robot2', 'robot3'],
                      ['robot0', 'robot1', 'robot3', '']],
    's4_fail_role3': [['robot0', 'robot1', 'robot2', 'robot3'],
                      ['robot0', 'robot1', 'robot2', '']],
    's4_fail_2_1_0': [['robot0', 'robot1', 'robot2', 'robot3'],
                      ['robot0', 'robot1', 'robot3', ''],
                      ['robot0', 'robot3', '', ''],
                      ['robot3', '', '', '']],
}


@pytest.mark.parametrize('name', sorted(S4_FAILURES))
def test_s4_failure_cases(ros_env, tmp_path, name):
    """Each failure case of the thesis's section 4.3: the role-table sequence, detection within
    0.3 s, the remaining followers re-formed within 15 s, nobody closer than 2 Rr."""
    res = run_scenario(ros_env, name, tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    tables = roles_in_bag(tmp_path / 'run.bag')
    assert [slots for _, _, slots, _ in tables] == S4_FAILURES[name]
    rep = report(tmp_path)
    for event, latency in rep['detection_latency_s'].items():
        assert latency is not None and 0.0 < latency <= 0.3, event
    for event, t in rep['reformation_time_s'].items():
        if not event.endswith('at 340'):          # (s4_fail_2_1_0: robot3 is alone then)
            assert t is not None and t <= 15.0, (event, t)
    assert rep['min_inter_robot_distance_m'] >= 2 * 0.105
    assert rep['contacts'] == 0 and rep['role_conflicts'] == []


@pytest.mark.parametrize('name,switch_times', [('s3_5', [0, 40, 80, 120]),
                                               ('e3_2', [0, 180, 360, 540])])
def test_periodic_switches_s3_5_and_e3_2(ros_env, tmp_path, name, switch_times):
    """S3-5 (4 robots, a line, every 40 s) and E3-2 (4 e-puck2, every lap): every robot leads
    in turn and nobody touches (the contact guard, safety.py, keeps the tight slots apart)."""
    res = run_scenario(ros_env, name, tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    scn_end = report(tmp_path)['duration_s']
    tables = [t for t in roles_in_bag(tmp_path / 'run.bag') if t[0] < scn_end - 1.0]
    assert [slots[0] for _, _, slots, _ in tables] == ['robot0', 'robot1', 'robot2', 'robot3']
    assert [round(t) for t, _, _, _ in tables] == switch_times
    rep = report(tmp_path)
    radius = 0.105 if name == 's3_5' else 0.035
    assert rep['min_inter_robot_distance_m'] >= 2 * radius
    assert rep['contacts'] == 0 and rep['role_conflicts'] == []


def test_standby_robot_steps_in(ros_env, tmp_path):
    res = run_scenario(ros_env, os.path.join(DATA, 'standby.yaml'), tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    tables = roles_in_bag(tmp_path / 'run.bag')
    assert [(slots, standby) for _, _, slots, standby in tables] == [
        (['robot0', 'robot1', 'robot2', 'robot3'], ['robot4']),
        (['robot0', 'robot2', 'robot3', 'robot4'], [])]
    rep = report(tmp_path)
    assert rep['contacts'] == 0 and rep['min_inter_robot_distance_m'] >= 0.21


def test_seeded_soak_10_minutes(ros_env, tmp_path):
    """Random failures and recoveries every 20-60 s for 600 s of simulated time (seed 7):
    no contact, never closer than 2 Rr, no role conflict, re-formed after every event."""
    soak = tmp_path / 'soak.yaml'
    subprocess.run(['rosrun', 'formation_sim', 'make_soak', '--seed', '7', '--duration',
                    '600', '--out', str(soak)], env=ros_env.env, check=True, timeout=60)
    res = run_scenario(ros_env, str(soak), tmp_path, timeout=1500)
    assert res.returncode == 0, res.stdout + res.stderr
    rep = report(tmp_path)
    kinds = [k.split()[0] for k in rep['reformation_time_s']]
    assert kinds.count('kill') >= 3 and kinds.count('launch') >= 2
    assert all(t is not None for t in rep['reformation_time_s'].values())
    assert rep['contacts'] == 0 and rep['role_conflicts'] == []
    assert rep['min_inter_robot_distance_m'] >= 0.21


def test_freeze_and_drop_localization_events(ros_env, tmp_path):
    res = run_scenario(ros_env, os.path.join(DATA, 'faults.yaml'), tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    gt, cmd, health = [], [], []
    with rosbag.Bag(str(tmp_path / 'run.bag')) as bag:
        for topic, msg, _ in bag.read_messages(['/robot2/ground_truth', '/robot2/mobile_base/cmd_vel',
                                                '/team/heartbeat']):
            if topic == '/robot2/ground_truth':
                gt.append((msg.header.stamp.to_sec(), msg.pose.pose.position.x,
                           msg.pose.pose.position.y))
            elif topic == '/team/heartbeat' and msg.robot == 'robot3':
                health.append((msg.header.stamp.to_sec(), msg.health))
            elif topic.endswith('cmd_vel'):
                cmd.append(msg.linear.x)
    frozen = [(x, y) for t, x, y in gt if t >= 20.05]
    assert max(abs(x - frozen[0][0]) + abs(y - frozen[0][1]) for x, y in frozen) < 1e-9
    assert max(cmd[-50:]) > 0.05                   # while its controller still drives it
    no_pose = [t for t, h in health if h != 0]
    assert no_pose and 30.4 <= min(no_pose) <= 30.7 and max(no_pose) <= 33.1, no_pose[:3]
    assert report(tmp_path)['contacts'] == 0
