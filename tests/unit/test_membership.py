"""Tests of formation_control.membership: failure detection, start and rebuild, rotation schedule
(the role manager's side of thesis Algorithm 3), without a ROS master."""
import importlib.util
import sys

import pytest

from formation_control import membership
from formation_control.membership import (ALL_SILENT, OK, FailureDetector, HeardReport, Ticks,
                                          RoleManager, RotationSchedule, rotation_period)
from formation_control.roles import RoleAssigner

NO_POSE = 1                    # formation_control/Heartbeat.NO_POSE
NO_DRIVER = 2                  # formation_control/Heartbeat.NO_DRIVER
ROSTER = ['robot0', 'robot1', 'robot2', 'robot3']
TIMEOUT = 0.25                 # [s] exact in binary, as are the times below: exact boundaries


def detector(grace=0.0):
    return FailureDetector(ROSTER, TIMEOUT, wall_grace=grace)


def beat(d, robot, stamp, wall=None, role=-1, epoch=0, health=OK):
    """One heartbeat; by default it arrives at wall time = its stamp (real time)."""
    return d.heartbeat(robot, stamp, role, epoch, health, stamp if wall is None else wall)


def manager(mode='failover', period=None):
    return RoleManager(len(ROSTER), ROSTER, mode, failure_timeout=TIMEOUT, rotate_period=period)


def beat_all(m, now, table=None, robots=ROSTER):
    """A heartbeat at ``now`` from each of ``robots``, acting on ``table`` (None: no role)."""
    for r in robots:
        role = table.role_of(r) if table else -1
        m.detector.heartbeat(r, now, role, table.epoch if table else 0, OK, now)


def test_module_imports_with_rospy_blocked(monkeypatch):
    monkeypatch.setitem(sys.modules, 'rospy', None)     # any `import rospy` now raises
    spec = importlib.util.spec_from_file_location('membership_no_ros', membership.__file__)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.OK == 0


def test_ok_mirrors_the_heartbeat_message_constant():
    msg = pytest.importorskip('formation_control.msg')
    assert (OK, NO_POSE) == (msg.Heartbeat.OK, msg.Heartbeat.NO_POSE)


# -- the failure detector ---------------------------------------------------------------------

def test_a_robot_silent_longer_than_the_timeout_has_failed():
    d = detector()
    beat(d, 'robot0', 10.0)
    beat(d, 'robot1', 9.625)
    assert d.alive(10.0, wall=10.0) == {'robot0'}


def test_a_heartbeat_delivered_after_a_newer_one_changes_nothing():
    """A robot's heartbeat thread starved between stamping and sending (two CPU burners): its
    heartbeat of 9.625 s arrives after the one of 10.0 s. It must not make the robot look
    silent since 9.625 s (a false failure at 10.0), nor bring back its older role."""
    d = detector()
    beat(d, 'robot0', 10.0, role=1, epoch=2)
    beat(d, 'robot1', 10.25, role=2, epoch=2)
    beat(d, 'robot0', 9.625, role=2, epoch=1)
    assert d.alive(10.25, wall=10.25) == {'robot0', 'robot1'}
    assert d.claims(10.25)['robot0'] == (1, 2)


def test_a_robot_silent_exactly_one_timeout_is_still_alive():
    d = detector()
    beat(d, 'robot0', 10.0)
    beat(d, 'robot1', 10.0 - TIMEOUT)
    assert d.alive(10.0, wall=10.0) == {'robot0', 'robot1'}
    assert d.alive(10.125, wall=10.125) == {'robot0'}


def test_an_unhealthy_robot_has_failed_though_it_keeps_sending_heartbeats():
    d = detector()
    beat(d, 'robot0', 10.0)
    beat(d, 'robot1', 10.0, health=NO_POSE)
    assert d.alive(10.0, wall=10.0) == {'robot0'}
    beat(d, 'robot1', 10.0625)                   # recovered
    assert d.alive(10.0625, wall=10.0625) == {'robot0', 'robot1'}


