"""Scenarios end to end through the runner: its own master, team.launch, rosbag, report."""
import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest
import rosbag
import yaml

from harness import ROOT

DATA = os.path.join(ROOT, 'tests', 'data')


def run_scenario(ros_env, scenario, out, timeout=900, sim='true', localization='', plots=False):
    """``rosrun formation_sim run_scenario``; without the plots unless asked (``plots``): the
    tests read the report and the bag, and the plots cost about 2 s of CPU a run."""
    return subprocess.run(['rosrun', 'formation_sim', 'run_scenario', scenario, '--out',
                           str(out), '--quiet', '--sim', sim, '--localization', localization]
                          + ([] if plots else ['--no-plots']),
                          env=ros_env.env, capture_output=True, text=True, timeout=timeout)


def lap_earlier(name, folder):
    """The packaged scenario ``name`` with every instant from its trajectory's first period P
    on (events, expectations, duration) P earlier, written to folder/NAME.yaml; returns its
    path. On a periodic trajectory (the S4 and E4 circles, P = 180 s) the failures then happen
    at the same points of it, to a team as settled (each file checks its slots to 1 mm from
    t = 60 s), in 180 s less simulated time: a failure at t = 259 s comes at t = 79 s. The
    thesis's own times run in ``make scenarios``."""
    from formation_control import scenario as scenario_mod
    scn = scenario_mod.load(name)
    with open(scn.source) as f:
        data = yaml.safe_load(f)
    lap = data['trajectory']['period']
    # every instant of the file, as (mapping, key)
    instants = [(e, 't') for e in data['events']] + [(data, 'duration')] + [
        (x, k) for x in data.get('expect', []) for k in ('t', 'after', 'until') if k in x]
    kept = [d[k] for d, k in instants if d[k] < lap]
    moved = [d[k] - lap for d, k in instants if d[k] >= lap]
    assert moved and (not kept or max(kept) < min(moved)), (name, kept, moved)
    for d, k in instants:
        if d[k] >= lap:
            d[k] -= lap
    path = os.path.join(str(folder), os.path.basename(scn.source))
    with open(path, 'w') as f:
        yaml.safe_dump(data, f, sort_keys=False)
    return path


def test_lap_earlier_moves_every_instant_of_the_second_lap_on(tmp_path):
    with open(lap_earlier('s4_fail_2_1_0', tmp_path)) as f:
        data = yaml.safe_load(f)
    assert [e['t'] for e in data['events']] == [79, 120, 160] and data['duration'] == 200
    windows = [(x.get('t'), x.get('after'), x.get('until')) for x in data['expect']]
    assert windows[:4] == [(78, None, None), (80, None, None), (121, None, None),
                           (161, None, None)]
    assert (None, 180, 200) in windows and (None, 79, None) in windows


def report(out):
    with open(os.path.join(str(out), 'report.json')) as f:
        return json.load(f)


# Goals of issue 14 the team does not meet yet (README "Re-formation"): the scenario file keeps
# the goal and the run reports it failed; the test lets exactly these checks fail (a pattern of
# the check's text, its figure captured), and only while the figure stays within the ceiling,
# a little above what the runs measure (it was E4's bound before issue 14, 60 s, which let a
# fourfold regression pass). Nothing else may fail.
FALLS_SHORT = {
    # name: [(pattern, ceiling [s])]                                  measured, goal
    # (run one lap earlier in the suite: lap_earlier)
    'e4_fail_role1': [(r're-formed \(within 0.01 m\) ([\d.]+) s after t=79 ', 15)],       # 12.7, 10
}


def tolerated(name, check):
    """Whether the failed ``check`` of scenario ``name`` is one of FALLS_SHORT within its
    ceiling."""
    for pattern, ceiling in FALLS_SHORT.get(name, ()):
        m = re.match(pattern, check)
        if m and float(m.group(1)) <= ceiling:
            return True
    return False


