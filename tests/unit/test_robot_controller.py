"""formation_control.robot_controller: what the controller node does per pose and between poses."""
import math
import threading
import time

import pytest

from formation_control import health as hm
from formation_control.posture import LeaderState
from formation_control.profiles import get_profile
from formation_control.robot_controller import HeartbeatClock, RobotController
from formation_control.roles import RoleTable
from formation_control.scenario import ScenarioError, parse

SCENARIO = {'name': 'unit', 'robots': ['robot0', 'robot1', 'robot2', 'robot3'],
            'profile': 'generic', 'formation': 'rhombus',
            'trajectory': {'type': 'circle', 'center': [0, 0], 'radius': 4.0, 'period': 180},
            'obstacles': [{'x': 0.0, 'y': -4.0, 'r': 0.14}], 'duration': 60}
START = (4.0, 0.0, math.pi / 2)           # on the circle at t = 0, heading along it
TABLE = RoleTable(epoch=1, slots=('robot0', 'robot1', 'robot2', 'robot3'))


def make(name='robot0', static_roles=False, pose_timeout=0.5):
    return RobotController(name, parse(dict(SCENARIO)), get_profile('generic'), pose_timeout,
                           static_roles)


def test_a_robot_outside_the_scenario_is_refused():
    with pytest.raises(ScenarioError, match='robot9'):
        make('robot9')


def test_without_a_role_it_holds_still():
    rc = make()
    tick = rc.on_pose(1.0, START)
    assert tick.role == -1 and tick.out.mode == 'waiting' and tick.cmd == (0.0, 0.0)
    assert tick.leader_state is None
    assert tick.status == (hm.OK, '')
    assert tick.notes == [(False, 'waiting (no role) at t = 1.00 s')]


def test_the_leader_tracks_the_reference_and_publishes_its_state():
    rc = make(static_roles=True)
    tick = rc.on_pose(0.0, START)
    assert tick.role == 0 and tick.epoch == 0 and tick.out.mode == 'tracking'
    assert tick.cmd[0] > 0.05 and tick.cmd == (tick.out.v, tick.out.w)
    assert tick.leader_state.x == pytest.approx(4.0)
    assert rc.on_pose(0.05, START).notes == []            # same mode: nothing to log


def test_the_leader_state_is_filtered_with_the_previous_command():
    rc = make(static_roles=True)
    calls = []
    real = rc.core.leader_state
    rc.core.leader_state = lambda t, pose, v, w: calls.append((v, w)) or real(t, pose, v, w)
    first = rc.on_pose(0.0, START)
    rc.on_pose(0.05, START)
    assert calls == [(0.0, 0.0), first.cmd]


def test_a_follower_heads_for_its_slot_with_the_leaders_state():
    rc = make('robot1')
    rc.on_roles(TABLE)
    tick = rc.on_pose(1.0, (3.0, -1.0, math.pi / 2))
    assert tick.role == 1 and tick.out.mode == 'waiting'
    assert tick.notes == [(False, 'waiting (no fresh leader state) at t = 1.00 s')]
    rc.on_leader_state('robot0', 1.0, LeaderState(4.0, 0.0, math.pi / 2, 0.14, 0.035))
    tick = rc.on_pose(1.05, (3.0, -1.0, math.pi / 2))
    # 1.4 m from its slot: it approaches it (formation_control.approach)
    assert tick.out.mode == 'approaching' and tick.cmd[0] > 0.0 and tick.leader_state is None
    assert tick.notes == [(False, 'approaching at t = 1.05 s')]


def test_an_older_role_table_changes_nothing():
    rc = make('robot1')
    assert rc.on_roles(RoleTable(epoch=3, slots=('robot1', 'robot2', 'robot3', ''))) == [
        (False, 'role -1 -> 0 (epoch 3)')]
    assert rc.on_roles(TABLE) == []                      # epoch 1 < 3: a late delivery
    assert rc.heartbeat()['role'] == 0 and rc.heartbeat()['epoch'] == 3
    assert rc.on_roles(RoleTable(epoch=3, slots=('robot1', 'robot2', 'robot3', ''))) == []


