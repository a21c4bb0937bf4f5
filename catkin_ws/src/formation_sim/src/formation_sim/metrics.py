"""Metrics of a recorded run (docs/INTERFACE.md "Scenarios", definitions), on arrays; no ROS.

* slot error: distance from a follower's ground-truth position to its slot computed from the
  current leader's ground-truth pose and the slot (l, phi) (eq. 3.6);
* leader tracking error: distance from the leader's ground truth to the reference position;
* min distance: between robot centres, failed robots included;
* re-formed: every follower within 5 cm (or the expectation's ``tolerance``) of its slot for 5 s;
* detection latency: from the failed robot's last heartbeat to the first role table without it;
* joined: a launched robot acts on the role (or the standby) the newest role table gives it;
* switches (chattering): per robot, from its controller states while it has a role, the changes
  between 'avoiding' and 'tracking' and the sign flips of its angular command w through a
  hysteresis band of +-W, W = ``FLIP_FRACTION`` of the profile's largest angular speed
  (2 wheel_limit / axle), each per minute of its time with a role; ``max_switches_per_min``
  holds each of the two to the rate on its own (not their sum);
* reverse drive: the longest time a robot with a role drives backwards (applied v from its
  ground truth, else its commanded v) while further than the profile's ``reverse_distance``
  from its desired posture (its slot, or the reference for the leader); ``always:
  {max_reverse: S}`` fails a run with one longer than S s.

Roles over time come only from what the role manager and the robots published: the role tables
(``/team/roles``, by their stamps) and the role each robot reported acting on (its heartbeats
and controller states, merged: rosbag loses bursts of a busy topic on a loaded machine). A
robot the newest table lists holds the role it last reported, however old that report (a
robot that died unnoticed keeps its role); a robot the table no longer lists has none, unless
it reported acting on a role after that table. The scenario's scripted event times are never
used for roles.

Ground truth is interpolated only between samples at most ``GT_GAP`` (or three sample periods,
if longer) apart: where the bag lost a robot's ground truth for longer, its errors are not
measured there (NaN, ``Timeline.known`` False) rather than taken from a chord across the gap; a
window check says how much of its window was recorded and fails below ``MIN_RECORDED``. The
switch and reverse checks likewise leave out samples where data are missing (NaN, no controller
state) and say how much of the robots' time with a role was recorded.
"""
import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from formation_control.approach import MODE as APPROACHING   # (tracking, far from the posture)
from formation_control.limit_cycle import MODES
from formation_control.posture import slot_position

STALE = 3.0          # [s] before the first role table: a report older than this gives no role
GT_GAP = 0.1         # [s] longest gap in a ground truth that is interpolated across
REPORT_GAP = 0.2     # [s] reports further apart than this: the bag lost some (they come >= 20 Hz)
REFORM_TOL = 0.05    # [m]
REFORM_HOLD = 5.0    # [s]
MIN_RECORDED = 0.5   # a window check needs ground truth of the team over this share of it
EPS = 1e-6           # [s] stamps are floats of simulated time
FLIP_FRACTION = 0.1  # w's hysteresis band: +-this share of the profile's largest angular speed
REVERSE_V = 1e-4     # [m/s] backwards slower than this is standing (e-puck2: a step/s is 1.3e-4)
TRACKING, AVOIDING = MODES   # the controller-state modes whose changes are switches


def gap_bound(dt):
    """[s] the longest gap between samples of period ``dt`` [s] that counts as recorded
    (interpolated across): GT_GAP, or three periods if longer."""
    return max(GT_GAP, 3.0 * dt)


def role_tables(run):
    """The recorded role tables as (stamp, epoch, slots, standby), by stamp then epoch."""
    return sorted(run.roles, key=lambda r: (r[0], r[1]))


def reports(run, robot):
    """(m, 3) array of (stamp, role, epoch) of robot's heartbeats and controller states, sorted,
    duplicates merged."""
    rows = [(t, role, epoch) for t, r, role, epoch, _ in run.heartbeats if r == robot]
    s = run.states.get(robot)
    if s is not None and len(s.t):
        rows += list(zip(s.t, s.role, s.epoch))
    if not rows:
        return np.zeros((0, 3))
    return np.unique(np.array(rows, dtype=float), axis=0)


