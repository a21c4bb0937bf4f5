"""When the simulator may advance simulated time (no ROS; wall times are passed in).

``Lockstep`` (the simulator's ``~sync``): after poses at simulated time t go out, time waits
until every active robot (one that has sent a command) has answered with a command, and the
role manager's ``/team/role_manager/heard`` report (robot -> newest heartbeat stamp it
processed) covers each robot sent a pose up to that pose's stamp (a controller sends its
heartbeat before its command, README "Tick order"). With the ticks of ``/team/poses``
(``on_tick``) it also waits for the role manager to have decided the roles at the tick, once
that manager reports ticks at all, and for the heartbeat of the tick's stamp from an active robot
the tick carries no pose of; the newest epoch it reported (``epoch``) goes out with the
next tick. A robot that has not answered
``timeout`` wall seconds after the start of a wait is given up (no longer waited for until it
sends a command again) only when it is gone: with an ``alive`` test (the node: whether the
robot's command connection is still open), a stalled controller (a loaded computer, SIGSTOP)
keeps its connection and is waited for as long as it takes, so a stall slows simulated time
and never removes a robot, while a killed one's connection closes and it is given up; without
one, every robot late at the timeout is. The role manager likewise (``alive(MANAGER)``): a
restarting one is given up until its next report.

With the overhead camera (``localization: camera``) the poses are the localization's: after an
image at t goes out (``on_frame``), time also waits for the localization's report on it
(``on_localized``: the robots it published a pose for), and a robot it did not see owes no
answer. Every active robot is marked as owing one when the image goes out, before anything can
answer (a robot seen then answers as in ideal mode, perhaps before the report arrives), and the
report releases the robots not seen. A localization that is gone (``alive(LOCALIZER)`` false
past the timeout) is given up for that image, and with it the answers.

``TeamWait`` (the simulator's ``~wait_for_team``): time is held at 0 until every robot has sent
a heartbeat, or until a wall deadline, so that a team whose controllers start slowly starts
together.

The callers serialise the calls (the simulator holds its lock).
"""
import math

from formation_control.membership import NODE, STAMP_EPS

MANAGER = NODE   # the name ``alive`` is asked about for the role manager
LOCALIZER = '/overhead_localization'   # ... and for the localization (camera mode)


