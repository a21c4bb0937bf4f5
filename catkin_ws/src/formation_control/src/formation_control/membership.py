"""Team membership for the role manager: who is alive, when to start, when to rotate.

Thesis Algorithm 3 ("Assignment algorithm", chapter 4.2) reassigns roles when a robot fails
or joins (failure cases: section 4.3); the periodic leader switch is the one of chapter 3.
``formation_control.roles.RoleAssigner`` holds those rules. This module decides *when* they
apply, from the robots' heartbeats:

- ``FailureDetector``: a robot has failed when its heartbeats stop for the failure timeout
  (simulated time) or when it reports a health other than OK.
- ``RoleManager``: the start (fresh team, or the rebuild after a role-manager restart), the
  updates of the table from the alive robots, and the rotation schedule (``RotationSchedule``).
- ``Ticks``: the simulator's ticks, at which the roles are decided in lockstep.
- ``HeardReport``: when to tell the simulator which heartbeats were read (lockstep).

Pure Python, no rospy: times are plain floats [s], health is a plain int. The caller passes
wall time in (``wall``, e.g. ``time.monotonic()``), so everything here can be tested without
a clock. ``/team/role_manager`` is the thin ROS transport around ``RoleManager``.
"""
import math
import threading
from collections import deque, namedtuple

from formation_control.roles import RoleAssigner

OK = 0               # mirrors formation_control/Heartbeat.OK (NO_POSE=1, NO_DRIVER=2, STOPPED=3)
ALL_SILENT = 1.0     # [s] no robot heard for this long: the clock alone counts (see alive)
HEARD_EVERY = 0.2    # [s of wall time] resend the heard report this often even without change
ROTATE_SLACK = 1e-9  # [s] float rounding of the clock must not postpone a rotation by a poll
TICK_GAP = 0.25      # [s wall] without a tick: time is held, the role manager polls its clock
HISTORY = 8          # beats of distinct stamps kept per robot: a tick's window holds a few
NODE = '/team/role_manager'   # the role manager's node (team.launch): /team/roles comes from it
STAMP_EPS = 1e-6     # [s] two stamps of one tick, through float64 messages (the tick protocol's)

Beat = namedtuple('Beat', 'stamp role epoch health arrived')
Beat.__doc__ = ('A robot\'s newest heartbeat: stamp [s], role (-1 = none), epoch, health, and '
                'the wall time [s] it arrived.')


