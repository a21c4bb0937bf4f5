"""Replay regression tests on the recorded runs in bags/ (bags/README.md), without ROS.

Each bag's recorded inputs are fed to the ROS-free cores (formation_sim.replay, which says what
each tick is fed and why):

* every controller (``robot_controller.RobotController``, the core nodes/controller wraps)
  gives, at every recorded tick, the command it recorded (controller/state: v, w, role,
  epoch) within TOL, and every recorded mobile_base/cmd_vel is one of its commands, in order;
* the role manager's core (``membership.RoleManager``) gives, from the recorded heartbeats,
  the recorded sequence of role tables (epoch, slots, standby, mode), each at the recorded
  stamp.

The cores are deterministic, so nothing but float formatting separates replay from recording:
TOL is the issue's bound. A changed gain or rule makes these fail (the ``changed_*`` tests:
the same replay with a core whose gain or rule differs).
"""
import dataclasses
import functools
import os

import pytest

from formation_control.membership import RoleManager
from formation_control.profiles import get_profile
from formation_control.robot_controller import RobotController
from formation_sim import replay
from formation_sim.bagcheck import load_scenario
from formation_sim.bagio import topics

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BAGS = os.path.join(ROOT, 'bags')
NAMES = ['s4_leader_failure', 's3_4_rotate', 'e4_leader_failure_hil']
TOL = 1e-6          # [m/s], [rad/s]: recorded and replayed commands (issue 13)
MIN_TICKS = 1800    # ticks of each robot in each bag: at least 60 s at 30 Hz (killed at 60 s)


def bag_path(name):
    return os.path.join(BAGS, name + '.bag')


@functools.lru_cache(maxsize=None)
def load(name):
    """(scenario, replay.Recording) of bag ``name`` (read once per session)."""
    path = bag_path(name)
    scn = load_scenario(path, topics(path))
    return scn, replay.load(path, scn.robots)


@pytest.fixture(scope='module', params=NAMES)
def recorded(request):
    """(name, scenario, replay.Recording) of one bag."""
    return (request.param,) + load(request.param)


def test_every_controller_reproduces_its_recorded_commands(recorded):
    name, scn, rec = recorded
    for robot in scn.robots:
        ticks = replay.replay_controller(rec, scn, robot)
        bad, n = replay.compare_states(rec, robot, ticks, TOL)
        assert n >= MIN_TICKS and not bad, (
            '%s %s: %d of %d ticks not reproduced within %g; first (t, recorded (role, epoch, '
            'v, w), replayed): %s' % (name, robot, len(bad), n, TOL, bad[:3]))
        bad_cmd, matched, stops = replay.compare_cmd_vel(rec, robot, ticks, TOL)
        recorded_cmds = len(rec.cmds[robot])
        assert not bad_cmd, ('%s %s: %d recorded cmd_vel are no replayed command: %s'
                             % (name, robot, len(bad_cmd), bad_cmd[:3]))
        # what the bag kept of the commands: all but a few (lost by rosbag) and the stops
        assert matched + stops == recorded_cmds and matched >= 0.99 * n, (name, robot, matched)


def test_the_role_manager_reproduces_the_recorded_role_tables(recorded):
    name, scn, rec = recorded
    want = replay.recorded_tables(rec)
    got = replay.replay_role_manager(rec, scn)
    assert len(want) >= 2, (name, want)     # the start, and a failure or a rotation
    assert [t.key() for t in got] == [t.key() for t in want], name
    # each stamp when the bag holds what it was decided from (replay module docstring): all
    # but the start's and a relaunch's at most
    known = replay.stamps_recorded(rec, want, scn.robots)
    assert sum(known) >= len(want) - 2, (name, known)
    assert ([g.stamp for g, k in zip(got, known) if k]
            == pytest.approx([w.stamp for w, k in zip(want, known) if k], abs=1e-6)), name


def test_each_bag_is_small_and_holds_its_scenario():
    sizes = {n: os.path.getsize(bag_path(n)) for n in NAMES}
    assert all(s <= 5 * 2 ** 20 for s in sizes.values()), sizes
    assert sum(sizes.values()) <= 20 * 2 ** 20, sizes
    for n in NAMES:
        present = topics(bag_path(n))
        assert load_scenario(bag_path(n), present).robots, n


# -- the same replays with a changed gain or rule must fail ----------------------------------

def changed_gain_factory(**gains):
    """RobotController factory for a scenario whose controller gains differ by ``gains``."""
    def factory(name, scn, profile, *args):
        changed = dataclasses.replace(scn, controller=dict(scn.controller, **gains))
        return RobotController(name, changed, profile, *args)
    return factory


@pytest.mark.parametrize('gain', ['b', 'eps'])
def test_a_changed_tracking_gain_is_not_reproduced(gain):
    scn, rec = load('s4_leader_failure')
    value = dict(get_profile(scn.profile).gains, **scn.controller)[gain] * 1.01
    ticks = replay.replay_controller(rec, scn, 'robot1', changed_gain_factory(**{gain: value}))
    bad, n = replay.compare_states(rec, 'robot1', ticks, TOL)
    # (in steady state the errors, and so what the gains multiply, are about 1e-7 m: the
    # change shows where the team moves off its slots, at the start and after the failure)
    assert len(bad) >= 100, (gain, len(bad), n)


class FormerLeaderSecond(RoleManager):
    """A changed rotation rule: the former leader goes to role 1, not to the last role."""

    def __init__(self, *args, **kw):
        super().__init__(*args, **kw)
        assigner = self.assigner

        def rotate():
            t = assigner.table
            members = t.members
            if len(members) < 2:
                return t
            slots = (members[1], members[0]) + members[2:]
            return assigner._commit(slots + ('',) * (t.n_roles - len(members)), t.standby)
        assigner.rotate = rotate


class SlowerDetector(RoleManager):
    """A changed failure rule: twice the failure timeout."""

    def __init__(self, *args, failure_timeout, **kw):
        super().__init__(*args, failure_timeout=2 * failure_timeout, **kw)


@pytest.mark.parametrize('name, factory', [('s3_4_rotate', FormerLeaderSecond),
                                           ('s4_leader_failure', SlowerDetector)])
def test_a_changed_role_rule_is_not_reproduced(name, factory):
    scn, rec = load(name)
    want = replay.recorded_tables(rec)
    got = replay.replay_role_manager(rec, scn, factory)
    assert ([(t.key(), round(t.stamp, 6)) for t in got]
            != [(t.key(), round(t.stamp, 6)) for t in want])