def assert_verdicts(res, out, name):
    """The run finished with its report, and every check passed but those of FALLS_SHORT
    (``name``: the scenario's, or its file's path)."""
    name = os.path.basename(name)[:-len('.yaml')] if name.endswith('.yaml') else name
    assert os.path.exists(os.path.join(str(out), 'report.json')), res.stdout + res.stderr
    failed = [c['check'] for c in report(out)['checks'] if not c['ok']]
    unexpected = [c for c in failed if not tolerated(name, c)]
    assert not unexpected, (unexpected, res.stdout[-3000:] + res.stderr[-3000:])
    assert res.returncode == (1 if failed else 0), res.stdout + res.stderr


GENERIC_MIN, EPUCK_MIN = 0.23, 0.08     # [m] the profiles' bounds: 2 Rr + 2 cm, 2 Rr + 1 cm
# the smallest obstacle clearance d - Ro - Rr each avoidance case must keep (runs: 0.10 m and
# 0.052 m)
AVOIDANCE = {'s3_1': 0.09, 's3_2': 0.09, 's3_3': 0.09, 'e3_1': 0.05}


@pytest.mark.parametrize('name', sorted(AVOIDANCE))
def test_avoidance_scenarios_meet_their_expectations(ros_env, tmp_path, name):
    res = run_scenario(ros_env, name, tmp_path, plots=True)
    assert res.returncode == 0, res.stdout + res.stderr
    rep = report(tmp_path)
    assert rep['passed'] and rep['contacts'] == 0
    assert rep['min_obstacle_clearance_m'] >= AVOIDANCE[name]
    assert all(c['ok'] for c in rep['checks']) and len(rep['checks']) >= 3
    assert os.path.getsize(tmp_path / 'paths.png') > 10000


LEADER_RMS, SLOT_RMS = 2e-6, 1e-6    # [m] S4 nominal after 60 s (runs: 0.54 um, 0.14 um)


