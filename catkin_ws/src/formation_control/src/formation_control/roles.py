"""Role assignment: thesis Algorithm 3 (chapter 4.2) and the periodic leader switch (chapter 3).

Reference: "Leader-Follower Formation Control of ROS Enabled Mobile Robots Subject to Robots
Failure", Algorithm 3 ("Assignment algorithm"), section 4.3 (failure cases) and the periodic
switch of chapter 3; distilled in ``docs/thesis_model.md`` sections 5 and 6.

Roles are ranked 0 (leader) .. n-1 (lowest follower); n is the number of formation roles
(1 leader + the formation's slots), not the number of robots. The rules implemented:

- The occupied roles always form a contiguous prefix 0..m-1.
- Vacancies (one or several at once) close up keeping order: a robot on role r moves to
  r - (number of vacancies above r). Algorithm 3 reaches this by iterating "move one step up
  when the role directly above is vacant" per robot; here the fixed point is computed at once and
  published as one table with one epoch, so no intermediate table (where two robots could act on
  the same role) ever exists.
- A joining robot takes the first role behind the occupied prefix; robots joining at the same
  instant join in roster order (or in an explicit order given to ``update``).
- A failed robot's role is reset; when it comes back it joins like a new robot (at the back).
- More alive robots than roles: the extra ones wait in ``standby`` (in join order) and take the
  first free role when one opens, before any new joiner. Fewer: the trailing roles are vacant.
- Periodic switch (``rotate``): the robot on role 1 leads, every robot moves up one role and the
  former leader takes the last *occupied* role (role := role - 1 mod m). Standby is unaffected.

Everything here is pure (no rospy): tables are immutable values, the assigner holds only the
current table. The ROS side (``/team/role_manager``) turns heartbeats into ``update`` calls and
publishes the returned table on ``/team/roles``.
"""
from collections import namedtuple
from dataclasses import dataclass
from typing import Tuple

VACANT = ''                       # slot value of a vacant role (docs/INTERFACE.md, RoleTable.slots)
NO_ROLE = -1                      # heartbeat role of a robot acting on no role
MODES = ('failover', 'rotate')

RoleConflict = namedtuple('RoleConflict', 'epoch role robots')
RoleConflict.__doc__ = ('Two robots acting on the same role in the same epoch '
                        '(robots: a sorted pair of names).')


class RoleTableError(ValueError):
    """A role table breaks one of the invariants checked by ``check_invariants``."""


@dataclass(frozen=True)
class RoleTable:
    """One published assignment (mirrors ``formation_control/RoleTable`` without the header).

    epoch:   increases by one whenever the assignment changes.
    slots:   robot name per role (index = rank, 0 = leader), ``VACANT`` ("") when vacant.
    standby: robots alive but without a role, in the order they will be given one.
    mode:    ``failover`` or ``rotate``.
    """
    epoch: int
    slots: Tuple[str, ...]
    standby: Tuple[str, ...] = ()
    mode: str = 'failover'

    def __post_init__(self):
        # accept lists from callers (message fields) but store tuples: the table stays hashable
        object.__setattr__(self, 'slots', tuple(self.slots))
        object.__setattr__(self, 'standby', tuple(self.standby))
        if self.mode not in MODES:
            raise RoleTableError('mode must be one of %s, got %r' % (MODES, self.mode))

    @classmethod
    def empty(cls, n_roles, mode='failover', epoch=0):
        """A table with every role vacant."""
        return cls(epoch=epoch, slots=(VACANT,) * n_roles, standby=(), mode=mode)

    @property
    def n_roles(self):
        """Number of roles n (leader + formation slots)."""
        return len(self.slots)

    @property
    def leader(self):
        """The robot on role 0, or None when the team is empty."""
        return self.slots[0] if self.slots and self.slots[0] else None

    @property
    def members(self):
        """Robots holding a role, in role order (vacant roles skipped)."""
        return tuple(r for r in self.slots if r)

    @property
    def occupied(self):
        """m, the number of occupied roles."""
        return len(self.members)

    @property
    def robots(self):
        """Every robot the table knows as alive: members in role order, then standby."""
        return self.members + self.standby

    def role_of(self, robot):
        """The role ``robot`` holds, or -1 (standby, failed or unknown)."""
        try:
            return self.slots.index(robot) if robot else NO_ROLE
        except ValueError:
            return NO_ROLE

    def same_assignment(self, other):
        """True when ``other`` assigns the same roles and standby (epoch and mode ignored)."""
        return self.slots == other.slots and self.standby == other.standby


