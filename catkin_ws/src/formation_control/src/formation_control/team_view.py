"""One robot's view of its team: the role it acts on, the leader state it follows, its obstacles.

The controller feeds it what it hears on the team topics (role tables from ``/team/roles``,
leader states from ``/team/leader_state``, the other robots' poses) and reads back what
``FormationController.step`` needs. The rules:

* Role and epoch: from the newest role table (``slots``: robot per role, index = rank,
  0 = leader, "" = vacant). Epochs increase monotonically, so a table with an older epoch than
  the newest one is stale (a late delivery) and is ignored; one with the same epoch replaces
  it (a latched table delivered again). With ticks (``act_on``: the simulator's ``/team/poses``
  carries the epoch the role manager had reached when it released the tick) the table in
  force is the newest one up to that epoch: one that arrives early (the role manager decided
  during this tick) waits for the next tick, so every robot takes it up at the same tick.
  Before any table, no role (-1: hold still), or with ``static_roles`` (no role manager) the
  join order: the scenario's i-th robot takes role i while i < n_roles.
* Leader state: only the current leader's counts, i.e. ``slots[0]`` of the newest table, or the
  join order's first robot before any table (a former leader may still publish for a moment
  after a new table). A robot never follows its own leader state.
* Obstacles (thesis Algorithm 2): the scenario's static discs, then every other robot at its
  last pose with the profile's radius Rr: kind 'robot' while the newest table has it in a slot
  or on standby (or there is no table yet), 'failed' otherwise: a failed robot stays on the
  floor and is an obstacle for everyone else (thesis section 4.3).
* The tick order (README "Tick order"): at a pose stamped t, the leader state stamped before t
  (the previous tick's: the leader sends its state of tick t only after its own pose of t) is
  extrapolated to t (``FormationController.desired``), and the other robots' poses count up to
  t (``upto=t``). What a tick still waits for is ``owed``: the leader's state of the previous
  tick, the others' poses of this one, each only from a sender whose stream was regular (it
  sent the tick before; the leader's also when it took the lead at the previous tick), so a
  failed sender is waited for once, never again.

Pure (no rospy): the controller node holds the lock; lengths m, angles rad, times s.
"""
import math
from collections import deque

from formation_control.limit_cycle import Obstacle
from formation_control.membership import STAMP_EPS

NO_ROLE = -1     # the role of a robot that acts on none (Heartbeat.role)
HISTORY = 8      # stamped inputs kept per robot: the newest before a tick is among them