def test_s4_rhombus_holds_its_slots_and_records_the_bag(ros_env, tmp_path):
    res = run_scenario(ros_env, 's4_nominal', tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    assert not list(tmp_path.glob('*.png')), 'plots from a run with --no-plots'
    rep = report(tmp_path)
    assert rep['leader_tracking_error_rms_m'] <= LEADER_RMS
    assert rep['slot_error_rms_m'] <= SLOT_RMS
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
    # a killed robot stops where it is, at once (its controller's stop on shutdown, applied
    # before time runs on), not when the watchdog stops it 0.5 s later
    xs = [x for t, x in gt if 20.0 <= t <= 39.9]
    assert max(xs) - min(xs) < 1e-9
    assert report(tmp_path)['passed']


@pytest.mark.parametrize('name,key', [('bad_unknown_key.yaml', 'colour'),
                                      ('bad_gains.yaml', "controller.eps: expected a number"),
                                      ('bad_sim.yaml', 'sim.physics_rate: must be positive')])
def test_bad_scenario_stops_before_anything_starts(ros_env, tmp_path, name, key):
    res = run_scenario(ros_env, os.path.join(DATA, name), tmp_path, timeout=60)
    assert res.returncode == 2, res.stdout + res.stderr
    assert name in res.stderr and key in res.stderr, res.stderr
    assert 'Fix:' in res.stderr
    assert not os.path.exists(tmp_path / 'logs')     # no master, no launch


def roles_in_bag(path):
    with rosbag.Bag(str(path)) as bag:
        return [(m.header.stamp.to_sec(), m.epoch, list(m.slots), list(m.standby))
                for _, m, _ in bag.read_messages(['/team/roles'])]


@pytest.fixture(scope='module')
def s4_leader_failure(ros_env, tmp_path_factory):
    """One run of s4_leader_failure one lap earlier (``lap_earlier``: the leader killed at
    t = 79 s, back at 220 s, 300 s in all) on the idle machine, shared by the S4 test and the
    reproduction test, which runs the same file again: (runner result, output folder, the
    file)."""
    out = tmp_path_factory.mktemp('s4_leader_failure')
    path = lap_earlier('s4_leader_failure', out)
    return run_scenario(ros_env, path, out), out, path


@pytest.mark.xdist_group('s4_leader_failure')     # one worker runs the shared run once
def test_s4_leader_failure_and_recovery(s4_leader_failure):
    """Thesis S4 (one lap earlier): the leader killed at t = 79 s (259 s in the thesis) is
    replaced by role 1 within 0.3 s, which then drives onto the reference; the failed leader
    comes back at 220 s (400 s) as a new robot on role 3 and the team re-forms with it; nobody
    comes closer than 2 Rr + 2 cm."""
    res, out, _ = s4_leader_failure
    assert_verdicts(res, out, 's4_leader_failure')
    rep = report(out)
    tables = roles_in_bag(out / 'run.bag')
    seq = [slots for _, _, slots, _ in tables]
    assert seq == FAILURE_TABLES['leader_failure']
    epochs = [e for _, e, _, _ in tables]
    assert epochs == sorted(set(epochs))
    latency = rep['detection_latency_s']['kill robot0 at 79']
    assert latency is not None and 0.0 < latency <= 0.3
    assert rep['min_inter_robot_distance_m'] >= GENERIC_MIN
    assert rep['contacts'] == 0
    assert rep['reformation_time_s']['kill robot0 at 79'] <= 15.0
    assert rep['join_time_s']['launch robot0 at 220'] <= 1.0
    assert rep['reformation_time_s']['launch robot0 at 220'] <= 70.0
    tracking = [c for c in rep['checks'] if c['check'].startswith('max tracking error of robot1')]
    assert len(tracking) == 1 and tracking[0]['ok']
    # the failed leader stops where it is at t = 79 (thesis section 4.3) in every run: a stop
    # lost to a race let it coast on for the watchdog's 0.5 s, 7 cm, and moved every figure after
    with rosbag.Bag(str(out / 'run.bag')) as bag:
        xy = [(m.pose.pose.position.x, m.pose.pose.position.y) for _, m, _ in bag.read_messages(
            ['/robot0/ground_truth']) if 79.0 <= m.header.stamp.to_sec() <= 219.9]
    assert len(xy) > 1000 and np.ptp(np.array(xy), axis=0).max() < 1e-9


def burn_cpus(n):
    """``n`` processes that keep a core busy each (the load of a busy machine); kill them."""
    return [subprocess.Popen([sys.executable, '-c', 'while True: pass']) for _ in range(n)]


def figures(out):
    """What a run must reproduce: every check's verdict and text, the role tables (stamp,
    epoch, slots, standby), detection latencies, re-formation times, the minimum distance."""
    rep = report(out)
    return ([(c['ok'], c['check']) for c in rep['checks']], roles_in_bag(out / 'run.bag'),
            rep['detection_latency_s'], rep['reformation_time_s'],
            rep['min_inter_robot_distance_m'])


@pytest.mark.xdist_group('s4_leader_failure')
def test_s4_leader_failure_reproduces_on_a_loaded_machine(ros_env, tmp_path, s4_leader_failure):
    """The tick order (README "Tick order"): s4_leader_failure (one lap earlier) on the idle
    machine and with two CPU burners running gives the same verdicts, role tables and
    detection latencies, re-formation times within 0.1 s and the minimum distance within 1 mm."""
    res, idle, path = s4_leader_failure
    assert_verdicts(res, idle, 's4_leader_failure')
    runs = [figures(idle)]
    burners = burn_cpus(2)
    try:
        res = run_scenario(ros_env, path, tmp_path)
    finally:
        for b in burners:
            b.kill()
            b.wait()
    assert_verdicts(res, tmp_path, 's4_leader_failure')
    runs.append(figures(tmp_path))
    (checks0, tables0, detect0, reform0, dmin0), (checks1, tables1, detect1, reform1, dmin1) = runs
    # the verdicts and what they are about; their measured figures are compared below (the
    # join time is not: the runner takes the relaunched robot back in wall-clock steps)
    def verdicts(checks):     # (and without the share of ground truth or states the bag kept)
        return [(ok, re.sub(r'\d+\.\d+(e-?\d+)?', '#',
                            re.split(r'; (ground truth|controller states) recorded', text)[0]))
                for ok, text in checks]
    assert verdicts(checks0) == verdicts(checks1)
    assert tables0 == tables1
    assert detect0 == detect1
    assert reform0.keys() == reform1.keys()
    assert all(abs(reform0[k] - reform1[k]) <= 0.1 for k in reform0), (reform0, reform1)
    assert abs(dmin0 - dmin1) <= 0.001, (dmin0, dmin1)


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


def run_failure_case(ros_env, out, name, role_tables, sim='true', localization=''):
    """Run a failure case: it passes, publishes exactly ``role_tables`` (slots, in order) and
    every failure is detected within 0.3 s; returns its report."""
    res = run_scenario(ros_env, name, out, sim=sim, localization=localization)
    assert_verdicts(res, out, name)
    assert [slots for _, _, slots, _ in roles_in_bag(out / 'run.bag')] == role_tables
    rep = report(out)
    for event, latency in rep['detection_latency_s'].items():
        assert latency is not None and 0.0 < latency <= 0.3, event
    return rep


# the role tables in order of each failure case, S4 and E4 alike (thesis section 4.3,
# docs/thesis_model.md section 5)
FAILURE_TABLES = {
    'leader_failure': [['robot0', 'robot1', 'robot2', 'robot3'],
                       ['robot1', 'robot2', 'robot3', ''],
                       ['robot1', 'robot2', 'robot3', 'robot0']],
    'fail_role1': [['robot0', 'robot1', 'robot2', 'robot3'],
                   ['robot0', 'robot2', 'robot3', '']],
    'fail_role2': [['robot0', 'robot1', 'robot2', 'robot3'],
                   ['robot0', 'robot1', 'robot3', '']],
    'fail_role3': [['robot0', 'robot1', 'robot2', 'robot3'],
                   ['robot0', 'robot1', 'robot2', '']],
    'fail_2_1_0': [['robot0', 'robot1', 'robot2', 'robot3'],
                   ['robot0', 'robot1', 'robot3', ''],
                   ['robot0', 'robot3', '', ''],
                   ['robot3', '', '', '']],
}
# (s4_leader_failure: its own tests above)
S4_FAILURES = {'s4_' + k: v for k, v in FAILURE_TABLES.items() if k != 'leader_failure'}


@pytest.mark.parametrize('name', sorted(S4_FAILURES))
def test_s4_failure_cases(ros_env, tmp_path, name):
    """Each failure case of the thesis's section 4.3, one lap earlier (``lap_earlier``): the
    role-table sequence, detection within 0.3 s, the remaining followers re-formed within 15 s,
    nobody closer than 2 Rr + 2 cm."""
    rep = run_failure_case(ros_env, tmp_path, lap_earlier(name, tmp_path), S4_FAILURES[name])
    for event, t in rep['reformation_time_s'].items():
        if not event.endswith('at 160'):          # (s4_fail_2_1_0: robot3 is alone then)
            assert t is not None and t <= 15.0, (event, t)
    assert rep['min_inter_robot_distance_m'] >= GENERIC_MIN
    assert rep['contacts'] == 0 and rep['role_conflicts'] == []


# the e-puck2 profile on the r = 0.4 m circle, the square of 0.15 m
E4_FAILURES = {'e4_' + k: v for k, v in FAILURE_TABLES.items()}
# (tests/data: e4_leader_failure with its phases shortened, in hil and in camera mode)
E4_FAILURES_DATA = {'e4_leader_failure_suite': E4_FAILURES['e4_leader_failure']}


@pytest.mark.parametrize('name,sim,localization', [(n, 'true', '') for n in sorted(E4_FAILURES)]
                         + [('e4_leader_failure_suite', 'hil', ''),
                            ('e4_leader_failure_suite', 'true', 'camera')])
def test_e4_failure_cases(ros_env, tmp_path, name, sim, localization):
    """E4 (e-puck2): the role-table sequence, detection within 0.3 s, the scenario's own
    expectations (re-formed within 1 cm of the slots, issue 14's bounds; its 1 mm slot and
    tracking bounds), nobody closer than 2 Rr + 1 cm, no contact, no conflict;
    e4_leader_failure with its phases shortened (tests/data) in hil too (every command
    through the robot's driver, TCP and its firmware emulator) and in camera mode (the
    simulator renders the overhead camera, /overhead_localization gives every pose); the
    packaged cases one lap earlier (``lap_earlier``)."""
    if name in E4_FAILURES_DATA:
        rep = run_failure_case(ros_env, tmp_path, os.path.join(DATA, name + '.yaml'),
                               E4_FAILURES_DATA[name], sim, localization)
    else:
        rep = run_failure_case(ros_env, tmp_path, lap_earlier(name, tmp_path),
                               E4_FAILURES[name], sim, localization)
    if localization == 'camera':   # every pose the controllers used came from the camera
        with rosbag.Bag(str(tmp_path / 'run.bag')) as bag:
            callers = {c.topic: c.header['callerid'].decode() for c in bag._get_connections()
                       if c.topic.endswith('/pose')}
        assert sorted(callers) == ['/robot%d/pose' % i for i in range(4)], callers
        assert set(callers.values()) == {'/overhead_localization'}, callers
    assert all(t <= 1.0 for t in rep['join_time_s'].values())
    assert rep['min_inter_robot_distance_m'] >= EPUCK_MIN
    assert rep['contacts'] == 0 and rep['role_conflicts'] == []


ISSUE_14 = {
    # more robots than slots, failures one after another or several at once (default gains)
    'e4_standby_six': [['robot0', 'robot1', 'robot2', 'robot3'],
                       ['robot0', 'robot1', 'robot3', 'robot4'],
                       ['robot1', 'robot3', 'robot4', 'robot5']],
    'e4_leader_twice': [['robot0', 'robot1', 'robot2', 'robot3'],
                        ['robot1', 'robot2', 'robot3', ''],
                        ['robot2', 'robot3', '', '']],
    's7_lose_three': [['robot%d' % i for i in range(7)],
                      ['robot0', 'robot2', 'robot4', 'robot6', '', '', '']],
    's8_lose_leader_and_role1': [['robot%d' % i for i in range(8)],
                                 ['robot2', 'robot3', 'robot4', 'robot5', 'robot6', 'robot7',
                                  '', '']],
}


@pytest.mark.parametrize('name', sorted(ISSUE_14))
def test_standby_repeated_and_simultaneous_failures(ros_env, tmp_path, name):
    """Six e-puck2 on four roles (two parked on standby), the leader failing twice in a row,
    seven robots losing three at once, eight losing the leader and role 1 together: the role
    tables, detection, the scenario's re-formation, chattering and reverse-driving bounds, the
    profile's distance, no contact."""
    rep = run_failure_case(ros_env, tmp_path, name, ISSUE_14[name])
    assert rep['min_inter_robot_distance_m'] >= (EPUCK_MIN if name.startswith('e4')
                                                 else GENERIC_MIN)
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
    assert rep['min_inter_robot_distance_m'] >= (GENERIC_MIN if name == 's3_5' else EPUCK_MIN)
    assert rep['contacts'] == 0 and rep['role_conflicts'] == []


def test_standby_robot_steps_in(ros_env, tmp_path):
    res = run_scenario(ros_env, os.path.join(DATA, 'standby.yaml'), tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    tables = roles_in_bag(tmp_path / 'run.bag')
    assert [(slots, standby) for _, _, slots, standby in tables] == [
        (['robot0', 'robot1', 'robot2', 'robot3'], ['robot4']),
        (['robot0', 'robot2', 'robot3', 'robot4'], [])]
    rep = report(tmp_path)
    assert rep['contacts'] == 0 and rep['min_inter_robot_distance_m'] >= 0.25
    assert 0.0 < rep['detection_latency_s']['kill robot1 at 30'] <= 0.3


def test_a_failure_the_role_manager_misses_fails_the_run(ros_env, tmp_path):
    """A role manager whose failure timeout (30 s) outlasts the checks never drops the killed
    robot: its role is not vacant at t = 14 s and its failure is not detected, so the run fails
    on exactly those two checks (roles come from the role tables, never from the kill time)."""
    res = run_scenario(ros_env, os.path.join(DATA, 'unnoticed_kill.yaml'), tmp_path)
    assert res.returncode == 1, res.stdout + res.stderr
    bad = [c['check'] for c in report(tmp_path)['checks'] if not c['ok']]
    assert len(bad) == 2, bad
    assert bad[0] == "roles at t=14: expected ['robot0', 'robot2', ''], got " \
                     "['robot0', 'robot1', 'robot2']"
    assert bad[1].startswith('failure of robot1 at t=12 detected never')


@pytest.fixture(scope='module')
def seeded_soak(ros_env, tmp_path_factory):
    """One soak run (seed 7, 600 s of simulated time: random failures and recoveries every
    20-60 s) shared by the tests below; returns (runner result, report)."""
    out = tmp_path_factory.mktemp('soak')
    soak = out / 'soak.yaml'
    subprocess.run(['rosrun', 'formation_sim', 'make_soak', '--seed', '7', '--duration',
                    '600', '--out', str(soak)], env=ros_env.env, check=True, timeout=60)
    res = run_scenario(ros_env, str(soak), out, timeout=1500)
    return res, report(out)


@pytest.mark.soak
@pytest.mark.xdist_group('seeded_soak')
def test_seeded_soak_detects_every_failure_takes_every_robot_back_and_stays_safe(seeded_soak):
    """Each event of the soak on its own: every kill detected within 0.3 s, every relaunched
    robot on a role or standby within 1 s, every event followed by a re-formed team; no contact,
    never closer than 2 Rr + 2 cm, no role conflict."""
    res, rep = seeded_soak
    kinds = [k.split()[0] for k in rep['reformation_time_s']]
    assert kinds.count('kill') >= 3 and kinds.count('launch') >= 2
    assert rep['detection_latency_s'] and rep['join_time_s']
    assert all(t is not None and t <= 0.3 for t in rep['detection_latency_s'].values()), \
        rep['detection_latency_s']
    assert all(t is not None and t <= 1.0 for t in rep['join_time_s'].values()), rep['join_time_s']
    assert all(t is not None for t in rep['reformation_time_s'].values()), \
        rep['reformation_time_s']
    assert rep['contacts'] == 0 and rep['role_conflicts'] == []
    assert rep['min_inter_robot_distance_m'] >= GENERIC_MIN
    # the run's own verdict fails on nothing but the re-formation bound (the test below)
    bad = [c['check'] for c in rep['checks'] if not c['ok']]
    assert all(b.startswith('re-formed') for b in bad), bad
    assert res.returncode == (1 if bad else 0), res.stdout + res.stderr


@pytest.mark.soak
@pytest.mark.xdist_group('seeded_soak')
def test_seeded_soak_reforms_within_60_s_of_every_event(seeded_soak):
    res, rep = seeded_soak
    late = {k: t for k, t in rep['reformation_time_s'].items() if t is None or t > 60.0}
    assert not late, late
    assert res.returncode == 0, res.stdout + res.stderr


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
    # NO_POSE from the first tick past the 0.5 s pose timeout (ticks 1/30 s apart), on any
    # load: the robot's heartbeat of each tick without its pose is waited for (lockstep)
    assert no_pose and 30.5 < min(no_pose) <= 30.55 and max(no_pose) <= 33.1, no_pose[:3]
    assert report(tmp_path)['contacts'] == 0


def test_hil_a_robot_whose_link_drops_loses_its_role_and_rejoins_at_the_end(ros_env, tmp_path):
    """sim:=hil, robot2's Wi-Fi link cut for 3 s (its emulator serves no client): its driver
    reports the link down, its heartbeat NO_DRIVER, the role manager gives robot3 its role;
    once the driver has reconnected robot2 joins again at the end of the join order
    (Algorithm 3), all read from the role tables the team published."""
    res = run_scenario(ros_env, os.path.join(DATA, 'e4_hil_link_loss.yaml'), tmp_path, sim='hil')
    assert res.returncode == 0, res.stdout + res.stderr
    tables = roles_in_bag(tmp_path / 'run.bag')
    assert [slots for _, _, slots, _ in tables] == [
        ['robot0', 'robot1', 'robot2', 'robot3'], ['robot0', 'robot1', 'robot3', ''],
        ['robot0', 'robot1', 'robot3', 'robot2']]
    beats = [(m.header.stamp.to_sec(), m.health) for _, m, _ in
             rosbag.Bag(str(tmp_path / 'run.bag')).read_messages(['/team/heartbeat'])
             if m.robot == 'robot2']
    lost = [t for t, h in beats if h == 2]                  # Heartbeat.NO_DRIVER
    assert lost and 60.0 <= min(lost) < 60.2 and max(lost) < 70.0, (min(lost), max(lost))


def test_camera_a_robot_that_leaves_the_view_loses_its_role(ros_env, tmp_path):
    """Camera mode: the team drives out of the overhead camera's view. The leader's tag leaves
    the image first (read from its ground truth and the camera of the scenario); it gets no
    pose from the localization, reports NO_POSE and the role manager gives robot1 the lead,
    within the localization's stale time, the controller's pose timeout and the detection
    (0.5 + 0.5 + 0.3 s)."""
    from formation_control import scenario as scenario_mod
    from formation_control.camera_setup import camera_setup, team_tags
    from formation_control.profiles import get_profile
    from formation_sim.overhead_camera import OverheadCamera
    from overhead_localization.pose import tag_corners
    path = os.path.join(DATA, 'e4_camera_leaves_view.yaml')
    res = run_scenario(ros_env, path, tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    scn = scenario_mod.load(path)
    profile = get_profile(scn.profile)
    tags = team_tags(scn, profile)
    cam = OverheadCamera(camera_setup(scn, profile, tags), tags, scn.robots, profile.radius).camera
    exit_t = None
    with rosbag.Bag(str(tmp_path / 'run.bag')) as bag:
        for _, m, _ in bag.read_messages(['/robot0/ground_truth']):
            p, q = m.pose.pose.position, m.pose.pose.orientation
            uv = cam.project(tag_corners(p.x, p.y, 2 * math.atan2(q.z, q.w), tags.size,
                                         tags.height))
            if not (np.all(uv >= 0) and np.all(uv[:, 0] <= cam.width - 1)
                    and np.all(uv[:, 1] <= cam.height - 1)):
                exit_t = m.header.stamp.to_sec()
                break
    assert exit_t is not None and 10.0 < exit_t < 18.0, exit_t
    tables = roles_in_bag(tmp_path / 'run.bag')
    assert tables[0][2] == ['robot0', 'robot1', 'robot2']
    assert tables[1][2] == ['robot1', 'robot2', ''], tables
    assert 0.0 < tables[1][0] - exit_t <= 1.3, (exit_t, tables[1][0])