def check_invariants(table, roster=None):
    """Raise ``RoleTableError`` (a ``ValueError``) if ``table`` is not a valid assignment.

    Checked: epoch >= 0; no robot twice (in slots, in standby, or in both); the occupied roles
    are a contiguous prefix 0..m-1; standby is empty unless every role is occupied (a standby
    robot takes the first free role); with ``roster``, every robot is a roster robot.
    """
    if table.epoch < 0:
        raise RoleTableError('negative epoch %d' % table.epoch)
    members = table.members
    if len(set(members)) != len(members):
        raise RoleTableError('duplicate robot in slots %r' % (table.slots,))
    if len(set(table.standby)) != len(table.standby) or VACANT in table.standby:
        raise RoleTableError('duplicate or empty name in standby %r' % (table.standby,))
    both = set(members) & set(table.standby)
    if both:
        raise RoleTableError('robot(s) %s both in slots and standby' % sorted(both))
    m = len(members)
    if VACANT in table.slots[:m]:
        raise RoleTableError('occupied roles are not a contiguous prefix: %r' % (table.slots,))
    if table.standby and m < table.n_roles:
        raise RoleTableError('standby %r while role %d is vacant' % (table.standby, m))
    if roster is not None:
        unknown = set(table.robots) - set(roster)
        if unknown:
            raise RoleTableError('robot(s) %s not in the roster' % sorted(unknown))
    return table


def role_conflict(heartbeats):
    """Conflicting claims among ``heartbeats``, an iterable of (robot, role, epoch).

    A role conflict (docs/INTERFACE.md) is two different robots acting on the same role (>= 0)
    in the same epoch. Repeated heartbeats of one robot are not a conflict. Returns a sorted list of
    ``RoleConflict(epoch, role, (robot_a, robot_b))``, one per pair; empty means no conflict.
    """
    holders = {}                                  # (epoch, role) -> set of robots
    for robot, role, epoch in heartbeats:
        if role is not None and role >= 0:
            holders.setdefault((epoch, role), set()).add(robot)
    out = []
    for (epoch, role), robots in holders.items():
        names = sorted(robots)
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                out.append(RoleConflict(epoch, role, (a, b)))
    return sorted(out)


def close_up(slots, leaving):
    """Remove ``leaving`` from ``slots`` and close the vacancies up (Algorithm 3's fixed point).

    A robot on role r moves to r - v(r), v(r) = number of vacant roles above r (after removing
    ``leaving``). Returns the new slots, same length, vacancies at the end.
    """
    n = len(slots)
    out = [VACANT] * n
    vacancies_above = 0
    for role, robot in enumerate(slots):
        if not robot or robot in leaving:
            vacancies_above += 1
        else:
            out[role - vacancies_above] = robot
    return tuple(out)


