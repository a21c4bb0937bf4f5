"""Metrics of a recorded run (docs/INTERFACE.md "Scenarios", definitions), on arrays; no ROS.

* slot error: distance from a follower's ground-truth position to its slot computed from the
  current leader's ground-truth pose and the slot (l, phi) (eq. 3.6);
* leader tracking error: distance from the leader's ground truth to the reference position;
* min distance: between robot centres, failed robots included;
* re-formed: every follower within 5 cm of its slot for 5 s.
Roles over time come from the robots' heartbeats and controller states (the role each robot
acted on, docs/INTERFACE.md); a robot whose reports stop (killed) has no role from then on.
"""
import math

import numpy as np

from formation_control.posture import slot_position

STALE = 3.0          # [s] a robot whose last report is older has no role (kills end a role at
                     # once, see Timeline; rosbag may lose ~2 s of reports on a loaded machine)
GT_GAP = 0.1         # [s] longest gap in a ground truth drawn as one line (plots)
REFORM_TOL = 0.05    # [m]
REFORM_HOLD = 5.0    # [s]


class Timeline:
    """Ground truth of every robot on one time grid, and each robot's role at each instant.

    ``down``: (robot, t0, t1) intervals in which the robot's controller was not running (from
    the scenario's kill and launch events, ``down_intervals``)."""

    def __init__(self, run, robots, n_roles, down=()):
        self.robots = list(robots)
        ref = max(robots, key=lambda r: len(run.ground_truth[r].t))
        # Only where every robot's ground truth was recorded: rosbag may lose the last messages
        # of some topics when it is stopped, and a held last position would look like an error.
        tracks = [run.ground_truth[r].t for r in robots if len(run.ground_truth[r].t)]
        t0, t1 = max(t[0] for t in tracks), min(t[-1] for t in tracks)
        t = run.ground_truth[ref].t
        self.t = t[(t >= t0) & (t <= t1)]
        n, k = len(self.t), len(robots)
        self.x, self.y, self.th = np.zeros((k, n)), np.zeros((k, n)), np.zeros((k, n))
        for i, r in enumerate(robots):
            g = run.ground_truth[r]
            if len(g.t) == 0:
                self.x[i] = self.y[i] = np.nan
                continue
            self.x[i] = np.interp(self.t, g.t, g.x)
            self.y[i] = np.interp(self.t, g.t, g.y)
            self.th[i] = np.interp(self.t, g.t, np.unwrap(g.theta))
        self.role = np.full((k, n), -1, dtype=int)
        # Heartbeats and ControllerState both carry the role acted on; merged, because rosbag
        # record drops messages of a busy topic when it falls behind (its subscriber queue
        # holds 100: /team/heartbeat, with every robot on it, loses bursts of ~2 s at 6x).
        beats = {r: [] for r in robots}
        for t, r, role, _, _ in run.heartbeats:
            if r in beats:
                beats[r].append((t, role))
        for r in robots:
            s = run.states[r]
            beats[r].extend(zip(s.t, s.role))
        for i, r in enumerate(robots):
            if len(beats[r]) == 0:
                continue
            bt, role = np.array(sorted(beats[r])).T
            j = np.searchsorted(bt, self.t, side='right') - 1
            ok = (j >= 0) & (self.t - bt[np.clip(j, 0, None)] <= STALE)
            self.role[i] = np.where(ok, role[np.clip(j, 0, None)], -1)
        # A killed robot stands still at once: from its kill it has no role (it must not count
        # as a follower falling behind while its last reports are still fresh).
        for r, t0, t1 in down:
            if r in self.robots:
                self.role[self.robots.index(r), (self.t >= t0) & (self.t < t1)] = -1
        self.n_roles = n_roles

    def window(self, after=None, until=None):
        m = np.ones(len(self.t), dtype=bool)
        if after is not None:
            m &= self.t >= after
        if until is not None:
            m &= self.t <= until
        return m

    def roles_at(self, t):
        """The role table the robots acted on at t: robot name per role, "" when vacant."""
        j = min(np.searchsorted(self.t, t), len(self.t) - 1)
        slots = [''] * self.n_roles
        for i, r in enumerate(self.robots):
            role = self.role[i, j]
            if 0 <= role < self.n_roles:
                slots[role] = r if not slots[role] else slots[role] + '+' + r   # '+': conflict
        return slots


def down_intervals(events):
    """(robot, t_kill, t_next_launch or inf) for each ``kill`` event (scenario.Event list)."""
    out = []
    for k, e in enumerate(events):
        if e.kind == 'kill':
            back = [x.t for x in events[k + 1:] if x.kind == 'launch' and x.target == e.target]
            out.append((e.target, e.t, back[0] if back else math.inf))
    return out


def slot_errors(tl, slots):
    """(k, n) slot error of each robot while it is a follower (NaN otherwise)."""
    err = np.full(tl.x.shape, np.nan)
    leader = np.argmax(tl.role == 0, axis=0)
    has_leader = (tl.role == 0).any(axis=0)
    lx, ly, lth = (a[leader, np.arange(len(tl.t))] for a in (tl.x, tl.y, tl.th))
    for i in range(len(tl.robots)):
        for k, s in enumerate(slots, start=1):
            m = (tl.role[i] == k) & has_leader
            sx, sy = slot_position((lx, ly, lth), s.l, s.phi)
            err[i, m] = np.hypot(tl.x[i] - sx, tl.y[i] - sy)[m]
    return err