def test_a_non_finite_pose_is_ignored():
    rc = make(static_roles=True)
    assert rc.on_pose(1.0, (float('nan'), 0.0, 0.0)) is None
    assert rc.snapshot() == (None, 0, None)
    assert rc.check(1.0)[0] == (hm.OK, 'waiting for the first pose')
    assert rc.check(1.6)[0] == (hm.NO_POSE, 'pose older than 0.50 s')


def test_no_driver_stops_the_robot():
    rc = make(static_roles=True)
    rc.on_driver_status(0.0, hm.DIAG_ERROR, 'no reply')
    tick = rc.on_pose(0.0, START)
    assert tick.status == (hm.NO_DRIVER, 'driver ERROR: no reply')
    assert tick.notes[0] == (True, 'driver ERROR: no reply: robot stopped (NO_DRIVER)')
    assert tick.cmd == (0.0, 0.0) and tick.out.v > 0.05       # computed, not sent
    assert tick.state_fields()['v'] == 0.0
    rc.on_driver_status(0.05, hm.DIAG_OK, '')
    tick = rc.on_pose(0.05, START)
    assert tick.status == (hm.OK, '') and tick.cmd[0] > 0.05
    assert tick.notes == [(False, 'OK again (was NO_DRIVER)')]


def test_the_watchdog_between_poses():
    rc = make(static_roles=True)
    assert rc.check(5.0) == ((hm.OK, 'waiting for the first pose'), [])
    rc.on_pose(5.1, START)
    assert rc.check(5.5) == ((hm.OK, ''), [])
    assert rc.check(5.7) == ((hm.NO_POSE, 'pose older than 0.50 s'),
                             [(True, 'pose older than 0.50 s: robot stopped (NO_POSE)')])
    assert rc.check(5.8) == ((hm.NO_POSE, 'pose older than 0.50 s'), [])   # said once
    assert rc.heartbeat() == dict(role=0, epoch=0, health=hm.NO_POSE,
                                  reason='pose older than 0.50 s')
    assert rc.on_pose(5.9, START).notes[0] == (False, 'OK again (was NO_POSE)')


def test_state_fields_carry_the_reference_the_errors_and_the_cycle():
    rc = make(static_roles=True)
    f = rc.on_pose(0.0, (4.1, 0.0, math.pi / 2)).state_fields()
    assert (f['role'], f['epoch'], f['mode'], f['obstacle']) == (0, 0, 'tracking', '')
    assert (f['xd'], f['yd']) == pytest.approx((4.0, 0.0))
    assert f['ex'] == pytest.approx(0.0, abs=1e-9) and f['ey'] == pytest.approx(0.1)
    assert 'cycle_rc' not in f
    # on the circle 0.3 m before the static obstacle at (0, -4) (reached at t = 135 s), heading
    # for it, inside its region of influence: avoiding, with its cycle
    t = 135.0 - 0.3 / (2 * math.pi * 4.0 / 180)
    f = rc.on_pose(t, (-0.3, -4.0, 0.0)).state_fields()
    assert f['mode'] == 'avoiding' and f['obstacle'] == 'obstacle0'
    assert (f['cycle_x'], f['cycle_y']) == (0.0, -4.0) and f['cycle_rc'] > 0.14


def test_snapshot_for_rviz():
    rc = make('robot2')
    rc.on_roles(TABLE)
    tick = rc.on_pose(1.0, START)
    pose, role, out = rc.snapshot()
    assert pose == START and role == 2 and out is tick.out


# -- heartbeat clock ------------------------------------------------------------------------
def test_heartbeat_clock_period_of_simulated_time():
    c = HeartbeatClock(0.05)
    assert c.due(10.0, 100.0, -1.0)                 # the first one at once
    assert not c.due(10.02, 100.001, 10.0)
    assert c.due(10.05, 100.002, 10.0)