class TeamView:
    """What robot ``name`` knows of its team.

    Parameters
    ----------
    name : str
        This robot.
    robots : list of str
        The scenario's robots in join order.
    n_roles : int
        Formation roles (the leader and the slots).
    radius : float
        Rr [m], every robot's radius (the profile's).
    static_obstacles : iterable of (x, y, r)
        The scenario's discs [m].
    static_roles : bool
        Act on the join order until a role table arrives (no role manager).
    """

    def __init__(self, name, robots, n_roles, radius, static_obstacles=(), static_roles=False):
        self.name = name
        self.robots = list(robots)
        self.n_roles = int(n_roles)
        self.radius = float(radius)
        self.static_obstacles = [Obstacle('obstacle%d' % k, x, y, r)
                                 for k, (x, y, r) in enumerate(static_obstacles)]
        self.static_roles = bool(static_roles)
        self.table = None       # the role table in force (anything with epoch, slots, standby)
        self.held = []          # the tables received, by epoch, the newest last
        self.cap = None         # act on tables up to this epoch (act_on); None: the newest
        self.led_before = None  # the leader in force before the last act_on (its tick's)
        self.leader = {}        # robot -> deque of (t, posture.LeaderState) it sent
        self.others = {}        # robot -> deque of (t, x, y), its poses

    # -- inputs ---------------------------------------------------------------------------
    def on_roles(self, table):
        """Take a role table. Returns (old role, new role) of the table in force, or None when
        the table is older than the newest one and therefore ignored."""
        if self.held and table.epoch < self.held[-1].epoch:
            return None
        self.held = [t for t in self.held if t.epoch < table.epoch][-HISTORY:] + [table]
        return self._in_force()

    def act_on(self, epoch):
        """At a tick: act on the newest table up to ``epoch`` (-1: the newest of all).
        Returns (old role, new role)."""
        self.led_before = self.leader_robot()
        self.cap = None if epoch < 0 else int(epoch)
        return self._in_force()

    def _in_force(self):
        old = self.role_epoch()[0]
        fit = [t for t in self.held if self.cap is None or t.epoch <= self.cap]
        self.table = fit[-1] if fit else None
        return old, self.role_epoch()[0]

    def on_leader_state(self, robot, t, state):
        """A leader state (posture.LeaderState) that ``robot`` stamped at t [s]; our own is
        dropped. Kept per sender: ``leader_state`` takes the current leader's."""
        if robot != self.name:
            self.leader.setdefault(robot, deque(maxlen=HISTORY)).append((t, state))

    def on_pose(self, robot, x, y, t):
        """Another robot's position [m], stamped t [s]; a non-finite one is no pose (a
        localization that lost the robot: it would make a NaN obstacle, and no leader state
        is owed of a tick the leader had no pose of)."""
        if robot != self.name and math.isfinite(x) and math.isfinite(y) and math.isfinite(t):
            self.others.setdefault(robot, deque(maxlen=HISTORY)).append((t, x, y))

    # -- outputs --------------------------------------------------------------------------
    def static_role(self):
        """The join-order role: the i-th robot takes role i, none beyond the formation."""
        i = self.robots.index(self.name)
        return i if i < self.n_roles else NO_ROLE

    def role_epoch(self):
        """(role, epoch) this robot acts on: from the newest table; (static role or -1, 0)
        before any."""
        t = self.table
        if t is None:
            return (self.static_role() if self.static_roles else NO_ROLE), 0
        slots = list(t.slots)
        return (slots.index(self.name) if self.name in slots else NO_ROLE), t.epoch

    def on_standby(self):
        """Whether the table in force lists this robot on standby (no role)."""
        return self.table is not None and self.name in tuple(self.table.standby)

    def leader_robot(self):
        """The robot whose leader state counts: the newest table's role 0, else the join
        order's first robot; None (or "") when role 0 is vacant."""
        slots = list(self.table.slots) if self.table is not None else self.robots
        return slots[0] if slots else None

    def leader_state(self, before=math.inf):
        """(LeaderState, its stamp t [s]) of the current leader, the newest stamped before
        ``before``, or (None, None)."""
        found = _newest(self.leader.get(self.leader_robot(), ()), before)
        return (found[1], found[0]) if found else (None, None)

    def owed(self, t, previous, earlier, others=True, epoch=-1):
        """What a tick at pose stamp t [s] still lacks, given our two previous pose stamps
        ``previous`` and ``earlier`` (None before them): the current leader's state of the
        previous tick when we follow, it sent one of the tick before and we have its pose of
        the previous tick ('leader'), with
        ``others`` each other robot's pose of this tick when it sent one of the previous
        ('robot3'; a tick of /team/poses brings them all), and the role table of ``epoch``
        when we have none so new ('roles'). A list."""
        owed = ['roles'] if epoch >= 0 and not (self.held and
                                                self.held[-1].epoch >= epoch) else []
        if previous is None:
            return owed
        if others:
            owed += [r for r, poses in self.others.items()
                     if previous <= max(p[0] for p in poses) < t]
        if self.role_epoch()[0] >= 1 and earlier is not None:
            leader = self.leader_robot()
            newest = max((e[0] for e in self.leader.get(leader, ())), default=-math.inf)
            regular = earlier <= newest
            # a leader that took over at the previous tick (act_on) owes its first state as
            # well: whether that one was in decided, by the load, whether a follower tracked
            # or waited at the tick after a leader change (E3-2 under load)
            new = self.led_before is not None and self.led_before != leader
            # the leader sends its state of a tick only when it had its pose of the tick: none
            # is owed of a tick without it (its localization lost, the camera missed it),
            # whose poses were all in before this tick (its message, or waited for)
            if newest < previous and (regular or new) and any(
                    abs(p[0] - previous) <= STAMP_EPS for p in self.others.get(leader, ())):
                owed.append('leader')
        return owed

    def obstacles(self, upto=math.inf):
        """limit_cycle.Obstacle list: the static discs, then the other robots at their newest
        pose stamped at or before ``upto`` (kind 'robot' or 'failed', see the module
        docstring)."""
        members = (set(self.table.slots) | set(self.table.standby)
                   if self.table is not None else None)
        obs = list(self.static_obstacles)
        for robot, poses in self.others.items():
            found = _newest(poses, upto, inclusive=True)
            if found:
                kind = 'robot' if members is None or robot in members else 'failed'
                obs.append(Obstacle(robot, found[1], found[2], self.radius, kind))
        return obs


def _newest(stamped, bound, inclusive=False):
    """The entry (t, ...) of ``stamped`` with the largest t < ``bound`` (<= when
    ``inclusive``), or None."""
    return max((e for e in stamped if e[0] < bound or inclusive and e[0] == bound),
               key=lambda e: e[0], default=None)