def _fill_lost_switches(rep, tables):
    """Where the bag lost a robot's reports across a role change (two reports more than
    REPORT_GAP apart, the later on a newer epoch), the change is put at the stamp of the table
    the later report acts on, when that stamp lies in the gap: the robot cannot have acted on
    the table before it was published, and had acted on it by its next report."""
    if len(rep) < 2:
        return rep
    first_stamp = {}
    for t, epoch, _, _ in tables:
        first_stamp.setdefault(epoch, t)
    extra = []
    for a, b in zip(rep[:-1], rep[1:]):
        if b[0] - a[0] > REPORT_GAP and b[2] > a[2]:
            s = first_stamp.get(int(b[2]))
            if s is not None and a[0] < s < b[0]:
                extra.append((s, b[1], b[2]))
    if not extra:
        return rep
    return np.unique(np.vstack([rep, np.array(extra)]), axis=0)


def acted_roles(t, robot, rep, tables):
    """(n,) the role robot held at the instants ``t`` (-1: none), from its reports ``rep``
    (``reports``) and the role ``tables`` (``role_tables``); see the module docstring."""
    rep = _fill_lost_switches(rep, tables)
    n = len(t)
    if len(rep):
        j = np.searchsorted(rep[:, 0], t + EPS, side='right') - 1
        has = j >= 0
        jc = np.clip(j, 0, None)
        rep_role = np.where(has, rep[jc, 1], -1).astype(int)
        rep_t = np.where(has, rep[jc, 0], -np.inf)
    else:
        rep_role, rep_t = np.full(n, -1), np.full(n, -np.inf)
    fresh = t - rep_t <= STALE
    if not tables:
        return np.where(fresh, rep_role, -1)
    tt = np.array([x[0] for x in tables])
    listed = np.array([robot in x[2] or robot in x[3] for x in tables])
    k = np.searchsorted(tt, t + EPS, side='right') - 1
    kc = np.clip(k, 0, None)
    after_table = rep_t > tt[kc] + EPS
    return np.where(k < 0, np.where(fresh, rep_role, -1),
                    np.where(listed[kc], rep_role,
                             np.where(after_table & fresh, rep_role, -1))).astype(int)


class Timeline:
    """Ground truth of every robot on one uniform time grid, where it was recorded
    (``known``), and each robot's role at each instant (``acted_roles``)."""

    def __init__(self, run, robots, n_roles):
        self.robots = list(robots)
        self.n_roles = n_roles
        # Only where every robot's ground truth was recorded: rosbag may lose the last messages
        # of some topics when it is stopped, and a held last position would look like an error.
        tracks = [run.ground_truth[r].t for r in robots if len(run.ground_truth[r].t) > 1]
        t0, t1 = max(t[0] for t in tracks), min(t[-1] for t in tracks)
        self.dt = dt = min(float(np.median(np.diff(t))) for t in tracks)   # [s] the grid's
        self.t = t0 + dt * np.arange(int(math.floor((t1 - t0) / dt + 1e-6)) + 1)
        n, k = len(self.t), len(robots)
        self.x, self.y, self.th = np.zeros((k, n)), np.zeros((k, n)), np.zeros((k, n))
        self.known = np.zeros((k, n), dtype=bool)
        gap = gap_bound(dt)
        for i, r in enumerate(robots):
            g = run.ground_truth[r]
            if len(g.t) < 2:
                self.x[i] = self.y[i] = np.nan
                continue
            self.x[i] = np.interp(self.t, g.t, g.x)
            self.y[i] = np.interp(self.t, g.t, g.y)
            self.th[i] = np.interp(self.t, g.t, np.unwrap(g.theta))
            j = np.clip(np.searchsorted(g.t, self.t), 1, len(g.t) - 1)
            self.known[i] = ((g.t[j] - g.t[j - 1] <= gap) | (np.abs(g.t[j] - self.t) < EPS)
                             | (np.abs(g.t[j - 1] - self.t) < EPS))
        tables = role_tables(run)
        self.role = np.full((k, n), -1, dtype=int)
        for i, r in enumerate(robots):
            self.role[i] = acted_roles(self.t, r, reports(run, r), tables)

    def window(self, after=None, until=None):
        m = np.ones(len(self.t), dtype=bool)
        if after is not None:
            m &= self.t >= after
        if until is not None:
            m &= self.t <= until
        return m

    def recorded(self, mask):
        """Share of the instants in ``mask`` at which every robot's ground truth was recorded."""
        return float(self.known.all(axis=0)[mask].mean()) if mask.any() else 0.0

    def roles_at(self, t):
        """The role table the robots acted on at t: robot name per role, "" when vacant."""
        j = min(np.searchsorted(self.t, t), len(self.t) - 1)
        slots = [''] * self.n_roles
        for i, r in enumerate(self.robots):
            role = self.role[i, j]
            if 0 <= role < self.n_roles:
                slots[role] = r if not slots[role] else slots[role] + '+' + r   # '+': conflict
        return slots