def test_heartbeat_clock_while_time_is_held():
    c = HeartbeatClock(0.05)
    assert c.due(7.0, 100.0, -1.0)
    assert not c.due(7.0, 100.1, 7.0)
    assert c.due(7.0, 100.2, 7.0)                   # 0.2 s of wall time
    assert not c.due(7.0, 100.3, 7.0)


def test_heartbeat_clock_when_time_goes_back():
    c = HeartbeatClock(0.05)
    assert c.due(40.0, 100.0, -1.0)
    assert c.due(0.0, 100.01, 40.0)                  # t = 0 after t = 40: at once
    assert not c.due(0.0, 100.02, 0.0)
    assert c.due(40.0, 100.03, 0.0)                  # and at t = 40 again


def test_heartbeats_go_on_in_wall_time_while_time_is_held_after_a_pose_ahead_of_the_clock():
    """A pose tick stamped 20.033 s sent the last heartbeat while /clock says 20.02 s and time
    is held (lockstep waiting for the role manager): heartbeats must still come every 0.2 s of
    wall time, or the role manager never hears the robot and the wait never ends."""
    c = HeartbeatClock(0.05)
    assert c.due(20.00, 100.0, 19.95)          # a heartbeat at 20.00
    assert not c.due(20.02, 100.01, 20.033)    # a pose tick sent one stamped 20.033
    assert not c.due(20.02, 100.1, 20.033)
    assert c.due(20.02, 100.25, 20.033)        # held for 0.2 s of wall time: send
    assert not c.due(20.02, 100.3, 20.02)
    assert c.due(20.02, 100.46, 20.02)


def test_a_follower_waits_for_the_state_its_leader_owes_and_not_for_a_failed_one():
    """Lockstep tick order: the leader sends its state of tick k-1 before its command, so at
    tick k the follower waits for it (it may still sit in another socket) unless the leader
    went silent; the wait ends as soon as the state is in. (The camera sees the leader at
    every tick: its pose of the tick is in before the wait.)"""
    state = LeaderState(4.0, 0.0, math.pi / 2, 0.14, 0.035)
    rc = make('robot1')
    rc.on_roles(TABLE)

    def seen(t):                    # the leader's pose of tick t
        rc.on_other_pose('robot0', 4.0, 0.0, t)
    for t in (1.0, 1.05):
        rc.on_leader_state('robot0', t, state)
        seen(t)
        rc.on_pose(t, (3.0, -1.0, math.pi / 2))
    # tick 1.1: the state of 1.05 is here, nothing owed
    seen(1.1)
    assert rc.wait_for_inputs(1.1, 0.0) == []
    rc.on_pose(1.1, (3.0, -1.0, math.pi / 2))
    # tick 1.15: the leader owes its state of 1.1; it comes 50 ms later from another thread
    seen(1.15)
    threading.Timer(0.05, rc.on_leader_state, ('robot0', 1.1, state)).start()
    t0 = time.monotonic()
    assert rc.wait_for_inputs(1.15, 5.0) == []
    assert 0.03 < time.monotonic() - t0 < 4.0
    tick = rc.on_pose(1.15, (3.0, -1.0, math.pi / 2))
    assert tick.out.mode == 'approaching'
    # tick 1.2: the leader failed after 1.1: its state of 1.15 never comes; the wait gives up
    seen(1.2)
    assert rc.wait_for_inputs(1.2, 0.05) == ['leader']
    rc.on_pose(1.2, (3.0, -1.0, math.pi / 2))
    # and from tick 1.25 on nothing is owed any more: no wait
    seen(1.25)
    t0 = time.monotonic()
    assert rc.wait_for_inputs(1.25, 5.0) == [] and time.monotonic() - t0 < 1.0


