"""formation_control.team_view: the role, leader state and obstacles one controller acts on."""
from types import SimpleNamespace

from formation_control.posture import LeaderState
from formation_control.roles import RoleTable
from formation_control.team_view import TeamView

ROBOTS = ['robot0', 'robot1', 'robot2', 'robot3', 'robot4']   # join order; 4 roles
RR = 0.105


def view(name='robot2', static_roles=False, obstacles=((5.0, 5.0, 0.14),)):
    return TeamView(name, ROBOTS, 4, RR, obstacles, static_roles)


def table(epoch, slots, standby=()):
    return RoleTable(epoch=epoch, slots=slots, standby=standby)


STATE = LeaderState(1.0, 2.0, 0.5, 0.2, 0.05)


# -- role and epoch -------------------------------------------------------------------------
def test_no_role_before_any_table_unless_static_roles():
    assert view().role_epoch() == (-1, 0)
    assert view(static_roles=True).role_epoch() == (2, 0)         # the join order
    assert view('robot4', static_roles=True).role_epoch() == (-1, 0)   # beyond the 4 roles


def test_role_and_epoch_from_the_newest_table():
    v = view(static_roles=True)
    assert v.on_roles(table(3, ['robot1', 'robot2', 'robot3', ''])) == (2, 1)
    assert v.role_epoch() == (1, 3)
    assert v.on_roles(table(4, ['robot1', 'robot3', '', ''], ['robot2'])) == (1, -1)
    assert v.role_epoch() == (-1, 4)                               # on standby: no role


def test_an_older_table_is_ignored():
    """A late table (older epoch) must not take the robot back to an old role (and must not
    raise: the controller's on_roles used to hit an unassigned local there)."""
    v = view()
    v.on_roles(table(5, ['robot2', 'robot0', 'robot1', 'robot3']))
    assert v.on_roles(table(4, ['robot0', 'robot1', 'robot2', 'robot3'])) is None
    assert v.role_epoch() == (0, 5)
    assert v.leader_robot() == 'robot2'


def test_the_same_epoch_again_replaces_the_table():
    v = view()
    v.on_roles(table(5, ['robot0', 'robot1', 'robot2', 'robot3']))
    assert v.on_roles(table(5, ['robot0', 'robot1', 'robot2', 'robot3'])) == (2, 2)
    assert v.role_epoch() == (2, 5)


def test_with_ticks_a_table_comes_into_force_at_the_tick_that_carries_its_epoch():
    """README "Tick order": a table the role manager published during tick k (epoch 5) is taken
    up at tick k + 1, whose /team/poses carries epoch 5, whenever it arrived."""
    v = view()
    v.on_roles(table(4, ['robot0', 'robot1', 'robot2', 'robot3']))
    assert v.act_on(4) == (2, 2)
    assert v.on_roles(table(5, ['robot1', 'robot2', 'robot3', ''])) == (2, 2)   # early: held
    assert v.role_epoch() == (2, 4)
    assert v.owed(1.0, 0.9, 0.8, others=False, epoch=5) == []      # it is here already
    assert v.act_on(5) == (2, 1) and v.role_epoch() == (1, 5)
    assert v.act_on(-1) == (1, 1)             # no role manager heard: the newest


def test_with_ticks_a_tick_is_owed_the_table_of_its_epoch():
    v = view()
    v.on_roles(table(4, ['robot0', 'robot1', 'robot2', 'robot3']))
    assert v.owed(1.0, 0.9, 0.8, others=False, epoch=5) == ['roles']
    assert v.owed(1.0, 0.9, 0.8, others=False, epoch=4) == []
    assert v.owed(1.0, None, None, others=False, epoch=5) == ['roles']   # also at the first
    assert v.act_on(5) == (2, 2)              # (given up waiting: the newest up to 5)
    assert v.role_epoch() == (2, 4)


def test_takes_role_table_messages_too():
    msg = SimpleNamespace(epoch=2, slots=['robot2', 'robot0', '', ''], standby=[])
    v = view()
    assert v.on_roles(msg) == (-1, 0)
    assert v.role_epoch() == (0, 2)


# -- leader state ---------------------------------------------------------------------------
def test_only_the_current_leaders_state_counts():
    v = view()
    v.on_roles(table(1, ['robot0', 'robot1', 'robot2', 'robot3']))
    v.on_leader_state('robot1', 3.0, STATE)      # not the leader (e.g. the one before)
    assert v.leader_state() == (None, None)
    v.on_leader_state('robot0', 3.1, STATE)
    assert v.leader_state() == (STATE, 3.1)
    v.on_roles(table(2, ['robot1', 'robot2', 'robot3', '']))   # robot0 failed
    assert v.leader_state() == (STATE, 3.0)         # robot0's no longer counts; robot1's does
    v.on_leader_state('robot1', 3.2, STATE)
    assert v.leader_state() == (STATE, 3.2)


def test_without_a_table_the_join_orders_first_robot_leads():
    v = view()
    v.on_leader_state('robot1', 1.0, STATE)
    assert v.leader_state() == (None, None)
    v.on_leader_state('robot0', 1.5, STATE)
    assert v.leader_state() == (STATE, 1.5)