def slot_errors(tl, slots):
    """(k, n) slot error of each robot while it is a follower (NaN otherwise, and where its or
    the leader's ground truth was not recorded)."""
    err = np.full(tl.x.shape, np.nan)
    leader = np.argmax(tl.role == 0, axis=0)
    cols = np.arange(len(tl.t))
    has_leader = (tl.role == 0).any(axis=0) & tl.known[leader, cols]
    lx, ly, lth = (a[leader, cols] for a in (tl.x, tl.y, tl.th))
    for i in range(len(tl.robots)):
        for k, s in enumerate(slots, start=1):
            m = (tl.role[i] == k) & has_leader & tl.known[i]
            sx, sy = slot_position((lx, ly, lth), s.l, s.phi)
            err[i, m] = np.hypot(tl.x[i] - sx, tl.y[i] - sy)[m]
    return err


def leader_errors(tl, trajectory):
    """(n,) distance of the current leader to the reference position (NaN without leader or
    where its ground truth was not recorded)."""
    ref = np.array([trajectory.position(t) for t in tl.t]).reshape(-1, 2)
    err = np.full(len(tl.t), np.nan)
    for i in range(len(tl.robots)):
        m = (tl.role[i] == 0) & tl.known[i]
        err[m] = np.hypot(tl.x[i] - ref[:, 0], tl.y[i] - ref[:, 1])[m]
    return err


def robot_tracking_errors(tl, trajectory, slots):
    """(k, n): each robot's distance to what it should track (reference or slot)."""
    err = slot_errors(tl, slots)
    lead = leader_errors(tl, trajectory)
    for i in range(len(tl.robots)):
        m = tl.role[i] == 0
        err[i, m] = lead[m]
    return err


def min_distances(tl):
    """(n,) smallest centre distance between any two robots at each instant (NaN where it was
    not recorded)."""
    k = len(tl.robots)
    if k < 2:
        return np.full(len(tl.t), np.inf)
    d = np.full(len(tl.t), np.inf)
    for i in range(k):
        for j in range(i + 1, k):
            d = np.fmin(d, np.hypot(tl.x[i] - tl.x[j], tl.y[i] - tl.y[j]))
    return np.where(tl.known.all(axis=0), d, np.nan)


def obstacle_clearance(tl, obstacles, robot_radius):
    """(n,) smallest surface clearance d - Ro - Rr to a static obstacle (inf without; NaN where
    not recorded)."""
    c = np.full(len(tl.t), np.inf)
    for (ox, oy, r) in obstacles:
        for i in range(len(tl.robots)):
            c = np.fmin(c, np.hypot(tl.x[i] - ox, tl.y[i] - oy) - r - robot_radius)
    return np.where(tl.known.all(axis=0), c, np.nan) if obstacles else c


def rms(a):
    a = a[np.isfinite(a)]
    return float(np.sqrt(np.mean(a ** 2))) if len(a) else float('nan')


