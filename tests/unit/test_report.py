"""The report of a small recorded run (tests/data/small_kill.bag, from small_kill.yaml: three
robots, robot1 killed at t = 12 s), read offline (formation_sim.bagio, the rosbags library): no ROS."""
import dataclasses
import json
import os

import pytest

rosbag = pytest.importorskip('rosbag')

from formation_control import scenario as scenario_mod  # noqa: E402
from formation_sim import report as report_mod  # noqa: E402
from formation_sim.runlog import load_run  # noqa: E402

DATA = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'data')
BAG = os.path.join(DATA, 'small_kill.bag')
WALL = 5.35          # [s] the recorded run's wall time (not in the bag)


@pytest.fixture(scope='module')
def scn():
    return scenario_mod.load(os.path.join(DATA, 'small_kill.yaml'))


@pytest.fixture(scope='module')
def run(scn):
    return load_run(BAG, scn.robots)


@pytest.fixture(scope='module')
def sim_min_distance():
    """The last /sim/stats' min_robot_distance in the bag (what the runner had at the end)."""
    last = None
    with rosbag.Bag(BAG) as bag:
        for _, msg, _ in bag.read_messages(topics=['/sim/stats']):
            last = msg
    return last.min_robot_distance


@pytest.fixture(scope='module')
def report(run, scn, sim_min_distance):
    return report_mod.make_report(run, scn, WALL, report_mod.Live(sim_min_distance, 0))


def test_every_check_passes(report):
    assert report['passed'], report['checks']
    assert [c['ok'] for c in report['checks']] == [True] * 7
    assert report['checks'][-1]['check'] == 'role conflicts 0'
    assert report['role_conflicts'] == []
    detected = [c['check'] for c in report['checks'] if 'detected' in c['check']]
    assert len(detected) == 1 and detected[0].startswith('failure of robot1 at t=12 detected 0.')


def test_roles_over_time(report, run):
    """From the published role tables and reports: robot1 (killed at 12 s) holds role 1 until
    the table without it (12.16 s); robot2 acts on role 1 from its next tick; role 2 is vacant."""
    changes = report['role_changes']
    assert changes[0]['roles'] == ['robot0', 'robot1', 'robot2'] and changes[0]['t'] < 0.1
    assert changes[-1]['roles'] == ['robot0', 'robot2', '']
    table = [s for s, _, slots, _ in run.roles if 'robot1' not in slots][0]
    assert table == pytest.approx(12.16)
    assert all(table <= c['t'] < table + 0.1 for c in changes[1:])   # (one tick between)


def test_detection_and_reformation(report):
    latency = report['detection_latency_s']['kill robot1 at 12']
    assert 0.0 < latency < 1.0
    reform = report['reformation_time_s']['kill robot1 at 12']
    assert reform is not None and 0.0 < reform < 10.0


def test_figures(report, scn, sim_min_distance):
    assert report['scenario'] == 'small_kill' and report['duration_s'] == 24.0
    assert report['wall_time_s'] == WALL and report['real_time_factor'] == round(24.0 / WALL, 2)
    assert report['steady_state_from_s'] == 12.0
    assert report['leader_tracking_error_max_m'] < 0.01
    assert report['min_inter_robot_distance_m'] == pytest.approx(sim_min_distance, abs=0.01)
    assert 0.3 < report['min_inter_robot_distance_m'] < 0.7      # the triangle's 0.7 m sides
    assert report['contacts'] == 0 and report['contact_list'] == []
    assert report['min_obstacle_clearance_m'] is None
    json.dumps(report, allow_nan=False)                          # JSON: NaN written as null


def test_simulator_minimum_takes_precedence(run, scn, sim_min_distance):
    smaller = report_mod.make_report(run, scn, WALL, report_mod.Live(min_robot_distance=0.2))
    assert smaller['min_inter_robot_distance_m'] == 0.2
    assert not smaller['passed']
    assert 'min inter-robot distance 0.2000 m (limit 0.21 m)' in [
        c['check'] for c in smaller['checks'] if not c['ok']]
    without = report_mod.make_report(run, scn, WALL)      # no runner's: the bag's last SimStats
    assert without['passed']
    assert without['min_inter_robot_distance_m'] == pytest.approx(sim_min_distance, abs=1e-9)


def test_contacts_are_the_simulators_counts(run, scn):
    """SimStats counts every contact, also those whose /sim/contacts message the bag lost."""
    touched = report_mod.make_report(run, scn, WALL, report_mod.Live(contacts=2))
    assert touched['contacts'] == 2 and touched['contact_list'] == []
    assert [c['check'] for c in touched['checks'] if not c['ok']] == ['contacts 2 (limit 0)']