def test_an_input_is_waited_for_while_its_sender_is_linked_and_not_once_its_link_closed():
    """The sender's link decides, not a wall-time bound (issue 10): a linked leader whose
    state comes later than ``timeout`` (a loaded computer) is waited for; a killed one (its
    link closed) not at all."""
    state = LeaderState(4.0, 0.0, math.pi / 2, 0.14, 0.035)
    rc = make('robot1')
    rc.on_roles(TABLE)
    for t in (1.0, 1.05, 1.1):
        rc.on_tick(t, (3.0, -1.0, math.pi / 2), [('robot0', 4.0, 0.0, t)], 1)
        if t < 1.1:
            rc.on_leader_state('robot0', t, state)
    asked = []

    def up(item, leader):
        asked.append((item, leader))
        return True
    # tick 1.15: the state of 1.1 comes 0.3 s later, its sender linked all along
    threading.Timer(0.3, rc.on_leader_state, ('robot0', 1.1, state)).start()
    t0 = time.monotonic()
    assert rc.wait_for_inputs(1.15, 0.05, others=False, linked=up) == []
    assert time.monotonic() - t0 > 0.25 and asked[0] == ('leader', 'robot0')
    rc.on_tick(1.15, (3.0, -1.0, math.pi / 2), [('robot0', 4.0, 0.0, 1.15)], 1)
    # tick 1.2: the state of 1.15 is owed, the leader's link has closed: no wait
    t0 = time.monotonic()
    assert rc.wait_for_inputs(1.2, 5.0, others=False,
                              linked=lambda item, leader: False) == ['leader']
    assert time.monotonic() - t0 < 1.0


def test_a_tick_waits_for_the_other_robots_poses_of_the_same_tick():
    rc = make('robot1')
    rc.on_roles(TABLE)
    rc.on_other_pose('robot2', 5.0, 5.0, 1.0)
    rc.on_pose(1.0, (3.0, -1.0, math.pi / 2))
    threading.Timer(0.05, rc.on_other_pose, ('robot2', 6.0, 6.0, 1.05)).start()
    assert rc.wait_for_inputs(1.05, 5.0) == []
    assert {o.name: o.x for o in rc.view.obstacles(upto=1.05)}['robot2'] == 6.0


def test_a_tick_of_team_poses_takes_the_others_poses_and_the_table_of_its_epoch():
    """/team/poses (README "Tick order"): the others' poses come with the tick, and a table
    that arrived early comes into force only at the tick that carries its epoch; the tick is
    owed a table it does not have yet."""
    rc = make('robot1')
    rc.on_roles(TABLE)
    tick = rc.on_tick(1.0, (3.0, -1.0, 1.6), [('robot0', 4.0, 0.0, 1.0)], 1)
    assert (tick.role, tick.epoch) == (1, 1)
    assert [(o.name, o.x) for o in rc.view.obstacles(upto=1.0) if o.kind == 'robot'] == [
        ('robot0', 4.0)]
    assert rc.on_roles(RoleTable(epoch=2, slots=('robot1', 'robot2', 'robot3', ''))) == []
    assert rc.heartbeat()['epoch'] == 1                   # held until its tick
    tick = rc.on_tick(1.033, (3.0, -1.0, 1.6), [], 1)
    assert (tick.role, tick.epoch) == (1, 1)
    assert rc.wait_for_inputs(1.067, 0.01, others=False, epoch=3) == ['roles']
    tick = rc.on_tick(1.067, (3.0, -1.0, 1.6), [], 2)
    assert (tick.role, tick.epoch) == (0, 2)
    assert tick.notes[0] == (False, 'role 1 -> 0 (epoch 2)')


def test_a_tick_without_our_pose_still_brings_the_table_of_its_epoch_into_force():
    """Localization lost (not in /team/poses): no command, but the role manager's table is
    taken up at the same tick as by every other robot, so the heartbeats say the robot has
    lost its role."""
    rc = make('robot3')
    rc.on_roles(TABLE)
    rc.act_on(1)
    rc.on_roles(RoleTable(epoch=2, slots=('robot0', 'robot1', 'robot2', '')))
    assert rc.heartbeat()['role'] == 3
    assert rc.act_on(2) == [(False, 'role 3 -> -1 (epoch 2)')]
    assert (rc.heartbeat()['role'], rc.heartbeat()['epoch']) == (-1, 2)
