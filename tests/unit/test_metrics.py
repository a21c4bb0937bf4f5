"""Tests of the run metrics (formation_sim.metrics) on synthetic runs."""
import math

import numpy as np
import pytest

from formation_sim import metrics
from formation_sim.runlog import Run, States, Track
from formation_control.profiles import get_profile
from formation_control.scenario import Event, Slot
from formation_control.trajectories import make_trajectory

DT = 0.02
SLOT = Slot(1.0, math.pi)          # one follower, 1 m straight behind
DETECTED = 0.16                    # [s] after the kill, the role manager's table without robot1


def make_run(t_end=40.0, kill_at=None, lag=None, drop=(), detected=True):
    """Leader robot0 drives along +x at 0.1 m/s; robot1 follows 1 m behind (plus ``lag(t)``
    metres further back). robot1 is killed (stops and stops reporting) at ``kill_at``; the role
    manager publishes a table without it DETECTED s later, unless not ``detected``.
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
        add_reports(run, r, t[alive], role, 1)
    run.roles = [(0.0, 1, ('robot0', 'robot1'), ())]
    if kill_at is not None and detected:
        run.roles.append((kill_at + DETECTED, 2, ('robot0', ''), ()))
    return run


def add_reports(run, robot, ts, role, epoch):
    """Heartbeats and controller states of robot at the stamps ts."""
    run.heartbeats += [(float(s), robot, role, epoch, 0) for s in ts]
    n = len(ts)
    new = States(np.asarray(ts, float), np.full(n, role), np.full(n, epoch), ['tracking'] * n,
                 [''] * n, *(np.zeros(n) for _ in range(5)))
    old = run.states.get(robot)
    if old is not None:
        new = States(*(np.concatenate([a, b]) if isinstance(a, np.ndarray) else a + b
                       for a, b in zip(vars(old).values(), vars(new).values())))
    run.states[robot] = new


def timeline(run):
    return metrics.Timeline(run, ['robot0', 'robot1'], 2)


def test_slot_error_and_reformation_time():
    # robot1 starts 0.5 m behind its slot and closes the gap at 0.05 m/s: within 5 cm at 9 s
    run = make_run(lag=lambda t: np.maximum(0.0, 0.5 - 0.05 * t))
    tl = timeline(run)
    err = metrics.slot_errors(tl, [SLOT])
    assert np.nanmax(err[1, tl.t <= 0.01]) == pytest.approx(0.5, abs=1e-6)
    assert np.all(np.isnan(err[0]))                       # the leader has no slot error
    assert metrics.reformation_time(tl, err, 0.0) == pytest.approx(9.0, abs=DT + 1e-9)
    # a looser tolerance: within 0.2 m at 6 s
    assert metrics.reformation_time(tl, err, 0.0, tol=0.2) == pytest.approx(6.0, abs=DT + 1e-9)
    # a disturbance inside the hold window restarts the 5 s count
    run = make_run(lag=lambda t: np.where((t > 12) & (t < 13), 0.2, 0.0))
    tl = timeline(run)
    err = metrics.slot_errors(tl, [SLOT])
    assert metrics.reformation_time(tl, err, 10.0) == pytest.approx(3.0, abs=DT + 1e-9)
    # never re-formed
    run = make_run(lag=lambda t: np.full_like(t, 0.3))
    assert metrics.reformation_time(timeline(run), metrics.slot_errors(timeline(run), [SLOT]),
                                    0.0) is None


def test_a_killed_robot_keeps_its_role_until_the_role_manager_drops_it():
    run = make_run(kill_at=20.0)
    tl = timeline(run)
    assert tl.roles_at(19.9) == ['robot0', 'robot1']
    assert tl.roles_at(20.1) == ['robot0', 'robot1']      # dead, but not yet noticed
    assert tl.roles_at(20.0 + DETECTED + 0.01) == ['robot0', '']
    assert metrics.detection_latency(run, 'robot1', 20.0) == pytest.approx(DETECTED + DT,
                                                                           abs=1e-6)
    # a stamp the runner heard itself, later than the bag's last report, counts
    assert metrics.detection_latency(run, 'robot1', 20.0, heard=[20.0]) == pytest.approx(
        DETECTED, abs=1e-6)


def test_a_failure_the_role_manager_never_notices_is_never_a_vacancy():
    """Roles come from what was published, never from the scripted kill time: without a table
    dropping robot1, it holds role 1 to the end and the team never re-forms."""
    run = make_run(kill_at=20.0, detected=False)
    tl = timeline(run)
    assert tl.roles_at(39.0) == ['robot0', 'robot1']
    assert metrics.detection_latency(run, 'robot1', 20.0) is None
    err = metrics.slot_errors(tl, [SLOT])
    assert np.nanmax(err[1, tl.t > 30.0]) > 1.0           # it stood still: far off its slot
    assert metrics.reformation_time(tl, err, 20.0) is None


def test_lost_reports_keep_the_role_of_a_listed_robot():
    run = make_run(drop=[(10.0, 15.0)])                   # longer than STALE
    tl = timeline(run)
    j = (tl.t > 10.0) & (tl.t < 15.0)
    assert np.all(tl.role[1, j] == 1)


def test_a_role_change_the_bag_lost_is_put_at_the_tables_stamp():
    tables = [(0.0, 1, ('a', 'b', 'c'), ()), (5.0, 2, ('a', 'c', ''), ())]
    t = np.arange(0.0, 10.0, 0.05)
    # c's reports from 4 s to 6 s were lost: it acted on role 2 (epoch 1), then on role 1
    rep = np.array([(s, 2, 1) for s in t if s < 4.0] + [(s, 1, 2) for s in t if s >= 6.0])
    roles = metrics.acted_roles(t, 'c', rep, tables)
    assert np.all(roles[(t >= 5.0) & (t < 6.0)] == 1) and np.all(roles[(t > 4.0) & (t < 5.0)] == 2)
    # nothing lost: the change is where its first report on the new table is
    rep = np.array([(s, 2, 1) for s in t if s < 5.1] + [(s, 1, 2) for s in t if s >= 5.1])
    roles = metrics.acted_roles(t, 'c', rep, tables)
    assert roles[np.searchsorted(t, 5.05)] == 2 and roles[np.searchsorted(t, 5.1)] == 1


def test_a_dropped_robot_still_acting_on_a_role_is_shown_on_it():
    """A robot no longer in the table has no role, unless it reports acting on one after the
    table (a conflict to be seen, not hidden)."""
    tables = [(0.0, 1, ('a', 'b'), ()), (5.0, 2, ('a', ''), ())]
    t = np.arange(0.0, 10.0, 0.05)
    dead = np.array([(s, 1, 1) for s in t if s < 4.9])
    assert np.all(metrics.acted_roles(t, 'b', dead, tables)[t >= 5.0] == -1)
    stubborn = np.array([(s, 1, 1) for s in t])
    assert np.all(metrics.acted_roles(t, 'b', stubborn, tables)[t >= 5.1] == 1)


def test_before_any_table_a_silent_robot_has_no_role_after_stale():
    t = np.arange(0.0, 10.0, 0.05)
    rep = np.array([(s, 1, 0) for s in t if s < 2.0])
    roles = metrics.acted_roles(t, 'b', rep, [])
    assert roles[np.searchsorted(t, 4.9)] == 1 and roles[np.searchsorted(t, 5.1)] == -1


def test_join_time_of_a_launched_robot():
    run = make_run(kill_at=10.0)
    t = np.round(np.arange(30.0, 40.0, DT), 6)
    add_reports(run, 'robot1', t[t < 30.5], -1, 2)         # up, waiting for the role manager
    add_reports(run, 'robot1', t[t >= 30.5], 1, 3)         # acting on the table of 30.48
    run.roles.append((30.48, 3, ('robot0', 'robot1'), ()))
    assert metrics.join_time(run, 'robot1', 30.0) == pytest.approx(0.5, abs=1e-6)
    assert timeline(run).roles_at(35.0) == ['robot0', 'robot1']
    run.roles.pop()                                        # the role manager never took it
    assert metrics.join_time(run, 'robot1', 30.0) is None
    # standby counts, on its table's epoch
    run.roles.append((30.48, 3, ('robot0', ''), ('robot1',)))
    run.heartbeats.append((30.49, 'robot1', -1, 3, 0))
    assert metrics.join_time(run, 'robot1', 30.0) == pytest.approx(0.49, abs=1e-6)


def test_a_gap_in_the_ground_truth_is_not_measured():
    run = make_run()
    g = run.ground_truth['robot1']
    keep = (g.t < 10.0) | (g.t > 13.0)                    # the bag lost 3 s of robot1
    run.ground_truth['robot1'] = Track(*(a[keep] for a in (g.t, g.x, g.y, g.theta, g.v, g.w)))
    tl = timeline(run)
    gap = (tl.t > 9.99) & (tl.t < 13.01)                 # between the samples 9.98 and 13.02
    assert not tl.known[1, gap].any() and tl.known[1, ~gap].all() and tl.known[0].all()
    err = metrics.slot_errors(tl, [SLOT])
    assert np.all(np.isnan(err[1, gap])) and np.all(np.isfinite(err[1, ~gap]))
    assert tl.recorded(tl.window(5.0, 15.0)) == pytest.approx(0.7, abs=0.01)
    assert np.all(np.isnan(metrics.min_distances(tl)[gap]))
    # not measured neither breaks nor makes a re-formation: 5 s of good instants around it
    assert metrics.reformation_time(tl, err, 8.0) == pytest.approx(0.0, abs=DT + 1e-9)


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


def checks_of(run, expect, events):
    tl = timeline(run)
    err = metrics.slot_errors(tl, [SLOT])
    return metrics.evaluate(expect, tl, err, err, 1.0, np.full(len(tl.t), np.inf), 0, run=run,
                            events=events)


def test_detected_within_and_joined_within_checks():
    kill = [Event(20.0, 'kill', 'robot1')]
    ok, text = checks_of(make_run(kill_at=20.0), [{'after': 20.0, 'detected_within': 0.3}],
                         kill)[0]
    assert ok and text == 'failure of robot1 at t=20 detected 0.180 s after its last heartbeat ' \
                          '(limit 0.3 s)'
    ok, text = checks_of(make_run(kill_at=20.0), [{'after': 20.0, 'detected_within': 0.1}],
                         kill)[0]
    assert not ok
    ok, text = checks_of(make_run(kill_at=20.0, detected=False),
                         [{'after': 20.0, 'detected_within': 0.3}], kill)[0]
    assert not ok and 'detected never' in text
    run = make_run(kill_at=10.0)
    add_reports(run, 'robot1', np.arange(30.0, 40.0, DT), 1, 3)
    run.roles.append((30.0, 3, ('robot0', 'robot1'), ()))
    events = kill + [Event(30.0, 'launch', 'robot1')]
    (ok, text), = checks_of(run, [{'after': 30.0, 'joined_within': 1}], events)
    assert ok and text == 'robot1 launched at t=30 holds a role or standby 0.000 s later ' \
                          '(limit 1 s)'
    run.roles.pop()
    (ok, text), = checks_of(run, [{'after': 30.0, 'joined_within': 1}], events)
    assert not ok and 'never' in text


def test_reformed_within_tolerance():
    run = make_run(lag=lambda t: np.full_like(t, 0.1))    # 10 cm behind all along
    (ok, text), = checks_of(run, [{'after': 0.0, 'reformed_within': 1}], [])
    assert not ok and text.startswith('re-formed (within 0.05 m) never')
    (ok, text), = checks_of(run, [{'after': 0.0, 'reformed_within': 1, 'tolerance': 0.15}], [])
    assert ok and text.startswith('re-formed (within 0.15 m) 0.00 s')


# -- chattering: switches between avoiding and tracking, sign flips of w ------------------------
GENERIC = get_profile('generic')
W_BAND = metrics.FLIP_FRACTION * 2 * GENERIC.wheel_limit / GENERIC.axle   # 0.375 rad/s


def set_states(run, robot, t, mode=None, w=None, v=None, role=1):
    """robot's controller states replaced: at the stamps ``t``, ``mode(t)`` (a list),
    ``w(t)``, ``v(t)`` (arrays; default 'tracking', 0, 0) and ``role`` (a number or array)."""
    n = len(t)
    run.states[robot] = States(
        np.asarray(t, float), np.broadcast_to(role, (n,)).astype(int), np.ones(n),
        mode(t) if mode else ['tracking'] * n, [''] * n, np.zeros(n), np.zeros(n), np.zeros(n),
        v(t) if v else np.zeros(n), w(t) if w else np.zeros(n))


def every(period, a, b, t):
    """a in the first half of each ``period`` of t, b in the second (a list)."""
    return [a if (s % period) < period / 2 else b for s in t]


def test_the_flip_band_is_a_tenth_of_the_profiles_largest_angular_speed():
    assert metrics.flip_threshold(GENERIC) == pytest.approx(W_BAND)
    assert metrics.flip_threshold(get_profile('epuck2')) == pytest.approx(
        0.1 * 2 * get_profile('epuck2').wheel_limit / 0.053)


def test_mode_switches_and_w_flips_are_counted_per_robot():
    t = np.arange(0.0, 120.0, DT)
    run = make_run(t_end=120.0)
    # avoiding / tracking every 10 s: 11 switches; w +-0.5 rad/s every 30 s: 3 flips
    set_states(run, 'robot1', t, mode=lambda t: every(20.0, 'tracking', 'avoiding', t),
               w=lambda t: np.where(np.array(every(60.0, 1, -1, t)) > 0, 0.5, -0.5))
    sw = metrics.switches(run.states['robot1'], W_BAND)
    assert (sw.mode, sw.w_sign) == (11, 3) and sw.minutes == pytest.approx(2.0, abs=1e-3)
    assert sw.rates() == pytest.approx((5.5, 1.5), abs=0.01)
    # in a window: [20, 80] holds the switches at 30, 40, ..., 80 and the flips at 30 and 60
    sw = metrics.switches(run.states['robot1'], W_BAND, 20.0, 80.0)
    assert (sw.mode, sw.w_sign) == (6, 2) and sw.minutes == pytest.approx(1.0, abs=1e-3)


def test_w_inside_the_band_or_missing_is_no_flip():
    t = np.arange(0.0, 60.0, DT)
    run = make_run(t_end=60.0)
    inside = lambda t: np.where(np.arange(len(t)) % 2, 0.9, -0.9) * W_BAND    # noqa: E731
    set_states(run, 'robot1', t, w=inside)
    assert metrics.switches(run.states['robot1'], W_BAND).w_sign == 0
    outside = lambda t: np.where(np.arange(len(t)) % 2, 1.1, -1.1) * W_BAND   # noqa: E731
    set_states(run, 'robot1', t, w=outside)
    assert metrics.switches(run.states['robot1'], W_BAND).w_sign == len(t) - 1
    # a flip through the band counts once, however long w stays inside it or is NaN
    held = lambda t: np.select([t < 10, t < 20, t < 30], [1.0, 0.0, np.nan], -1.0)  # noqa: E731
    set_states(run, 'robot1', t, w=held)
    assert metrics.switches(run.states['robot1'], W_BAND).w_sign == 1


def test_other_modes_hold_the_latch_and_robots_without_a_role_do_not_count():
    t = np.arange(0.0, 60.0, DT)
    run = make_run(t_end=60.0)
    modes = ('tracking', 'waiting', 'tracking', 'holding', 'avoiding')     # 12 s each
    set_states(run, 'robot1', t, mode=lambda t: [modes[int(s // 12)] for s in t])
    assert metrics.switches(run.states['robot1'], W_BAND).mode == 1   # tracking -> avoiding
    # without a role from 20 s to 40 s: the change across that stretch is not counted
    set_states(run, 'robot1', t, mode=lambda t: every(60.0, 'tracking', 'avoiding', t),
               role=np.where((t >= 20) & (t < 40), -1, 1))
    sw = metrics.switches(run.states['robot1'], W_BAND)
    assert sw.mode == 0 and sw.minutes == pytest.approx(40.0 / 60.0, abs=1e-3)
    assert metrics.switches(None, W_BAND) == metrics.Switches(0, 0, 0.0)


REF = make_trajectory({'type': 'line', 'start': [0, 0], 'heading_deg': 0, 'speed': 0.1})


def checks_with(run, expect, profile=GENERIC):
    """evaluate() of ``expect`` on ``run``, the leader's reference ``REF`` (make_run's leader
    drives on it)."""
    tl = timeline(run)
    return metrics.evaluate(expect, tl, metrics.slot_errors(tl, [SLOT]),
                            metrics.robot_tracking_errors(tl, REF, [SLOT]), 1.0,
                            np.full(len(tl.t), np.inf), 0, run=run, profile=profile)


def test_max_switches_per_min_fails_a_chattering_robot():
    t = np.arange(0.0, 120.0, DT)
    run = make_run(t_end=120.0)
    set_states(run, 'robot1', t, mode=lambda t: every(20.0, 'tracking', 'avoiding', t))
    (ok, text), = checks_with(run, [{'max_switches_per_min': 6}])
    assert ok and text == ('switches per minute over the run: robot1 (the most) '
                           'avoiding<->tracking 5.50/min (11), w sign 0.00/min (0) in 2.00 min '
                           'with a role (limit 6/min each, |w| band 0.375 rad/s)')
    (ok, text), = checks_with(run, [{'max_switches_per_min': 5}])
    assert not ok and 'robot1 (the most) avoiding<->tracking 5.50/min' in text
    # the window and the robot
    (ok, text), = checks_with(run, [{'after': 60, 'until': 70, 'max_switches_per_min': 5}])
    assert not ok and text.startswith('switches per minute in [60, 70]: robot1') \
        and '(1)' in text
    (ok, text), = checks_with(run, [{'robot': 'robot0', 'max_switches_per_min': 0}])
    assert ok and text.startswith('switches per minute of robot0 over the run: robot0 '
                                  'avoiding<->tracking 0.00/min (0)')
    # w flips are held to the same rate, separately
    set_states(run, 'robot0', t, role=0, w=lambda t: np.where(np.sin(t) > 0, 1.0, -1.0))
    (ok, text), = checks_with(run, [{'robot': 'robot0', 'max_switches_per_min': 2}])
    assert not ok and 'w sign 19.50/min (39)' in text   # 120 s / pi


def test_max_switches_per_min_says_how_much_was_recorded_and_fails_below_half():
    t = np.arange(0.0, 120.0, DT)
    run = make_run(t_end=120.0)
    kept = t[(t < 30.0) | (t >= 100.0)]              # the bag lost both robots' states 30-100 s
    for robot, role in (('robot0', 0), ('robot1', 1)):
        set_states(run, robot, kept, role=role)
    (ok, text), = checks_with(run, [{'max_switches_per_min': 2}])
    assert not ok and text.endswith('; controller states recorded over 42 % of the time with '
                                    'a role')
    (ok, text), = checks_with(run, [{'after': 0, 'until': 40, 'max_switches_per_min': 2}])
    assert ok and text.endswith('recorded over 75 % of the time with a role')
    run.states = {}
    (ok, text), = checks_with(run, [{'max_switches_per_min': 2}])
    assert not ok and text == ('switches per minute over the run: no controller state with a '
                               'role (limit 2/min)')


# -- reverse drive far from the desired posture -------------------------------------------------
def drive(run, robot, v, lag=None):
    """robot's applied speed set to ``v(t)`` in its ground truth (and ``lag(t)`` m further
    back along x)."""
    g = run.ground_truth[robot]
    x = g.x - (lag(g.t) if lag else 0.0)
    run.ground_truth[robot] = Track(g.t, x, g.y, g.theta, v(g.t), g.w)


def between(a, b, value):
    return lambda t: np.where((t >= a) & (t < b), value, 0.1)


def test_a_robot_reversing_far_from_its_slot_fails_max_reverse():
    run = make_run(lag=lambda t: np.full_like(t, 0.7))      # 0.7 m off its slot (> 0.5 m)
    drive(run, 'robot1', between(10.0, 13.0, -0.1))         # backwards for 3 s
    (ok, text), = checks_with(run, [{'always': {'max_reverse': 2}}])
    assert not ok and text == ('longest reverse drive further than 0.5 m from the desired '
                               'posture: 3.00 s (robot1 from t=10.00) (limit 2 s)')
    assert checks_with(run, [{'always': {'max_reverse': 3.1}}])[0][0]
    # broken by a forward instant: two stretches of 1.5 s
    drive(run, 'robot1', lambda t: np.where(abs(t - 11.5) < DT / 2, 0.1,
                                            between(10.0, 13.0, -0.1)(t)))
    (ok, text), = checks_with(run, [{'always': {'max_reverse': 2}}])
    assert ok and '1.50 s (robot1 from t=10.00)' in text
    # near its slot (e-puck2 scale: 0.1 m), or slower than REVERSE_V, it may reverse
    run = make_run(lag=lambda t: np.full_like(t, 0.3))
    drive(run, 'robot1', between(10.0, 13.0, -0.1))
    assert checks_with(run, [{'always': {'max_reverse': 2}}])[0] == (
        True, 'longest reverse drive further than 0.5 m from the desired posture: 0.00 s '
              '(limit 2 s)')
    (ok, text), = checks_with(run, [{'always': {'max_reverse': 2}}], get_profile('epuck2'))
    assert not ok and 'further than 0.1 m' in text and '3.00 s' in text
    drive(run, 'robot1', between(10.0, 13.0, -0.5 * metrics.REVERSE_V))
    assert checks_with(run, [{'always': {'max_reverse': 2}}], get_profile('epuck2'))[0][0]


def test_the_leader_is_measured_from_the_reference():
    run = make_run()
    drive(run, 'robot0', between(5.0, 9.0, -0.1), lag=lambda t: np.full_like(t, 0.6))
    drive(run, 'robot1', lambda t: np.zeros_like(t), lag=lambda t: np.full_like(t, -0.6))
    (ok, text), = checks_with(run, [{'always': {'max_reverse': 2}}])     # (robot1 on its slot)
    assert not ok and '4.00 s (robot0 from t=5.00)' in text


def test_applied_speed_is_preferred_and_commanded_stands_in_where_none_was_recorded():
    run = make_run(lag=lambda t: np.full_like(t, 0.7))
    t = run.ground_truth['robot1'].t
    set_states(run, 'robot1', t, v=between(10.0, 13.0, -0.1))        # commanded backwards
    assert checks_with(run, [{'always': {'max_reverse': 2}}])[0][0]  # applied 0: it stood
    drive(run, 'robot1', lambda t: np.full_like(t, np.nan))          # no applied speed (poses)
    v = metrics.forward_speeds(timeline(run), run)
    assert np.nanmin(v[1]) == -0.1 and np.all(v[0] == 0.0)
    (ok, text), = checks_with(run, [{'always': {'max_reverse': 2}}])
    assert not ok and '3.00 s (robot1' in text


def test_missing_samples_neither_lengthen_nor_break_a_reverse_stretch():
    run = make_run(lag=lambda t: np.full_like(t, 0.7))
    drive(run, 'robot1', between(10.0, 13.0, -0.1))
    g = run.ground_truth['robot1']
    keep = (g.t < 11.0) | (g.t > 12.0)                   # the bag lost 1 s of robot1
    run.ground_truth['robot1'] = Track(*(a[keep] for a in (g.t, g.x, g.y, g.theta, g.v, g.w)))
    (ok, text), = checks_with(run, [{'always': {'max_reverse': 1.5}}])
    # measured 10.00-10.98 s and 12.02-12.98 s (the samples around the gap)
    assert not ok and '1.98 s (robot1 from t=10.00)' in text
    assert text.endswith('; speed and distance recorded over 99 % of the time with a role')
    assert checks_with(run, [{'always': {'max_reverse': 2.1}}])[0][0]


def test_max_reverse_fails_when_less_than_half_was_measured():
    run = make_run()
    for robot in ('robot0', 'robot1'):                   # no applied speed before 25 s ...
        drive(run, robot, lambda t: np.where(t < 25.0, np.nan, 0.1))
    run.states = {}                                      # ... nor a command (roles: heartbeats)
    (ok, text), = checks_with(run, [{'always': {'max_reverse': 2}}])
    assert not ok and text == ('longest reverse drive further than 0.5 m from the desired '
                               'posture: 0.00 s (limit 2 s); speed and distance recorded over '
                               '37 % of the time with a role')