def test_the_profiles_distance_bound_is_checked_when_the_file_gives_none(run, scn):
    rep = report_mod.make_report(run, dataclasses.replace(scn, expect=[]), WALL)
    assert [c['check'] for c in rep['checks']] == [
        'min inter-robot distance %.4f m (limit 0.23 m)' % rep['min_inter_robot_distance_m'],
        'role conflicts 0']
    too_close = report_mod.make_report(run, dataclasses.replace(scn, expect=[]), WALL,
                                       report_mod.Live(min_robot_distance=0.225))
    assert [c['check'] for c in too_close['checks'] if not c['ok']] == [
        'min inter-robot distance 0.2250 m (limit 0.23 m)']


def test_switches_per_minute_and_the_longest_reverse_drive(report):
    """Each robot's switches over its time with a role: robot2, moving up to role 1 after the
    kill, turns from left to right once (w 0.42 -> -2.38 rad/s, through +-0.375); nobody
    reverses."""
    sw = report['switches']
    assert sorted(sw) == ['robot0', 'robot1', 'robot2']
    assert sw['robot2']['w_sign'] == 1 and sw['robot2']['avoid_track'] == 0
    assert sw['robot2']['with_role_min'] == pytest.approx(0.4, abs=0.01)     # 24 s
    assert sw['robot2']['w_sign_per_min'] == pytest.approx(2.5, abs=0.1)
    assert sw['robot1']['with_role_min'] == pytest.approx(0.2, abs=0.01)     # killed at 12 s
    assert all(f['w_sign'] == 0 and f['avoid_track'] == 0 for r, f in sw.items() if r != 'robot2')
    assert report['reverse_far'] == {'longest_s': 0.0, 'robot': None, 'from_s': None,
                                     'distance_m': 0.5, 'recorded': 1.0}
    lines = report_mod.figure_lines(report)
    assert lines[0].startswith('switches per minute with a role (avoiding<->tracking / w sign): '
                               'robot0 0.00 / 0.00, robot1 0.00 / 0.00, robot2 0.00 / 2.5')
    assert lines[1] == 'longest reverse drive further than 0.5 m from the desired posture: none'


def test_the_switch_and_reverse_checks_on_a_recorded_run(run, scn, sim_min_distance):
    ok = dataclasses.replace(scn, expect=[{'max_switches_per_min': 3},
                                          {'always': {'max_reverse': 0}}])
    rep = report_mod.make_report(run, ok, WALL, report_mod.Live(sim_min_distance))
    assert rep['passed'], rep['checks']
    # the same run with every applied speed backwards: robot2, 0.7 m from role 1 when it is
    # given it, reverses far from its slot
    back = dataclasses.replace(run, ground_truth={
        r: dataclasses.replace(g, v=-g.v) for r, g in run.ground_truth.items()})
    rep = report_mod.make_report(back, ok, WALL, report_mod.Live(sim_min_distance))
    bad = [c['check'] for c in rep['checks'] if not c['ok']]
    assert len(bad) == 1 and bad[0].startswith('longest reverse drive further than 0.5 m from '
                                               'the desired posture: ') and 'robot2' in bad[0]
    assert rep['reverse_far']['robot'] == 'robot2' and rep['reverse_far']['longest_s'] > 0.0


@pytest.mark.parametrize('expect, failing', [
    ({'t': 14, 'roles': ['robot0', 'robot1', 'robot2']},
     "roles at t=14: expected ['robot0', 'robot1', 'robot2'], got ['robot0', 'robot2', '']"),
    ({'after': 4, 'until': 12, 'max_slot_error': 0.00001},
     'max slot error in [4, 12]: '),
    ({'after': 12, 'reformed_within': 1},
     're-formed '),
    ({'after': 12, 'reformed_within': 10, 'tolerance': 0.0001},
     're-formed (within 0.0001 m) never'),
    ({'after': 12, 'detected_within': 0.01},
     'failure of robot1 at t=12 detected 0.'),
    ({'max_switches_per_min': 2},
     'switches per minute over the run: robot2 (the most) avoiding<->tracking 0.00/min (0), '
     'w sign 2.5'),
    ({'after': 12, 'robot': 'robot2', 'max_switches_per_min': 0},
     'switches per minute of robot2 in [12, end]: robot2 avoiding<->tracking 0.00/min (0), '
     'w sign 5.0'),
])
def test_a_changed_expectation_fails(run, scn, sim_min_distance, expect, failing):
    changed = dataclasses.replace(scn, expect=[expect])
    report = report_mod.make_report(run, changed, WALL, report_mod.Live(sim_min_distance))
    assert not report['passed']
    bad = [c['check'] for c in report['checks'] if not c['ok']]
    assert len(bad) == 1 and bad[0].startswith(failing), bad


def test_analyse_writes_report_json_and_plots(scn, sim_min_distance, tmp_path):
    report, pngs = report_mod.analyse(scn, BAG, str(tmp_path), WALL,
                                      report_mod.Live(sim_min_distance))
    with open(tmp_path / 'report.json') as f:
        assert json.load(f) == report
    assert sorted(os.path.basename(p) for p in pngs) == [
        'errors_inputs.png', 'min_distance.png', 'paths.png', 'roles.png']
    assert all(os.path.getsize(p) > 0 for p in pngs)