def test_a_robot_ignores_its_own_leader_state():
    v = view('robot0')
    v.on_roles(table(1, ['robot0', 'robot1', 'robot2', 'robot3']))
    v.on_leader_state('robot0', 1.0, STATE)
    assert v.leader == {} and v.leader_state() == (None, None)


def test_no_leader_while_role_0_is_vacant():
    v = view()
    v.on_roles(table(1, ['', '', '', '']))
    v.on_leader_state('robot0', 1.0, STATE)
    assert v.leader_robot() == '' and v.leader_state() == (None, None)


# -- obstacles ------------------------------------------------------------------------------
def by_name(obstacles):
    return {o.name: o for o in obstacles}


def test_static_discs_come_first():
    v = view(obstacles=[(5.0, 5.0, 0.14), (1.0, -2.0, 0.3)])
    v.on_pose('robot0', 0.0, 0.0, 1.0)
    obs = v.obstacles()
    assert [(o.name, o.x, o.y, o.radius, o.kind) for o in obs[:2]] == [
        ('obstacle0', 5.0, 5.0, 0.14, 'static'), ('obstacle1', 1.0, -2.0, 0.3, 'static')]
    assert obs[2].name == 'robot0'


def test_other_robots_are_robots_before_any_table():
    v = view()
    v.on_pose('robot0', 1.0, 2.0, 1.0)
    v.on_pose('robot4', 3.0, 4.0, 1.0)
    obs = by_name(v.obstacles())
    assert (obs['robot0'].x, obs['robot0'].y, obs['robot0'].radius) == (1.0, 2.0, RR)
    assert obs['robot0'].kind == obs['robot4'].kind == 'robot'


def test_robots_out_of_the_table_are_failed():
    v = view()
    for k, r in enumerate(ROBOTS):
        v.on_pose(r, float(k), 0.0, 1.0)
    v.on_roles(table(2, ['robot1', 'robot2', 'robot3', 'robot4'], []))
    obs = by_name(v.obstacles())
    assert 'robot2' not in obs                        # itself
    assert obs['robot0'].kind == 'failed'             # neither in a slot nor on standby
    assert obs['robot1'].kind == obs['robot3'].kind == obs['robot4'].kind == 'robot'
    v.on_roles(table(3, ['robot1', 'robot2', 'robot3', 'robot4'], ['robot0']))
    assert by_name(v.obstacles())['robot0'].kind == 'robot'     # back, on standby
    assert by_name(v.obstacles())['robot0'].radius == RR


def test_the_last_pose_of_each_robot_counts():
    v = view()
    v.on_pose('robot1', 1.0, 1.0, 1.0)
    v.on_pose('robot1', 2.0, 3.0, 1.1)
    v.on_pose('robot2', 9.0, 9.0, 1.1)       # its own pose is no obstacle
    obs = by_name(v.obstacles())
    assert (obs['robot1'].x, obs['robot1'].y) == (2.0, 3.0)
    assert set(obs) == {'obstacle0', 'robot1'}



# -- the tick order ------------------------------------------------------------------------
def test_at_a_tick_the_previous_ticks_leader_state_and_this_ticks_poses_count():
    v = view()
    v.on_roles(table(1, ['robot0', 'robot1', 'robot2', 'robot3']))
    later = LeaderState(9.0, 9.0, 0.0, 0.2, 0.0)
    v.on_leader_state('robot0', 1.0, STATE)
    v.on_pose('robot1', 1.0, 1.0, 1.0)
    # the leader's state of tick 1.1 arrives before our own pose of 1.1: it changes nothing
    # at tick 1.1, whose leader state is the one of 1.0; at 1.2 it counts
    v.on_leader_state('robot0', 1.1, later)
    assert v.leader_state(before=1.1) == (STATE, 1.0)
    assert v.leader_state(before=1.2) == (later, 1.1)
    # poses count up to the tick, not beyond
    v.on_pose('robot1', 5.0, 5.0, 1.1)
    v.on_pose('robot1', 7.0, 7.0, 1.2)
    assert by_name(v.obstacles(upto=1.1))['robot1'].x == 5.0
    assert by_name(v.obstacles(upto=1.0))['robot1'].x == 1.0
    v.on_pose('robot3', 2.0, 2.0, 1.2)
    assert 'robot3' not in by_name(v.obstacles(upto=1.1))    # no pose by then


def test_a_late_older_state_does_not_replace_a_newer_one():
    v = view()
    v.on_leader_state('robot0', 1.1, STATE)
    v.on_leader_state('robot0', 1.0, LeaderState(0.0, 0.0, 0.0, 0.0, 0.0))
    assert v.leader_state(before=2.0) == (STATE, 1.1)


def test_no_state_is_owed_of_a_tick_that_carried_no_pose_of_the_leader():
    """The leader acts on its pose only: a tick without it (localization lost, the camera
    missed it) has no state of it to wait for."""
    v = view()
    v.on_roles(table(1, ['robot0', 'robot1', 'robot2', 'robot3']))
    v.on_pose('robot0', 0.0, 0.0, 1.0)
    v.on_leader_state('robot0', 1.0, STATE)
    v.on_pose('robot0', 0.0, 0.0, 1.1)
    assert v.owed(1.2, 1.1, 1.0, others=False) == ['leader']     # it had its pose at 1.1
    v.on_leader_state('robot0', 1.1, STATE)
    assert v.owed(1.3, 1.2, 1.1, others=False) == []             # the tick of 1.2 had none