class FailureDetector:
    """Heartbeat bookkeeping and the failure rule.

    :param roster: the robots that may hold a role; heartbeats of other robots are ignored.
    :param failure_timeout: [s] a robot silent for longer than this has failed.
    :param wall_grace: [s of wall time] ... unless its last heartbeat arrived at most this long
        ago: faster than real time, scheduling jitter on a loaded computer is not a failure.
        0 disables it (lockstep, where simulated time waits for the role manager).

    ``heartbeat`` may be called from another thread (a subscriber's) than the other methods.
    """

    def __init__(self, roster, failure_timeout, wall_grace=0.0):
        self.roster = tuple(roster)
        self.timeout = float(failure_timeout)
        self.wall_grace = float(wall_grace)
        self._beats = {}            # robot -> Beat
        self._history = {}          # robot -> its last beats of distinct stamps, oldest first
        self._order = []            # robots in the order their first heartbeat arrived
        self._unknown = set()       # robots not in the roster, already reported
        self._lock = threading.Lock()

    def heartbeat(self, robot, stamp, role, epoch, health, wall):
        """Record one heartbeat (stamp [s], arrived at ``wall`` [s]). One stamped before the
        newest already heard from the robot is a late delivery (a robot's heartbeat thread
        starved between stamping and sending, seen with two CPU burners) and is ignored: it
        would make the robot look one failure timeout late, and its role and health are old.

        :returns: True the first time ``robot`` is heard while not in the roster (the caller
            warns once); its heartbeats are ignored. False otherwise.
        """
        with self._lock:        # (rospy calls back from one thread per publisher)
            if robot not in self.roster:
                first = robot not in self._unknown
                self._unknown.add(robot)
                return first
            if robot not in self._beats:
                self._order.append(robot)
            elif float(stamp) < self._beats[robot].stamp:
                return False
            b = self._beats[robot] = Beat(float(stamp), int(role), int(epoch), int(health), wall)
            hist = self._history.setdefault(robot, deque(maxlen=HISTORY))
            if hist and hist[-1].stamp == b.stamp:
                hist[-1] = b
            else:
                hist.append(b)
        return False

    @property
    def order(self):
        """Robots in the order of their first heartbeat (the join order)."""
        with self._lock:
            return list(self._order)

    def beats(self, before=None):
        """robot -> its newest ``Beat`` (a copy); with ``before`` [s], its newest stamped
        before then (a tick's decision: a heartbeat of the tick itself may or may not have
        arrived, so it does not count; README "Tick order")."""
        with self._lock:
            if before is None:
                return dict(self._beats)
            out = {}
            for r, hist in self._history.items():
                b = next((b for b in reversed(hist) if b.stamp < before - STAMP_EPS), None)
                if b is not None:
                    out[r] = b
            return out

    def alive(self, now, wall, before=None):
        """Robots heard within the failure timeout and healthy, at ``now`` [s] and ``wall``
        (from their heartbeats stamped before ``before``, when given: ``beats``).

        "Now" is the simulated clock, but never more than one timeout past the newest heartbeat
        of any robot: if the role manager falls behind in reading heartbeats (a loaded machine
        running faster than real time), it must not declare everybody failed. When no robot at
        all has been heard for ALL_SILENT seconds, the clock alone counts.
        """
        beats = self.beats(before)
        newest = max((b.stamp for b in beats.values()), default=now)
        if now - newest < ALL_SILENT:
            now = min(now, newest + self.timeout)
        return {r for r, b in beats.items()
                if b.health == OK and (now - b.stamp <= self.timeout
                                       or wall - b.arrived <= self.wall_grace)}

    def claims(self, now):
        """robot -> (role, epoch) of the healthy heartbeats at most one timeout old at ``now``:
        what the robots act on, for ``RoleAssigner.from_heartbeats``."""
        return {r: (b.role, b.epoch) for r, b in self.beats().items()
                if b.health == OK and now - b.stamp <= self.timeout}

    def heard(self):
        """Sorted (robot, newest stamp [s]) of every roster robot heard so far."""
        return sorted((r, b.stamp) for r, b in self.beats().items())