def test_at_a_tick_a_heartbeat_of_the_tick_itself_does_not_count():
    """README "Tick order": the decision at tick t uses the heartbeats stamped before t,
    whether or not one stamped t has already arrived, so the tick at which an unhealthy robot
    loses its role does not depend on scheduling."""
    d = FailureDetector(['a', 'b'], 0.15)
    for t in (0.9, 0.933):
        d.heartbeat('a', t, 0, 1, OK, 0.0)
        d.heartbeat('b', t, 1, 1, OK, 0.0)
    d.heartbeat('b', 0.967, 1, 1, NO_POSE, 0.0)       # of the tick 0.967, arrived early
    assert d.alive(0.967, 0.0, before=0.967) == {'a', 'b'}
    assert d.alive(0.967, 0.0) == {'a'}               # (the clock's poll: every beat counts)
    d.heartbeat('a', 0.967, 0, 1, OK, 0.0)
    assert d.alive(1.0, 0.0, before=1.0) == {'a'}     # at the next tick it counts
    # two beats of the tick (its own, and the heartbeat loop's while time was held, its stamp a
    # nanosecond off): the robot counts with the beat before them, it is not dropped
    d.heartbeat('a', 0.999999998, 0, 1, OK, 0.0)
    d.heartbeat('a', 1.0, 0, 1, OK, 0.0)
    assert 'a' in d.alive(1.0, 0.0, before=1.0)
    m = RoleManager(2, ['a', 'b'], failure_timeout=0.15)
    m.detector.heartbeat('a', 0.0, -1, 0, OK, 0.0)
    m.detector.heartbeat('b', 0.0, -1, 0, OK, 0.0)
    m.start(0.0)
    m.detector.heartbeat('b', 0.033, 1, 1, NO_POSE, 0.0)
    m.detector.heartbeat('a', 0.033, 0, 1, OK, 0.0)
    assert m.update(0.033, 0.0, tick=True) == []
    assert [list(t.slots) for t, _ in m.update(0.067, 0.0, tick=True)] == [['a', '']]


def test_reading_heartbeats_late_does_not_fail_everybody():
    d = detector()
    beat(d, 'robot0', 10.0)
    beat(d, 'robot1', 10.0)
    # the clock ran on while no heartbeat was read: "now" stops one timeout past the newest
    assert d.alive(10.5, wall=10.5) == {'robot0', 'robot1'}
    assert d.alive(10.0 + ALL_SILENT - 0.125, wall=11.0) == {'robot0', 'robot1'}


def test_the_clamp_on_now_still_fails_a_robot_a_timeout_older_than_the_newest():
    d = detector()
    beat(d, 'robot0', 10.0)
    beat(d, 'robot1', 9.625)
    assert d.alive(10.5, wall=10.5) == {'robot0'}


def test_when_everybody_is_silent_longer_than_all_silent_the_clock_counts():
    d = detector()
    beat(d, 'robot0', 10.0)
    beat(d, 'robot1', 10.0)
    assert d.alive(10.0 + ALL_SILENT + 0.25, wall=20.0) == set()


def test_a_robot_silent_in_simulated_time_but_heard_recently_in_wall_time_is_alive():
    d = detector(grace=0.125)
    beat(d, 'robot0', 10.0, wall=100.0)
    beat(d, 'robot1', 10.5, wall=100.0)          # faster than real time: 0.5 s in no wall time
    assert d.alive(10.5, wall=100.125) == {'robot0', 'robot1'}
    assert d.alive(10.5, wall=100.25) == {'robot1'}       # the grace is over


def test_a_wall_grace_of_zero_disables_it():
    d = detector(grace=0.0)
    beat(d, 'robot0', 10.0, wall=100.0)
    beat(d, 'robot1', 10.5, wall=100.0)
    assert d.alive(10.5, wall=100.001) == {'robot1'}


def test_the_wall_grace_does_not_save_an_unhealthy_robot():
    d = detector(grace=10.0)
    beat(d, 'robot0', 10.0, wall=100.0, health=NO_POSE)
    assert d.alive(10.0, wall=100.0) == set()


def test_a_robot_not_in_the_roster_is_ignored_and_reported_once():
    d = detector()
    assert beat(d, 'intruder', 1.0) is True
    assert beat(d, 'intruder', 1.05) is False
    assert beat(d, 'robot0', 1.05) is False
    assert d.alive(1.05, wall=1.05) == {'robot0'}
    assert d.order == ['robot0'] and d.heard() == [('robot0', 1.05)]