class RoleAssigner:
    """Role-assignment state machine (thesis Algorithm 3 + periodic switch).

    :param n_roles: number of formation roles n (1 leader + number of slots), >= 1.
    :param roster: names of the known robots; their order breaks ties between simultaneous joins.
    :param mode: ``failover`` or ``rotate``; carried in the table (``rotate`` works in both: the
        role manager decides when to call it).

    Every mutating method returns the new current ``RoleTable``; its epoch grows by one exactly
    when the assignment (slots or standby) changes, so a no-op returns the same table.

    Unknown robots: a name not in the roster is never put in the table. Every method that takes
    robot names skips such a name and records it in ``self.ignored`` (a set, cumulative over the
    assigner's life; the node logs new entries). No exception: one bad heartbeat must not stop
    the role manager.
    """

    def __init__(self, n_roles, roster, mode='failover'):
        if int(n_roles) < 1:
            raise ValueError('n_roles must be >= 1, got %r' % (n_roles,))
        roster = list(roster)
        if not roster or any(not isinstance(r, str) or not r for r in roster):
            raise ValueError('roster must be a non-empty list of non-empty names: %r' % roster)
        if len(set(roster)) != len(roster):
            raise ValueError('duplicate name in roster %r' % roster)
        if mode not in MODES:
            raise ValueError('mode must be one of %s, got %r' % (MODES, mode))
        self.n_roles = int(n_roles)
        self.roster = tuple(roster)
        self.mode = mode
        self._rank = {name: i for i, name in enumerate(self.roster)}
        self.ignored = set()
        self._table = RoleTable.empty(self.n_roles, mode)

    # -- state -------------------------------------------------------------------------------
    @property
    def table(self):
        """The current table."""
        return self._table

    def _known(self, robots):
        """Roster robots among ``robots`` (order kept, duplicates dropped); record the rest."""
        out = []
        for r in robots:
            if r in self._rank:
                if r not in out:
                    out.append(r)
            else:
                self.ignored.add(r)
        return out

    def _commit(self, slots, standby):
        """Install (slots, standby) as the new table, bumping the epoch only if it changed."""
        slots, standby = tuple(slots), tuple(standby)
        t = self._table
        if slots != t.slots or standby != t.standby:
            self._table = check_invariants(
                RoleTable(t.epoch + 1, slots, standby, self.mode), self.roster)
        return self._table

    # -- pure steps on (slots, standby) ------------------------------------------------------
    def _fail(self, slots, standby, robots):
        leaving = set(robots)
        slots = list(close_up(slots, leaving))
        standby = [r for r in standby if r not in leaving]
        return self._promote(slots, standby)

    @staticmethod
    def _promote(slots, standby):
        """Standby robots (in order) take the first free roles, before any new joiner."""
        slots, standby = list(slots), list(standby)
        m = sum(1 for r in slots if r)
        while standby and m < len(slots):
            slots[m] = standby.pop(0)
            m += 1
        return slots, standby

    def _join(self, slots, standby, robots):
        present = set(slots) | set(standby)
        standby = list(standby) + [r for r in robots if r not in present]
        return self._promote(slots, standby)

    def _roster_order(self, robots):
        return sorted(robots, key=self._rank.__getitem__)

    # -- public operations -------------------------------------------------------------------
    def fail(self, robots):
        """Robots ``robots`` failed: reset their roles and close the vacancies up.

        Robots not in the table are a no-op (already failed or never joined). Standby robots
        then fill the freed roles at the back, in standby order.
        """
        if isinstance(robots, str):
            robots = [robots]
        robots = self._known(robots)
        return self._commit(*self._fail(self._table.slots, self._table.standby, robots))

    def join(self, robots):
        """Robots ``robots`` joined at the same instant: each takes the first free role behind the
        occupied prefix, in roster order; with every role taken they wait in standby.

        A robot already in the table (a role or standby) is a no-op: re-joining needs a ``fail``
        first, and then the robot comes back at the back, never on its old role.
        """
        if isinstance(robots, str):
            robots = [robots]
        robots = self._roster_order(self._known(robots))
        return self._commit(*self._join(self._table.slots, self._table.standby, robots))

    def update(self, alive, joined_order=None):
        """Make the table match the set ``alive`` in one step (one epoch at most).

        Robots in the table but not in ``alive`` fail; then (so vacancies are closed and standby
        promoted first) robots in ``alive`` but not in the table join. Joiners are ordered by
        their position in ``joined_order`` (e.g. order of first heartbeat) when given, robots not
        listed there after them, ties in roster order.

        A robot that failed and came back between two calls cannot be seen in ``alive``: the
        caller must ``fail`` it when it notices the restart (e.g. a heartbeat claiming no role or
        an old epoch while the table still lists it).
        """
        alive = set(self._known(alive))
        t = self._table
        gone = [r for r in t.robots if r not in alive]
        slots, standby = self._fail(t.slots, t.standby, gone)
        present = set(slots) | set(standby)
        new = [r for r in alive if r not in present]
        if joined_order is not None:
            pos = {}
            for i, r in enumerate(joined_order):
                pos.setdefault(r, i)                  # first occurrence wins
            new.sort(key=lambda r: (pos.get(r, len(pos)), self._rank[r]))
        else:
            new = self._roster_order(new)
        return self._commit(*self._join(slots, standby, new))

    def rotate(self):
        """Periodic leader switch (thesis chapter 3, docs/thesis_model.md section 6).

        The robot on role 1 takes the lead, every robot moves up one role and the former leader
        goes to the last occupied role: role := (role - 1) mod m. Standby is unaffected. With
        fewer than two robots on roles nothing changes (same epoch).
        """
        t = self._table
        m = t.occupied
        if m < 2:
            return t
        members = t.members
        slots = members[1:] + members[:1] + (VACANT,) * (t.n_roles - m)
        return self._commit(slots, t.standby)

    def from_heartbeats(self, claims, last_epoch=0):
        """Rebuild the table after a role-manager restart from the robots' claims.

        :param claims: dict robot -> (role, epoch) from the alive robots' heartbeats (role -1 =
            none). Unknown robots are ignored (recorded in ``ignored``).
        :param last_epoch: the highest epoch known to have been published, if the node kept it
            (e.g. on the parameter server); 0 when unknown.
        :returns: the rebuilt table, which becomes the current one.

        Let E be the highest claimed epoch. Deterministic rebuild:

        1. Claims at epoch E with a valid role keep their role, in (role, roster) order; of
           several robots claiming one role (a conflict) the first in roster order keeps it and
           the others go to the head of the pending list.
        2. Movers, in this order: those duplicate losers, then stale role claims (epoch < E, or
           a role >= n) by (epoch descending, role, roster).
        3. Gaps inside the kept roles are filled with movers in order (a stale robot most likely
           missed the last table, which moved it into that gap); gaps left are closed up
           (``close_up``). Then, at the back and in this order, the remaining movers, robots
           claiming no role at epoch E (standby of the last table, roster order) and the rest
           (new joiners, roster order); robots beyond the n roles wait in standby.

        Epoch: E (republished as is) when every claimant already acts on the rebuilt table, i.e.
        claims (its rebuilt role or -1 for standby, E), and E is not below ``last_epoch`` or the
        current table's epoch; otherwise one more than the highest of these, so every robot
        switches to the rebuilt table and none keeps acting on a conflicting one. (A robot that
        died on the last role while no manager ran leaves no claim; republishing E is still
        conflict-free, since every alive robot keeps its role.) No claims: every role vacant.
        """
        known = self._known(claims)
        claims = {r: (int(claims[r][0]), int(claims[r][1])) for r in known}
        t = self._table
        top = max((epoch for _, epoch in claims.values()), default=0)
        n = self.n_roles

        kept = [VACANT] * n
        losers, stale, standby_top, fresh = [], [], [], []
        for robot in sorted(claims, key=lambda r: (claims[r][0], self._rank[r])):
            role, epoch = claims[robot]
            if epoch == top and 0 <= role < n:
                if kept[role]:
                    losers.append(robot)
                else:
                    kept[role] = robot
            elif role >= 0:
                stale.append(robot)
            elif epoch == top:
                standby_top.append(robot)
            else:
                fresh.append(robot)
        stale.sort(key=lambda r: (-claims[r][1], claims[r][0], self._rank[r]))
        movers = losers + stale                  # acted on some role, but not this one at E
        # fill the gaps inside the kept prefix with movers, then close the remaining ones up
        last_kept = max((i for i, r in enumerate(kept) if r), default=-1)
        for role in range(last_kept):
            if not kept[role] and movers:
                kept[role] = movers.pop(0)
        pending = movers + self._roster_order(standby_top) + self._roster_order(fresh)
        slots, standby = self._join(close_up(kept, ()), (), pending)

        rebuilt = RoleTable(0, slots, standby, self.mode)
        acting = all(claims[r] == (rebuilt.role_of(r), top) for r in claims)
        floor = max(top, int(last_epoch), t.epoch)
        if acting and top == floor and (t.epoch < top or t.same_assignment(rebuilt)):
            epoch = top
        else:
            epoch = floor + 1
        self._table = check_invariants(RoleTable(epoch, slots, standby, self.mode), self.roster)
        return self._table


__all__ = ['VACANT', 'NO_ROLE', 'MODES', 'RoleTable', 'RoleTableError', 'RoleConflict',
           'RoleAssigner', 'check_invariants', 'role_conflict', 'close_up']