class RotationSchedule:
    """When the periodic leader switch (thesis chapter 3) is due: every ``period`` [s], on the
    multiples of the period after the start. ``period`` None or 0: never."""

    def __init__(self, period):
        self.period = period or None
        self.next = None            # [s] simulated time of the next rotation

    def start(self, now):
        """Schedule the first rotation: the first multiple of the period after ``now``."""
        if self.period:
            self.next = (now // self.period + 1) * self.period

    def due(self, now):
        """True once per period, at the first call with ``now`` at or past the due time."""
        if self.next is not None and now >= self.next - ROTATE_SLACK:
            self.next += self.period
            return True
        return False


def rotation_period(rotate_period, lap):
    """The rotation period [s]: ``rotate_period`` (seconds, None, or 'lap' = ``lap`` [s], the
    trajectory's period)."""
    return float(lap) if rotate_period == 'lap' else rotate_period


class RoleManager:
    """The role manager without ROS: heartbeats in, role tables (Algorithm 3) out.

    :param n_roles, roster, mode: as for ``RoleAssigner``.
    :param failure_timeout, wall_grace: as for ``FailureDetector``.
    :param rotate_period: [s] between leader switches (``rotation_period``), None: none.

    Start: at a fresh team start (every roster robot heard, healthy, all without a role at
    epoch 0) the roles are assigned at once, in roster order. Otherwise (a restart while the
    team runs, or a robot not healthy at the start) the manager listens for one failure timeout from ``listen``, then rebuilds the table from the
    heartbeats' claims, continuing the epoch, so that no robot changes role. After the start,
    ``update`` follows failures and joins and rotates on schedule.
    """

    def __init__(self, n_roles, roster, mode='failover', failure_timeout=0.15, wall_grace=0.0,
                 rotate_period=None):
        self.assigner = RoleAssigner(n_roles, roster, mode)
        self.detector = FailureDetector(self.assigner.roster, failure_timeout, wall_grace)
        self.rotation = RotationSchedule(rotate_period)
        self.t0 = None              # [s] simulated time the listening started
        self.started = False

    @property
    def timeout(self):
        """[s] the failure timeout."""
        return self.detector.timeout

    @property
    def listening(self):
        """Whether ``listen`` was called."""
        return self.t0 is not None

    def listen(self, now):
        """Start listening at ``now`` [s] (the caller hears every heartbeat publisher)."""
        if self.t0 is None:
            self.t0 = now

    def fresh(self):
        """Every roster robot heard and healthy, none acting on a role (epoch 0): a new team.
        (A robot whose driver has not linked yet, NO_DRIVER, would otherwise lose its role in
        the first update and join at the end: the start waits for it, or one timeout.)"""
        beats = self.detector.beats()
        return (set(self.assigner.roster) <= set(beats)
                and all(b.role < 0 and b.epoch == 0 and b.health == OK for b in beats.values()))

    def should_start(self, now):
        """Whether to ``start`` at ``now`` [s]: a fresh team, or one timeout of listening."""
        if self.t0 == 0.0 and now > 0.0:
            self.t0 = now       # (t = 0 may only mean that the clock has not arrived yet)
        return self.fresh() or (self.t0 is not None and now - self.t0 >= self.timeout)

    def start(self, now, last_epoch=0):
        """The first table: rebuilt from the claims (``RoleAssigner.from_heartbeats``), whose
        epoch is at least ``last_epoch``, the highest epoch the previous run published.

        :returns: (table, why) to publish.
        """
        claims = self.detector.claims(now)
        table = self.assigner.from_heartbeats(claims, last_epoch=last_epoch)
        self.started = True
        self.rotation.start(now)
        return table, 'start, from %d heartbeats' % len(claims)

    def update(self, now, wall, tick=False):
        """Follow failures and joins (one table), then rotate if due (another table).
        ``tick``: ``now`` is a tick (README "Tick order"): only heartbeats stamped before it
        count.

        :returns: list of (table, why) to publish, in order; empty when nothing changed.
        """
        out = []
        old = self.assigner.table
        alive = self.detector.alive(now, wall, now if tick else None)
        table = self.assigner.update(alive, joined_order=self.detector.order)
        if table is not old:
            gone = sorted(set(old.robots) - set(table.robots))
            came = sorted(set(table.robots) - set(old.robots))
            why = ' '.join(['failed ' + ','.join(gone)] * bool(gone)
                           + ['joined ' + ','.join(came)] * bool(came))
            out.append((table, why or 'change'))
        if self.rotation.due(now):
            rotated = self.assigner.rotate()
            if rotated is not table:
                out.append((rotated, 'rotation'))
        return out


class Ticks:
    """The simulator's ticks (``/team/poses``) as the role manager follows them (README "Tick
    order"): the newest tick and the one before, and whether ticks decide at all.

    :param gap: [s of wall time] without a tick for longer, simulated time is held (the
        runner's events) or there are no ticks: the node polls its clock instead.
    """

    def __init__(self, gap=TICK_GAP):
        self.gap = float(gap)
        self.tick = -1.0            # [s] the newest tick decided at (-1: none yet)
        self.prev = -1.0            # [s] the one before
        self.wall = -math.inf       # [s wall] when the newest came

    def on_tick(self, t, wall):
        """A tick stamped ``t`` [s] arrived at ``wall``: True when it is new (decide at it)."""
        self.wall = wall
        if t <= self.tick:
            return False
        self.tick, self.prev = t, self.tick
        return True

    def following(self, wall):
        """Whether ticks decide at ``wall`` [s]: one came less than ``gap`` ago."""
        return wall - self.wall < self.gap

    def complete(self, heard):
        """Whether every robot heard at the previous tick has been heard at the newest one
        (``heard``: FailureDetector.heard): the report the simulator waits for, one per tick
        rather than one per heartbeat. Always before the first tick."""
        if self.tick < 0.0:
            return True
        return all(t >= self.tick - STAMP_EPS for _, t in heard if t >= self.prev - STAMP_EPS)


class HeardReport:
    """When to resend the heard report (the heartbeats read, for the simulator's lockstep):
    on a change, and every HEARD_EVERY seconds of wall time for a late subscriber."""

    def __init__(self):
        self.sent = None
        self.wall = None            # [s] wall time of the last report

    def due(self, heard, wall):
        """Whether to send ``heard`` (``FailureDetector.heard``) at ``wall`` [s]; if so it
        counts as sent."""
        if heard != self.sent or self.wall is None or wall - self.wall > HEARD_EVERY:
            self.sent, self.wall = heard, wall
            return True
        return False


__all__ = ['OK', 'ALL_SILENT', 'Beat', 'FailureDetector', 'RotationSchedule', 'rotation_period',
           'RoleManager', 'Ticks', 'HeardReport']