def leader_errors(tl, trajectory):
    """(n,) distance of the current leader to the reference position (NaN without leader)."""
    ref = np.array([trajectory.position(t) for t in tl.t]).reshape(-1, 2)
    err = np.full(len(tl.t), np.nan)
    for i in range(len(tl.robots)):
        m = tl.role[i] == 0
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
    """(n,) smallest centre distance between any two robots at each instant."""
    k = len(tl.robots)
    if k < 2:
        return np.full(len(tl.t), np.inf)
    d = np.full(len(tl.t), np.inf)
    for i in range(k):
        for j in range(i + 1, k):
            d = np.fmin(d, np.hypot(tl.x[i] - tl.x[j], tl.y[i] - tl.y[j]))
    return d


def obstacle_clearance(tl, obstacles, robot_radius):
    """(n,) smallest surface clearance d - Ro - Rr to a static obstacle (inf without)."""
    c = np.full(len(tl.t), np.inf)
    for (ox, oy, r) in obstacles:
        for i in range(len(tl.robots)):
            c = np.fmin(c, np.hypot(tl.x[i] - ox, tl.y[i] - oy) - r - robot_radius)
    return c


def rms(a):
    a = a[np.isfinite(a)]
    return float(np.sqrt(np.mean(a ** 2))) if len(a) else float('nan')


def reformation_time(tl, slot_err, t_event):
    """Seconds from t_event to the start of the first 5-s window with every follower within
    5 cm of its slot (None if never)."""
    m = tl.t >= t_event
    t = tl.t[m]
    followers = np.isfinite(slot_err[:, m])
    ok = np.where(followers, slot_err[:, m] <= REFORM_TOL, True).all(axis=0) \
        & followers.any(axis=0)
    start = None
    for ti, good in zip(t, ok):
        if not good:
            start = None
        elif start is None:
            start = ti
        elif ti - start >= REFORM_HOLD:
            return start - t_event
    return None


def detection_latency(run, robot, t_event):
    """Seconds from robot's last heartbeat at or before t_event to the first role table (by its
    stamp) without it (docs/INTERFACE.md); None if no such table was published. The robot's
    ControllerState, sent with each heartbeat, stands in for a heartbeat the bag lost."""
    beats = [t for t, r, _, _, _ in run.heartbeats if r == robot and t <= t_event + 1e-6]
    if robot in run.states:
        beats += [t for t in run.states[robot].t if t <= t_event + 1e-6]
    if not beats:
        return None
    last = max(beats)
    for t, _, slots, standby in sorted(run.roles):
        if t >= last and robot not in slots and robot not in standby:
            return t - last
    return None


def evaluate(expect, tl, slot_err, track_err, min_distance, clearance, n_contacts):
    """Check the scenario's ``expect`` entries; returns a list of (ok, text).
    ``min_distance``: the run's smallest centre distance between two robots [m]."""
    results = []
    for x in expect:
        if 'roles' in x:
            got = tl.roles_at(x['t'])
            want = list(x['roles']) + [''] * (tl.n_roles - len(x['roles']))
            results.append((got == want, 'roles at t=%g: expected %s, got %s' % (x['t'], want, got)))
        win = tl.window(x.get('after'), x.get('until'))
        if 'max_slot_error' in x:
            e = np.nanmax(np.where(win, slot_err, np.nan)) if np.isfinite(slot_err[:, win]).any() \
                else float('nan')
            results.append((math.isfinite(e) and e <= x['max_slot_error'],
                            'max slot error in [%s, %s]: %.4f m (limit %g m)'
                            % (x.get('after'), x.get('until'), e, x['max_slot_error'])))
        if 'max_tracking_error' in x:
            if 'robot' in x:
                row = track_err[tl.robots.index(x['robot'])]
            else:
                row = np.nanmax(track_err, axis=0)
            vals = row[win & np.isfinite(row)]
            e = float(vals.max()) if len(vals) else float('nan')
            results.append((math.isfinite(e) and e <= x['max_tracking_error'],
                            'max tracking error%s in [%s, %s]: %.4f m (limit %g m)'
                            % (' of ' + x['robot'] if 'robot' in x else '', x.get('after'),
                               x.get('until'), e, x['max_tracking_error'])))
        if 'reformed_within' in x:
            r = reformation_time(tl, slot_err, x['after'])
            results.append((r is not None and r <= x['reformed_within'],
                            're-formed %s after t=%g (limit %g s)' % (
                                'never' if r is None else '%.2f s' % r, x['after'],
                                x['reformed_within'])))
        a = x.get('always') or {}
        if 'min_distance' in a:
            d = float(min_distance)
            results.append((d >= a['min_distance'], 'min inter-robot distance %.4f m (limit %g m)'
                            % (d, a['min_distance'])))
        if 'min_obstacle_clearance' in a:
            c = float(np.min(clearance))
            results.append((c >= a['min_obstacle_clearance'],
                            'min obstacle clearance d - Ro - Rr %.4f m (limit %g m)'
                            % (c, a['min_obstacle_clearance'])))
        if 'max_contacts' in a:
            results.append((n_contacts <= a['max_contacts'], 'contacts %d (limit %d)'
                            % (n_contacts, a['max_contacts'])))
    return results