def reformation_time(tl, slot_err, t_event, tol=REFORM_TOL):
    """Seconds from t_event to the start of the first 5-s window with every follower within
    ``tol`` of its slot (None if never). Instants at which a follower's slot error was not
    recorded neither count nor break the window."""
    m = tl.t >= t_event
    t = tl.t[m]
    followers = (tl.role[:, m] >= 1) & (tl.role[:, m] < tl.n_roles)
    measured = np.isfinite(slot_err[:, m])
    unknown = (followers & ~measured).any(axis=0)
    ok = np.where(followers & measured, slot_err[:, m] <= tol, True).all(axis=0) \
        & followers.any(axis=0)
    start = None
    for ti, good, skip in zip(t, ok, unknown):
        if skip:
            continue
        if not good:
            start = None
        elif start is None:
            start = ti
        if start is not None and ti - start >= REFORM_HOLD:
            return start - t_event
    return None


def detection_latency(run, robot, t_event, heard=()):
    """Seconds from robot's last heartbeat at or before t_event to the first role table (by its
    stamp) without it (docs/INTERFACE.md); None if no such table was published. The robot's
    ControllerState, sent with each heartbeat, stands in for a heartbeat the bag lost, and so do
    ``heard``: stamps of its heartbeats that the runner received itself."""
    rep = reports(run, robot)
    beats = [t for t in rep[:, 0] if t <= t_event + EPS] + \
        [t for t in heard if t <= t_event + EPS]
    if not beats:
        return None
    last = max(beats)
    for t, _, slots, standby in role_tables(run):
        if t >= last - EPS and robot not in slots and robot not in standby:
            return max(0.0, t - last)
    return None


def join_time(run, robot, t_event):
    """Seconds from t_event to robot's first report (at or after t_event) acting on what the
    newest role table gives it: its role, or standby (role -1) when the table lists it there,
    on that table's epoch. None if it never did."""
    tables = role_tables(run)
    if not tables:
        return None
    tt = np.array([x[0] for x in tables])
    for t, role, epoch in reports(run, robot):
        if t < t_event - EPS:
            continue
        k = int(np.searchsorted(tt, t + EPS, side='right')) - 1
        if k < 0:
            continue
        _, table_epoch, slots, standby = tables[k]
        if int(epoch) != table_epoch:
            continue
        if (robot in slots and int(role) == list(slots).index(robot)) or \
                (robot in standby and int(role) == -1):
            return max(0.0, t - t_event)
    return None


def flip_threshold(profile):
    """W [rad/s]: the half-width of w's hysteresis band, ``FLIP_FRACTION`` of the profile's
    largest angular speed (``RobotProfile.max_w``, 2 wheel_limit / axle)."""
    return FLIP_FRACTION * profile.max_w


def _latched_changes(codes, segment):
    """How often a latched code changes along a sequence: ``codes`` +1 or -1, or 0 where the
    sample says nothing (the latch holds); a change counts only between samples of one
    ``segment``."""
    keep = codes != 0
    c, g = codes[keep], segment[keep]
    return int(np.count_nonzero((c[1:] != c[:-1]) & (g[1:] == g[:-1])))


@dataclass
class Switches:
    """One robot's chattering in a window: ``mode`` changes between avoiding and tracking,
    ``w_sign`` flips of its angular command through +-W, over ``minutes`` with a role that its
    controller states cover."""
    mode: int = 0
    w_sign: int = 0
    minutes: float = 0.0

    def rates(self):
        """(mode, w_sign) per minute (NaN without time)."""
        if self.minutes <= 0.0:
            return float('nan'), float('nan')
        return self.mode / self.minutes, self.w_sign / self.minutes