def test_a_new_leader_owes_its_state_of_the_tick_it_took_the_lead_at():
    """With ticks, at a leader change the follower waits for the new leader's first state as
    for a leader's regular one: without, whether it was in decided, by the machine's load,
    whether the follower tracked or waited at that tick (E3-2 with a unit-test run beside it:
    one tick of waiting, re-formed 48.28 s after a switch instead of 48.25 s)."""
    v = view()                                                   # robot2
    v.on_roles(table(1, ['robot0', 'robot1', 'robot2', 'robot3']))
    v.on_roles(table(2, ['robot1', 'robot2', 'robot3', '']))
    v.act_on(1)                                                  # tick 1.0: robot0 leads
    v.on_leader_state('robot0', 1.0, STATE)
    for t in (1.0, 1.1):
        v.on_pose('robot1', 0.0, 0.0, t)
    v.act_on(2)                                                  # tick 1.1: robot1 leads
    assert v.owed(1.2, 1.1, 1.0, others=False) == ['leader']     # its state of 1.1
    v.on_leader_state('robot1', 1.1, STATE)
    assert v.owed(1.2, 1.1, 1.0, others=False) == []
    v.on_pose('robot1', 0.0, 0.0, 1.2)
    v.act_on(2)                                                  # tick 1.2: robot1 led before
    assert v.owed(1.3, 1.2, 1.1, others=False) == ['leader']     # now as a regular sender
    v.on_pose('robot1', 0.0, 0.0, 1.3)
    v.act_on(2)                                  # tick 1.3: it sent nothing of 1.2 (failed)
    assert v.owed(1.4, 1.3, 1.2, others=False) == []             # waited for once, no more


def test_a_non_finite_pose_of_another_robot_is_no_pose():
    """A localization that lost a robot and sent NaN: no NaN obstacle, and no state owed of a
    tick the leader had no finite pose of (it acts on none: RobotController.on_pose), which a
    linked leader would otherwise make the follower wait for, LINKED_WAIT long."""
    v = view()
    v.on_roles(table(1, ['robot0', 'robot1', 'robot2', 'robot3']))
    v.on_pose('robot0', 0.0, 0.0, 1.0)
    v.on_leader_state('robot0', 1.0, STATE)
    v.on_pose('robot0', float('nan'), 0.0, 1.1)
    v.on_pose('robot3', 0.5, float('inf'), 1.1)
    assert v.owed(1.2, 1.1, 1.0, others=False) == []
    assert [(o.name, o.x, o.y) for o in v.obstacles() if o.name.startswith('robot')] == [
        ('robot0', 0.0, 0.0)]


def test_a_tick_is_owed_the_leaders_previous_state_and_the_others_poses_of_regular_senders():
    v = view()                                         # robot2
    v.on_roles(table(1, ['robot0', 'robot1', 'robot2', 'robot3']))
    assert v.owed(1.0, None, None) == []               # our first pose: nothing expected
    v.on_pose('robot1', 0.0, 0.0, 1.0)
    v.on_pose('robot3', 0.0, 0.0, 1.0)
    v.on_leader_state('robot0', 1.0, STATE)
    # tick 1.1 (previous 1.0, earlier 0.9): robot1 and robot3 sent poses at 1.0, so owe 1.1;
    # the leader's state of 1.0 is in, and it never sent one at 0.9 anyway
    assert sorted(v.owed(1.1, 1.0, 0.9)) == ['robot1', 'robot3']
    v.on_pose('robot1', 0.0, 0.0, 1.1)
    v.on_pose('robot3', 0.0, 0.0, 1.1)
    assert v.owed(1.1, 1.0, 0.9) == []
    # tick 1.2: the leader led at 1.0 and had its pose at 1.1, so it owes its state of 1.1
    for t in (1.1, 1.2):
        v.on_pose('robot0', 0.0, 0.0, t)
    v.on_pose('robot1', 0.0, 0.0, 1.2)
    v.on_pose('robot3', 0.0, 0.0, 1.2)
    assert v.owed(1.2, 1.1, 1.0) == ['leader']
    v.on_leader_state('robot0', 1.1, STATE)
    assert v.owed(1.2, 1.1, 1.0) == []
    # tick 1.4: robot3 and the leader went silent after 1.2 and 1.1: nothing owed by them
    v.on_pose('robot1', 0.0, 0.0, 1.3)
    v.on_pose('robot1', 0.0, 0.0, 1.4)
    assert v.owed(1.4, 1.3, 1.2) == []
    # on standby no leader state is owed
    v.on_roles(table(2, ['robot0', 'robot1', '', 'robot3'], ['robot2']))
    v.on_leader_state('robot0', 1.4, STATE)
    assert v.owed(1.6, 1.5, 1.4) == []
