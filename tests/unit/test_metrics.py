"""Tests of the run metrics (formation_sim.metrics) on synthetic runs."""
import math

import numpy as np
import pytest

from formation_sim import metrics
from formation_sim.runlog import Run, States, Track
from formation_control.scenario import Event, Slot

DT = 0.02
SLOT = Slot(1.0, math.pi)          # one follower, 1 m straight behind


def make_run(t_end=40.0, kill_at=None, lag=None, drop=()):
    """Leader robot0 drives along +x at 0.1 m/s; robot1 follows 1 m behind (plus ``lag(t)``
    metres further back). robot1 is killed (stops and stops reporting) at ``kill_at``.
    Reports (heartbeats and states) of robot1 in the ``drop`` windows are lost."""
    t = np.arange(0.0, t_end + 1e-9, DT)
    x0 = 0.1 * t
    x1 = x0 - 1.0 - (lag(t) if lag else 0.0)
    if kill_at is not None:
        x1 = np.where(t < kill_at, x1, np.interp(kill_at, t, x1))
    run = Run()
    zero = np.zeros_like(t)
    run.ground_truth = {'robot0': Track(t, x0, zero, zero, zero, zero),
                        'robot1': Track(t, x1, zero, zero, zero, zero)}
    for r, role in (('robot0', 0), ('robot1', 1)):
        alive = np.ones_like(t, bool)
        if r == 'robot1':
            if kill_at is not None:
                alive &= t < kill_at
            for a, b in drop:
                alive &= ~((t >= a) & (t < b))
        ts = t[alive]
        run.heartbeats += [(float(s), r, role, 1, 0) for s in ts]
        n = len(ts)
        run.states[r] = States(ts, np.full(n, role), np.ones(n), ['tracking'] * n, [''] * n,
                               *(np.zeros(n) for _ in range(5)))
    run.roles = [(0.0, 1, ('robot0', 'robot1'), ())]
    if kill_at is not None:
        run.roles.append((kill_at + 0.16, 2, ('robot0', ''), ()))
    return run


def timeline(run, events=()):
    return metrics.Timeline(run, ['robot0', 'robot1'], 2, metrics.down_intervals(events))


def test_slot_error_and_reformation_time():
    # robot1 starts 0.5 m behind its slot and closes the gap at 0.05 m/s: within 5 cm at 9 s
    run = make_run(lag=lambda t: np.maximum(0.0, 0.5 - 0.05 * t))
    tl = timeline(run)
    err = metrics.slot_errors(tl, [SLOT])
    assert np.nanmax(err[1, tl.t <= 0.01]) == pytest.approx(0.5, abs=1e-6)
    assert np.all(np.isnan(err[0]))                       # the leader has no slot error
    assert metrics.reformation_time(tl, err, 0.0) == pytest.approx(9.0, abs=DT + 1e-9)
    # a disturbance inside the hold window restarts the 5 s count
    run = make_run(lag=lambda t: np.where((t > 12) & (t < 13), 0.2, 0.0))
    tl = timeline(run)
    err = metrics.slot_errors(tl, [SLOT])
    assert metrics.reformation_time(tl, err, 10.0) == pytest.approx(3.0, abs=DT + 1e-9)
    # never re-formed
    run = make_run(lag=lambda t: np.full_like(t, 0.3))
    assert metrics.reformation_time(timeline(run), metrics.slot_errors(timeline(run), [SLOT]),
                                    0.0) is None


def test_killed_robot_has_no_role_from_its_kill():
    run = make_run(kill_at=20.0)
    events = [Event(20.0, 'kill', 'robot1')]
    tl = timeline(run, events)
    assert tl.roles_at(19.9) == ['robot0', 'robot1']
    assert tl.roles_at(20.0) == ['robot0', '']
    err = metrics.slot_errors(tl, [SLOT])
    assert np.nanmax(err[1]) < 1e-9                       # no error while it stood still
    # without the kill event its stale reports would count it for STALE seconds
    tl_blind = timeline(run)
    assert tl_blind.roles_at(20.2) == ['robot0', 'robot1']
    assert metrics.detection_latency(run, 'robot1', 20.0) == pytest.approx(0.16 + DT, abs=1e-6)


def test_lost_reports_shorter_than_stale_keep_the_role():
    run = make_run(drop=[(10.0, 10.3)])
    tl = timeline(run)
    j = (tl.t > 10.0) & (tl.t < 10.3)
    assert np.all(tl.role[1, j] == 1)


def test_down_intervals_pair_kills_with_launches():
    ev = [Event(10, 'kill', 'a'), Event(15, 'kill', 'b'), Event(20, 'launch', 'a'),
          Event(30, 'kill', 'a'), Event(35, 'kill_node', '/team/role_manager')]
    assert metrics.down_intervals(ev) == [('a', 10, 20), ('b', 15, math.inf),
                                          ('a', 30, math.inf)]


def test_timeline_only_where_every_ground_truth_was_recorded():
    run = make_run()
    g = run.ground_truth['robot1']
    keep = g.t <= 30.0                        # the bag lost robot1's last 10 s
    run.ground_truth['robot1'] = Track(*(a[keep] for a in (g.t, g.x, g.y, g.theta, g.v, g.w)))
    tl = timeline(run)
    assert tl.t[-1] == pytest.approx(30.0)
    assert np.nanmax(metrics.slot_errors(tl, [SLOT])) < 1e-9


def test_slot_error_follows_the_leader_heading():
    """Eq. 3.6 - 3.7: the slot (l, phi) turns with the leader. Leader heading +y (90 deg), slot
    (1 m, 135 deg): 1 m at 225 deg in the world, behind and to the right of the leader."""
    run = make_run()
    t = run.ground_truth['robot0'].t
    zero, h = np.zeros_like(t), math.sqrt(0.5)
    run.ground_truth['robot0'] = Track(t, zero, 0.1 * t, np.full_like(t, math.pi / 2), zero, zero)
    run.ground_truth['robot1'] = Track(t, np.full_like(t, -h + 0.3), 0.1 * t - h, zero, zero,
                                       zero)
    err = metrics.slot_errors(timeline(run), [Slot(1.0, math.radians(135))])
    assert np.nanmin(err[1]) == pytest.approx(0.3, abs=1e-12)
    assert np.nanmax(err[1]) == pytest.approx(0.3, abs=1e-12)