def switches(states, threshold, after=None, until=None):
    """``Switches`` of one controller (runlog.States, or None) from its states with a role
    (role >= 0) in [after, until].

    Modes latch on 'tracking' (or 'approaching') / 'avoiding' (other modes hold the latch); w latches on +1 above
    ``threshold`` and -1 below -``threshold`` (inside the band, or NaN, it holds); a change of
    either latch is one switch. Samples without a role break the sequence: a change across them
    is not counted. The time is the sum of the intervals between consecutive counted states at
    most REPORT_GAP apart (a longer gap the bag lost is not time recorded)."""
    if states is None or not len(states.t):
        return Switches()
    t = np.asarray(states.t, dtype=float)
    m = np.asarray(states.role) >= 0
    m &= (t >= after - EPS) if after is not None else True
    m &= (t <= until + EPS) if until is not None else True
    segment = np.cumsum(~m)[m]
    mode = np.array([1 if x in (TRACKING, APPROACHING) else -1 if x == AVOIDING else 0
                     for x in states.mode], dtype=int)[m]
    w = np.asarray(states.w, dtype=float)[m]
    with np.errstate(invalid='ignore'):
        w_code = np.where(w > threshold, 1, np.where(w < -threshold, -1, 0))
    dt = np.diff(t[m])
    covered = (segment[1:] == segment[:-1]) & (dt <= REPORT_GAP)
    return Switches(_latched_changes(mode, segment), _latched_changes(w_code, segment),
                    float(dt[covered].sum()) / 60.0)


def role_minutes(tl, i, mask):
    """Minutes at the instants ``mask`` of the Timeline at which robot ``i`` held a role."""
    return float(np.count_nonzero((tl.role[i] >= 0) & mask)) * tl.dt / 60.0


def commanded_speeds(t, states):
    """(n,) the commanded v [m/s] at the instants ``t``: that of the newest controller state
    (runlog.States, or None) at most REPORT_GAP old, NaN where there is none."""
    if states is None or not len(states.t):
        return np.full(len(t), np.nan)
    st = np.asarray(states.t, dtype=float)
    j = np.searchsorted(st, t + EPS, side='right') - 1
    jc = np.clip(j, 0, None)
    fresh = (j >= 0) & (t - st[jc] <= REPORT_GAP)
    return np.where(fresh, np.asarray(states.v, dtype=float)[jc], np.nan)


def forward_speeds(tl, run):
    """(k, n) each robot's forward speed v [m/s] on the Timeline grid: the applied one (its
    ground truth's twist) where that was recorded, else the commanded one
    (``commanded_speeds``); NaN where neither was."""
    v = np.full(tl.x.shape, np.nan)
    for i, r in enumerate(tl.robots):
        g = run.ground_truth.get(r)
        if g is not None and len(g.t) > 1:
            v[i] = np.where(tl.known[i], np.interp(tl.t, g.t, g.v), np.nan)
        v[i] = np.where(np.isfinite(v[i]), v[i], commanded_speeds(tl.t, run.states.get(r)))
    return v


def _longest_true_run(flags):
    """(start index, length) of the longest run of True in ``flags``; (0, 0) without one."""
    d = np.diff(np.concatenate([[0], np.asarray(flags, dtype=int), [0]]))
    starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1)
    if not len(starts):
        return 0, 0
    k = int(np.argmax(ends - starts))
    return int(starts[k]), int(ends[k] - starts[k])


@dataclass
class Reverse:
    """The longest reverse drive far from the desired posture: ``length`` [s] (0 without one),
    by ``robot`` from ``t`` [s]; ``recorded``: the share of the robots' instants with a role at
    which both v and the distance were measured."""
    length: float
    robot: Optional[str]
    t: Optional[float]
    recorded: float


def longest_reverse(tl, v, err, distance):
    """``Reverse`` of a run: the longest stretch in which a robot with a role drives backwards
    (``v`` below -REVERSE_V) while its distance to its desired posture ``err`` ((k, n), e.g.
    ``robot_tracking_errors``) exceeds ``distance``. Instants at which v or the distance was
    not measured neither lengthen nor break a stretch; an instant without a role, or forward,
    or near, breaks it. Its length is its instants times the grid's period."""
    has_role = tl.role >= 0
    measured = has_role & np.isfinite(v) & np.isfinite(err)
    with np.errstate(invalid='ignore'):
        bad = measured & (v < -REVERSE_V) & (err > distance)
    best = Reverse(0.0, None, None, float(measured.sum()) / max(1, int(has_role.sum())))
    for i, r in enumerate(tl.robots):
        considered = measured[i] | ~has_role[i]
        start, n = _longest_true_run(bad[i, considered])
        if n * tl.dt > best.length:
            best = Reverse(n * tl.dt, r, float(tl.t[considered][start]), best.recorded)
    return best