def test_join_order_is_the_order_of_first_heartbeats():
    d = detector()
    for robot, t in [('robot2', 1.0), ('robot0', 1.01), ('robot2', 1.02), ('robot1', 1.03)]:
        beat(d, robot, t)
    assert d.order == ['robot2', 'robot0', 'robot1']


def test_heard_lists_each_robots_newest_stamp_sorted_by_name():
    d = detector()
    beat(d, 'robot2', 1.0)
    beat(d, 'robot0', 1.01)
    beat(d, 'robot2', 1.02)
    assert d.heard() == [('robot0', 1.01), ('robot2', 1.02)]


def test_claims_are_the_healthy_fresh_heartbeats():
    d = detector()
    beat(d, 'robot0', 10.0, role=0, epoch=4)
    beat(d, 'robot1', 10.0, role=1, epoch=4, health=NO_POSE)
    beat(d, 'robot2', 9.0, role=2, epoch=4)
    assert d.claims(10.0) == {'robot0': (0, 4)}


# -- start and rebuild -------------------------------------------------------------------------

def test_a_fresh_start_waits_for_every_roster_robot():
    m = manager()
    beat_all(m, 1.0, robots=['robot1', 'robot0', 'robot3'])
    assert not m.should_start(1.0)               # robot2 not heard yet, not listening
    beat_all(m, 1.0, robots=['robot2'])
    assert m.should_start(1.0)


def test_a_fresh_start_waits_for_a_robot_that_is_not_healthy_yet():
    """A robot whose driver has not linked (NO_DRIVER) holds the fresh start until it is OK."""
    m = manager()
    beat_all(m, 1.0, robots=['robot0', 'robot1', 'robot3'])
    m.detector.heartbeat('robot2', 1.0, -1, 0, NO_DRIVER, 1.0)
    assert not m.fresh() and not m.should_start(1.0)
    beat_all(m, 1.0625, robots=ROSTER[:2] + ROSTER[3:])
    m.detector.heartbeat('robot2', 1.0625, -1, 0, NO_DRIVER, 1.0625)
    assert not m.should_start(1.0625)              # still not linked: still waiting
    m.detector.heartbeat('robot2', 1.125, -1, 0, OK, 1.125)
    assert m.fresh() and m.should_start(1.125)     # at once, not a timeout later
    table, _ = m.start(1.125)
    assert list(table.slots) == ROSTER and table.epoch == 1


def test_a_fresh_start_assigns_at_once_in_roster_order():
    m = manager()
    beat_all(m, 1.0, robots=['robot3', 'robot2', 'robot1', 'robot0'])
    assert m.should_start(1.0)
    table, why = m.start(1.0)
    assert list(table.slots) == ROSTER and table.epoch == 1
    assert why == 'start, from 4 heartbeats'
    assert m.update(1.0, wall=1.0) == []         # the table already matches the team


def test_a_restart_listens_one_timeout_before_rebuilding():
    m = manager()
    m.listen(50.0)
    beat_all(m, 50.0, robots=['robot0', 'robot1'])
    assert not m.should_start(50.0 + TIMEOUT - 0.0625)
    assert m.should_start(50.0 + TIMEOUT)


def test_a_restart_changes_no_role_and_continues_the_epoch():
    m = manager()
    old = RoleAssigner(4, ROSTER)                # the table of the manager that died
    old.join(ROSTER)
    old.fail(['robot0'])
    before = old.join(['robot0'])                # robot1 leads, epoch 3
    m.listen(50.0)
    beat_all(m, 50.0, before)
    assert not m.should_start(50.125)            # claims with roles: no fresh start
    assert m.should_start(50.0 + TIMEOUT)
    table, why = m.start(50.0 + TIMEOUT)
    assert table.slots == before.slots and table.epoch == before.epoch == 3
    assert why == 'start, from 4 heartbeats'


def test_a_restart_never_goes_back_below_the_last_epoch_published():
    m = manager()
    m.listen(50.0)
    old = RoleAssigner(4, ROSTER).join(ROSTER)
    beat_all(m, 50.0, old)                       # epoch 1 claimed
    table, _ = m.start(50.125, last_epoch=7)     # though epoch 7 was published
    assert table.slots == old.slots and table.epoch == 8


def test_listening_from_time_zero_restarts_when_the_clock_arrives():
    m = manager()
    m.listen(0.0)                                # t = 0: /clock not received yet
    assert not m.should_start(0.0)
    assert not m.should_start(100.0)             # the first clock reading: listening starts now
    assert m.t0 == 100.0
    assert m.should_start(100.0 + TIMEOUT)