class Lockstep:
    """The lockstep bookkeeping; ``enabled`` False never holds time."""

    def __init__(self, enabled=True, timeout=1.0):
        self.enabled = bool(enabled)
        self.timeout = float(timeout)   # [s wall]
        self.active = set()      # robots whose controllers answer poses
        self.awaiting = set()    # robots whose answer to the last poses is outstanding
        self.heard = {}          # robot -> newest heartbeat stamp the role manager processed
        self.manager_synced = False   # a report has come since the last give-up
        self.heard_due = {}      # robot -> the role manager must have heard it up to this stamp
        self.manager_tick = -1.0  # [s] the newest tick the role manager decided the roles at
        self.tick_due = None     # [s] ... and the one it must have decided at (on_tick)
        self.epoch = -1          # the newest epoch it reported (-1: no report yet)
        self._deadline = None    # [s wall] of the wait in progress
        self._gone = []          # robots given up during the wait in progress
        self._manager_gone = False
        self.frame_due = None    # [s] stamp of the image whose localization report is owed

    def on_command(self, robot):
        """``robot`` sent a command: it answered, and is waited for from now on."""
        self.active.add(robot)
        self.awaiting.discard(robot)

    def on_poses(self, robot, stamp, connected=None):
        """A pose of ``robot`` taken at simulated time ``stamp`` [s] goes out: an active robot
        owes an answer, and the role manager its heartbeat of that stamp.
        ``connected``: the robot's controller is linked (its commands reach the simulator), so
        it is active from its first pose on: otherwise time would run unchecked between the
        start and its first answer, and a controller slow to answer (a loaded computer) would
        see its pose go stale. An active robot no longer linked (``connected`` False; None:
        not known) is given up at once."""
        if self.enabled and connected:
            self.active.add(robot)
        elif self.enabled and connected is not None and robot in self.active:
            # its link has closed (a killed controller): given up now, not after a timeout's
            # stall, in which nothing else moves
            self._give_up([robot])
        if self.enabled and robot in self.active:
            self.awaiting.add(robot)
            self.heard_due[robot] = stamp

    def on_tick(self, t, posed=()):
        """The tick ``t`` [s] goes out (``/team/poses``, after ``on_poses`` for the robots
        ``posed`` in it): the role manager decides at it. An active robot without a pose in it
        (its localization lost) answers with its heartbeat alone, stamped t, so its watchdog's
        NO_POSE reaches the role manager at a tick, not when its heartbeat thread happens to
        run. Returns the epoch to send with the tick (``epoch``)."""
        if self.enabled:
            self.tick_due = t
            for robot in self.active.difference(posed):
                self.heard_due[robot] = t
        return self.epoch

    def on_frame(self, stamp, robots, connected):
        """An image taken at ``stamp`` [s] goes out (camera mode): its report is owed, and each
        of ``robots`` an answer as for a pose (``connected(robot)``, as on_poses) until the
        report says it was not seen."""
        if not self.enabled:
            return
        self.frame_due = stamp
        for robot in robots:
            self.on_poses(robot, stamp, connected(robot))

    def on_localized(self, stamp, seen):
        """The localization's report on the image of ``stamp`` [s]: it published poses of the
        robots ``seen``; the others owe no answer to it."""
        if self.frame_due is not None and stamp >= self.frame_due - 1e-9:
            self.frame_due = None
            self.awaiting.intersection_update(seen)
            for robot in set(self.heard_due) - set(seen):   # no pose, no heartbeat owed
                del self.heard_due[robot]

    def on_heard(self, robots, stamps, tick=-1.0, epoch=-1):
        """A role manager report: robots[k]'s newest processed heartbeat is stamps[k] [s]; it
        decided the roles at tick ``tick`` [s] (-1: it does not follow ticks), where its newest
        epoch was ``epoch``."""
        self.heard = dict(zip(robots, stamps))
        self.manager_tick = tick
        self.epoch = max(self.epoch, epoch)
        self.manager_synced = True

    def manager_behind(self):
        """Whether the role manager has not yet heard an active robot up to the stamp of its
        last pose, or (once it follows ticks) not decided at the last tick."""
        if not self.manager_synced:
            return False
        if (self.tick_due is not None and self.manager_tick >= 0.0
                and self.manager_tick < self.tick_due - STAMP_EPS):
            return True
        return any(self.heard.get(r, -math.inf) < self.heard_due[r] - STAMP_EPS
                   for r in self.active if r in self.heard_due)

    def blocked(self):
        """Whether time must wait: answers or a localization report outstanding, or the role
        manager behind."""
        return bool(self.awaiting) or self.frame_due is not None or self.manager_behind()

    def waiting(self, wall, alive=None):
        """Whether time is still held at wall time ``wall`` [s]: blocked, and the wait (begun
        at the first call after the last ``end_wait``) younger than ``timeout``, or, past it,
        blocked by robots (or the role manager) for which ``alive(name)`` is true."""
        if self._deadline is None:
            self._deadline = wall + self.timeout
        if not self.blocked():
            return False
        if wall < self._deadline:
            return True
        if alive is None:
            return False
        if self.frame_due is not None and not alive(LOCALIZER):
            self.frame_due = None                 # no report, and no pose, is coming
            self.awaiting.clear()
        # every active robot whose link closed, answered or not: a controller killed while time
        # runs sends its stop as it shuts down, which answers the tick whose heartbeat it never
        # sent (its heartbeat topic closed first), and time then waited for the role manager
        # to hear that heartbeat, for good (test_rviz, a controller killed at speedup 2)
        gone = sorted(r for r in self.active if not alive(r))
        self._give_up(gone)
        if self.manager_behind() and not alive(MANAGER):
            self.manager_synced, self._manager_gone = False, True
        return self.blocked()

    def _give_up(self, robots):
        self._gone += robots
        self.active.difference_update(robots)
        self.awaiting.difference_update(robots)

    def end_wait(self):
        """Finish a wait (answered, given up or stopped): the robots still owing an answer are
        no longer waited for, nor a role manager still behind. Returns (the robots given up in
        this wait, sorted; whether the role manager was given up)."""
        self._deadline = None
        self.frame_due = None
        self._give_up(sorted(self.awaiting))
        gone, self._gone = sorted(self._gone), []
        manager = self._manager_gone or self.manager_behind()
        if manager:
            self.manager_synced = False
        self._manager_gone = False
        return gone, manager


class TeamWait:
    """Hold time until every robot of ``names`` has sent a heartbeat, or until wall time
    ``deadline`` [s]."""

    def __init__(self, names, deadline):
        self.missing = set(names)
        self.deadline = float(deadline)
        self.done = False

    def heard(self, robot):
        """A heartbeat of ``robot``."""
        self.missing.discard(robot)

    def over(self, wall):
        """At wall time ``wall`` [s]: None while waiting; when the wait ends (every robot heard,
        or the deadline passed), once, the robots not heard (sorted; [] when all were)."""
        if self.done or (self.missing and wall <= self.deadline):
            return None
        self.done = True
        return sorted(self.missing)