def targets(x, events, kind):
    """The robots an expectation at ``after`` concerns: its ``robot``, else the targets of the
    ``kind`` events at that time."""
    if 'robot' in x:
        return [x['robot']]
    return [e.target for e in events if e.kind == kind and abs(e.t - x['after']) < EPS]


def _window_text(x):
    """'[after, until]' of a window check, its missing ends as start / end."""
    return '[%s, %s]' % (x.get('after', 'start'), x.get('until', 'end'))


def _recorded_note(share, what):
    """The note of a check whose data cover only ``share`` of the robots' time with a role."""
    return '' if share >= 0.999 else '; %s recorded over %.0f %% of the time with a role' % (
        what, 100 * share)


def _span_text(x):
    """'in [after, until]' of a window check (``_window_text``), 'over the run' without one."""
    if x.get('after') is None and x.get('until') is None:
        return 'over the run'
    return 'in ' + _window_text(x)


def _needs(name, run, profile):
    if run is None or profile is None:
        raise ValueError('evaluate: %s needs the run and the profile' % name)


def switches_check(x, tl, run, profile):
    """(ok, text) of ``{after?, until?, robot?, max_switches_per_min}``: each robot's mode
    switches and w sign flips (``switches``), each at most the limit per minute of its time
    with a role in the window, and its controller states over at least MIN_RECORDED of that
    time (the Timeline's roles)."""
    _needs('max_switches_per_min', run, profile)
    limit = x['max_switches_per_min']
    win = tl.window(x.get('after'), x.get('until'))
    robots = [x['robot']] if 'robot' in x else tl.robots
    got = {r: switches(run.states.get(r), flip_threshold(profile), x.get('after'), x.get('until'))
           for r in robots}
    got = {r: sw for r, sw in got.items() if sw.minutes > 0.0}
    with_role = sum(role_minutes(tl, tl.robots.index(r), win) for r in robots)
    share = min(1.0, sum(sw.minutes for sw in got.values()) / with_role) if with_role else 0.0
    head = 'switches per minute%s %s' % (' of ' + x['robot'] if 'robot' in x else '',
                                         _span_text(x))
    if not got:
        return False, '%s: no controller state with a role (limit %g/min)' % (head, limit)
    worst = max(got, key=lambda r: max(got[r].rates()))
    sw = got[worst]
    ok = all(max(g.rates()) <= limit for g in got.values()) and share >= MIN_RECORDED
    return ok, ('%s: %s%s avoiding<->tracking %.2f/min (%d), w sign %.2f/min (%d) in %.2f min '
                'with a role (limit %g/min each, |w| band %.3g rad/s)%s' % (
                    head, worst, '' if 'robot' in x else ' (the most)', sw.rates()[0], sw.mode,
                    sw.rates()[1], sw.w_sign, sw.minutes, limit, flip_threshold(profile),
                    _recorded_note(share, 'controller states')))


def reverse_check(limit, tl, track_err, run, profile):
    """(ok, text) of ``always: {max_reverse: S}``: no robot with a role drives backwards for
    more than S s while further than the profile's reverse_distance from its desired posture
    (``longest_reverse`` on ``forward_speeds`` and ``track_err``), with v and the distance
    measured over at least MIN_RECORDED of the robots' time with a role."""
    _needs('max_reverse', run, profile)
    d = profile.reverse_distance
    rev = longest_reverse(tl, forward_speeds(tl, run), track_err, d)
    where = '' if rev.robot is None else ' (%s from t=%.2f)' % (rev.robot, rev.t)
    return (rev.length <= limit and rev.recorded >= MIN_RECORDED,
            'longest reverse drive further than %g m from the desired posture: %.2f s%s '
            '(limit %g s)%s' % (d, rev.length, where, limit,
                                _recorded_note(rev.recorded, 'speed and distance')))