def test_listen_keeps_the_first_start_of_listening():
    m = manager()
    m.listen(5.0)
    m.listen(6.0)
    assert m.t0 == 5.0 and m.listening


def test_a_failure_after_the_start_closes_the_roles_up():
    m = manager()
    beat_all(m, 1.0)
    table, _ = m.start(1.0)
    beat_all(m, 1.5, table, robots=['robot1', 'robot2', 'robot3'])
    [(t, why)] = m.update(1.5, wall=1.5)
    assert list(t.slots) == ['robot1', 'robot2', 'robot3', ''] and why == 'failed robot0'
    assert t.epoch == table.epoch + 1
    beat_all(m, 1.5625, t, robots=['robot0'])
    [(t2, why)] = m.update(1.5625, wall=1.5625)
    assert list(t2.slots) == ['robot1', 'robot2', 'robot3', 'robot0'] and why == 'joined robot0'


# -- rotation schedule ------------------------------------------------------------------------

def test_rotation_is_due_on_the_multiples_of_the_period_after_the_start():
    s = RotationSchedule(60.0)
    s.start(25.0)
    assert s.next == 60.0
    assert not s.due(59.9)
    assert s.due(60.0)
    assert not s.due(60.1)                       # once per period
    assert not s.due(119.9)
    assert s.due(120.0 - 1e-10)                  # float rounding of the clock
    assert s.next == 180.0


def test_a_start_on_a_multiple_of_the_period_rotates_one_period_later():
    s = RotationSchedule(60.0)
    s.start(60.0)
    assert not s.due(60.0) and s.due(120.0)


def test_no_period_never_rotates():
    s = RotationSchedule(None)
    s.start(0.0)
    assert not any(s.due(t) for t in (0.0, 60.0, 1e9))


def test_a_lap_period_is_the_trajectory_period():
    assert rotation_period('lap', 180) == 180.0
    assert rotation_period(60, 180) == 60
    assert rotation_period(None, 180) is None


def test_rotate_mode_moves_the_leader_to_the_back_once_per_period():
    m = manager('rotate', period=60.0)
    beat_all(m, 10.0)
    table, _ = m.start(10.0)
    beat_all(m, 59.9, table)
    assert m.update(59.9, wall=59.9) == []
    beat_all(m, 60.0, table)
    [(t, why)] = m.update(60.0, wall=60.0)
    assert why == 'rotation' and list(t.slots) == ['robot1', 'robot2', 'robot3', 'robot0']
    beat_all(m, 60.05, t)
    assert m.update(60.05, wall=60.05) == []


# -- the heard report --------------------------------------------------------------------------

def test_the_heard_report_is_sent_on_change_and_every_fifth_of_a_second():
    h = HeardReport()
    assert h.due([('robot0', 1.0)], wall=100.0)
    assert not h.due([('robot0', 1.0)], wall=100.1)
    assert h.due([('robot0', 1.05)], wall=100.15)    # a change
    assert not h.due([('robot0', 1.05)], wall=100.3)
    assert h.due([('robot0', 1.05)], wall=100.36)    # 0.21 s without a report


def test_ticks_new_ones_decide_and_a_gap_hands_back_to_the_clock():
    ticks = Ticks(gap=0.25)
    assert not ticks.following(0.0)
    assert ticks.on_tick(1.0, 10.0) and ticks.following(10.2)
    assert not ticks.on_tick(1.0, 10.1)       # (a latched tick delivered again)
    assert not ticks.following(10.4)          # held: poll the clock
    assert ticks.on_tick(1.033, 10.5) and (ticks.prev, ticks.tick) == (1.0, 1.033)


def test_ticks_the_report_waits_for_every_robot_heard_at_the_previous_tick():
    ticks = Ticks()
    assert ticks.complete([('a', 0.0)])       # before any tick: every report
    ticks.on_tick(1.0, 0.0)
    ticks.on_tick(1.033, 0.0)
    assert not ticks.complete([('a', 1.033), ('b', 1.0), ('c', 0.5)])   # b still owes
    assert ticks.complete([('a', 1.033), ('b', 1.033 - 1e-9), ('c', 0.5)])   # c: silent