def evaluate(expect, tl, slot_err, track_err, min_distance, clearance, n_contacts, run=None,
             events=(), heard=None, profile=None):
    """Check the scenario's ``expect`` entries; returns a list of (ok, text).

    ``min_distance``: the run's smallest centre distance between two robots [m];
    ``n_contacts``: the contacts counted; ``run`` (runlog.Run) and ``events`` (scenario.Event
    list): for ``detected_within`` and ``joined_within``; ``heard``: {robot: [stamps]} of
    heartbeats the runner received itself (``detection_latency``)."""
    heard = heard or {}
    results = []
    for x in expect:
        if 'roles' in x:
            got = tl.roles_at(x['t'])
            want = list(x['roles']) + [''] * (tl.n_roles - len(x['roles']))
            results.append((got == want, 'roles at t=%g: expected %s, got %s' % (x['t'], want, got)))
        win = tl.window(x.get('after'), x.get('until'))
        share = tl.recorded(win)
        note = '' if share >= 0.999 else '; ground truth recorded over %.0f %% of it' % (
            100 * share)
        if 'max_slot_error' in x:
            vals = slot_err[:, win]
            e = float(np.nanmax(vals)) if np.isfinite(vals).any() else float('nan')
            results.append((math.isfinite(e) and e <= x['max_slot_error'] and
                            share >= MIN_RECORDED,
                            'max slot error in %s: %.4g m (limit %g m)%s'
                            % (_window_text(x), e, x['max_slot_error'], note)))
        if 'max_tracking_error' in x:
            if 'robot' in x:
                row = track_err[tl.robots.index(x['robot'])]
            else:
                row = np.fmax.reduce(track_err, axis=0)     # (NaN only where all are)
            vals = row[win & np.isfinite(row)]
            e = float(vals.max()) if len(vals) else float('nan')
            results.append((math.isfinite(e) and e <= x['max_tracking_error'] and
                            share >= MIN_RECORDED,
                            'max tracking error%s in %s: %.4g m (limit %g m)%s'
                            % (' of ' + x['robot'] if 'robot' in x else '', _window_text(x),
                               e, x['max_tracking_error'], note)))
        if 'reformed_within' in x:
            tol = x.get('tolerance', REFORM_TOL)
            r = reformation_time(tl, slot_err, x['after'], tol)
            results.append((r is not None and r <= x['reformed_within'],
                            're-formed (within %g m) %s after t=%g (limit %g s)' % (
                                tol, 'never' if r is None else '%.2f s' % r, x['after'],
                                x['reformed_within'])))
        if 'detected_within' in x:
            for robot in targets(x, events, 'kill'):
                d = None if run is None else detection_latency(
                    run, robot, x['after'], heard.get(robot, ()))
                results.append((d is not None and d <= x['detected_within'],
                                'failure of %s at t=%g detected %s (limit %g s)' % (
                                    robot, x['after'], 'never' if d is None else
                                    '%.3f s after its last heartbeat' % d,
                                    x['detected_within'])))
        if 'max_switches_per_min' in x:
            results.append(switches_check(x, tl, run, profile))
        if 'joined_within' in x:
            for robot in targets(x, events, 'launch'):
                j = None if run is None else join_time(run, robot, x['after'])
                results.append((j is not None and j <= x['joined_within'],
                                '%s launched at t=%g holds a role or standby %s (limit %g s)' % (
                                    robot, x['after'], 'never' if j is None else
                                    '%.3f s later' % j, x['joined_within'])))
        a = x.get('always') or {}
        if 'min_distance' in a:
            d = float(min_distance)
            results.append((d >= a['min_distance'], 'min inter-robot distance %.4f m (limit %g m)'
                            % (d, a['min_distance'])))
        if 'min_obstacle_clearance' in a:
            c = float(np.nanmin(clearance)) if np.isfinite(clearance).any() else float('nan')
            results.append((c >= a['min_obstacle_clearance'],
                            'min obstacle clearance d - Ro - Rr %.4f m (limit %g m)'
                            % (c, a['min_obstacle_clearance'])))
        if 'max_contacts' in a:
            results.append((n_contacts <= a['max_contacts'], 'contacts %d (limit %d)'
                            % (n_contacts, a['max_contacts'])))
        if 'max_reverse' in a:
            results.append(reverse_check(a['max_reverse'], tl, track_err, run, profile))
    return results
