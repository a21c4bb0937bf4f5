"""One robot's controller as its node runs it, without ROS: what it hears in, one tick per pose out.

``nodes/controller`` turns messages into the ``on_*`` calls and a ``Tick`` into messages. Per
pose (``on_pose``):

1. the role, the leader state and the obstacles from the robot's ``TeamView``: the leader's
   state of the previous tick, the others' poses up to this one, so that the order in which
   the inputs of one tick arrive changes nothing (README "Tick order"); in lockstep the node
   first waits (``wait_for_inputs``) for those still owed;
2. ``FormationController.step``: desired posture, avoidance or tracking, saturated command;
3. the health (``health.Health``): a robot that is not OK (NO_POSE, NO_DRIVER) is stopped
   (INTERFACE.md), so its command is zero;
4. while leading (role 0), the leader state to publish on ``/team/leader_state``, filtered from
   the pose and the command sent since the previous pose (thesis Fig. 4.15 remedy).

Between poses the node calls ``check`` (the watchdogs: no pose, driver down) and stops the robot
when it is not OK. The ``on_*`` inputs come from several threads (one per subscription, the
heartbeat loop, the marker timer): they are serialised by a lock (a condition, on which a
tick waits for an owed leader state). Times s, lengths m, angles rad.
"""
import math
import threading
import time
from dataclasses import dataclass
from typing import List, Optional, Tuple

from formation_control import health as health_mod
from formation_control.formation_controller import FormationController, Output
from formation_control.posture import LeaderState
from formation_control.scenario import ScenarioError
from formation_control.team_view import TeamView


@dataclass
class Tick:
    """What one pose produced."""
    out: Output                     # FormationController.step's output
    role: int                       # the role acted on (-1 = none)
    epoch: int                      # the role-table epoch acted on
    cmd: Tuple[float, float]        # (v [m/s], w [rad/s]) to send: out's, zero unless OK
    leader_state: Optional[LeaderState]   # to publish (role 0 only)
    status: Tuple[int, str]         # the heartbeat's (health, reason)
    notes: List[Tuple[bool, str]]   # what changed, to log: (warning?, text)

    def state_fields(self):
        """The fields of formation_control/ControllerState but header and robot: role, epoch,
        mode, obstacle, the command sent (v, w), the desired posture and the tracking errors
        (zero without one), the active limit cycle (zero without one)."""
        o = self.out
        f = dict(role=self.role, epoch=self.epoch, mode=o.mode, obstacle=o.obstacle,
                 v=self.cmd[0], w=self.cmd[1])
        if o.ref is not None:
            f.update(xd=o.ref.x, yd=o.ref.y, thd=o.ref.theta, vd=o.ref.v, wd=o.ref.w)
            f.update(zip(('ex', 'ey', 'eth'), o.errors))
        if o.cycle is not None:
            f.update(cycle_x=o.cycle.center[0], cycle_y=o.cycle.center[1], cycle_rc=o.cycle.rc,
                     cycle_s=o.cycle.s)
        return f


LINK_POLL = 0.02    # [s wall] how often a wait for an input looks at its sender's link
LINKED_WAIT = 10.0  # [s wall] the longest wait for an input whose sender is linked


class RobotController:
    """Robot ``name`` of ``scenario`` (scenario.Scenario: robots in join order, slots,
    trajectory, controller gains, obstacles) on ``profile`` (profiles.RobotProfile).

    ``pose_timeout`` [s]: NO_POSE without a pose for longer, and the longest driver/status
    silence once heard (NO_DRIVER); ``static_roles``: act on the join order until a role table
    arrives (no role manager); ``wall_clock``: wall time for the driver watchdog
    (``health.DriverWatchdog``)."""

    def __init__(self, name, scenario, profile, pose_timeout=0.5, static_roles=False,
                 wall_clock=None):
        if name not in scenario.robots:
            raise ScenarioError('%s: robot %r is not in the scenario robots %s. Fix: use one of '
                                'them' % (scenario.source, name, scenario.robots))
        self.name = name
        self.core = FormationController(profile, scenario.make_trajectory(), scenario.slots,
                                        scenario.controller, scenario.parking_place(name))
        self.view = TeamView(name, scenario.robots, scenario.n_roles, profile.radius,
                             scenario.obstacles, static_roles)
        self.health = health_mod.Health(pose_timeout, wall_clock)
        self.lock = threading.Condition()
        self.stamps = (None, None)        # the stamps of the pose before last, and the last
        self.pose = None                  # (x, y, theta), the last finite pose
        self.last_out = None              # the last Output
        self.last_cmd = (0.0, 0.0)        # the last command sent
        self.status = (health_mod.OK, 'waiting for the first pose')

    # -- inputs ---------------------------------------------------------------------------
    def on_roles(self, table):
        """A role table (ignored when its epoch is older than the newest one); returns notes
        as in Tick: the role change, if any (with ticks, at the tick that takes it up)."""
        with self.lock:
            change = self.view.on_roles(table)
            self.lock.notify_all()
        return self._role_note(change, self.view.role_epoch()[1])

    @staticmethod
    def _role_note(change, epoch):
        if change is None or change[0] == change[1]:
            return []
        return [(False, 'role %d -> %d (epoch %d)' % (change[0], change[1], epoch))]

    def on_leader_state(self, robot, t, state):
        with self.lock:
            self.view.on_leader_state(robot, t, state)
            self.lock.notify_all()

    def on_other_pose(self, robot, x, y, t):
        with self.lock:
            self.view.on_pose(robot, x, y, t)
            self.lock.notify_all()

    def wait_for_inputs(self, t, timeout, others=True, epoch=-1, linked=None):
        """Before the tick of the pose stamped t, in lockstep: wait for what the tick is owed
        (``TeamView.owed``: in lockstep each is on its way once time moved on; the leader
        sends its state before its command, the role manager its table before the report
        that releases the tick). ``linked(item, leader)``: whether the sender of an owed item
        ('roles', 'leader' with the leader's name, a robot's pose) is linked to us: True, it
        is waited for as long as it stays linked (a loaded computer delays it; a stalled
        sender's link stays open), up to LINKED_WAIT; False, not at all (a killed sender's
        link has closed); None (not known, or no ``linked``), for ``timeout`` [s wall].
        Returns what never came (the tick goes on without it), [] when all did."""
        def owed():
            return self.view.owed(t, self.stamps[1], self.stamps[0], others, epoch)
        start = time.monotonic()
        with self.lock:
            while True:
                missing = owed()
                if not missing:
                    return []
                age = time.monotonic() - start
                up = [linked(m, self.view.leader_robot()) if linked else None for m in missing]
                if not any(u is None and age < timeout or u is True and age < LINKED_WAIT
                           for u in up):
                    return missing
                self.lock.wait(LINK_POLL if linked else timeout - age)

    def act_on(self, epoch):
        """A tick of /team/poses without our pose (localization lost): no command, but the role
        table of ``epoch`` comes into force as for every robot. Returns notes as in Tick."""
        with self.lock:
            change = self.view.act_on(epoch)
            return self._role_note(change, self.view.role_epoch()[1])

    def on_tick(self, t, pose, others, epoch):
        """One tick of /team/poses: our pose (x, y, theta) stamped t, the others' as
        (robot, x, y, stamp), the role epoch to act on (-1: the newest table). As
        ``on_pose``, the role change noted first."""
        with self.lock:
            for robot, x, y, stamp in others:
                self.view.on_pose(robot, x, y, stamp)
            change = self.view.act_on(epoch)
        tick = self.on_pose(t, pose)
        if tick is not None:
            tick.notes[:0] = self._role_note(change, tick.epoch)
        return tick

    def on_driver_status(self, now, level, message=''):
        with self.lock:
            self.health.on_driver_status(now, level, message)

    # -- per pose, between poses ----------------------------------------------------------
    def on_pose(self, t, pose):
        """One tick on the own pose (x, y, theta) stamped t; None for a non-finite pose
        (ignored: nothing changes)."""
        if not all(math.isfinite(p) for p in pose):
            return None
        with self.lock:
            self.pose, self.stamps = tuple(pose), (self.stamps[1], t)
            role, epoch = self.view.role_epoch()
            leader, leader_t = self.view.leader_state(before=t)
            obstacles = self.view.obstacles(upto=t)
            standby = self.view.on_standby()
            self.health.on_pose(t)
            status, notes = self._set_status(self.health.check(t))
        out = self.core.step(t, pose, role, leader, leader_t, obstacles, standby)
        cmd = (out.v, out.w) if status[0] == health_mod.OK else (0.0, 0.0)
        # the filter predicts with the command that moved the robot since the previous pose
        state = self.core.leader_state(t, pose, *self.last_cmd) if role == 0 else None
        if out.mode != (self.last_out.mode if self.last_out is not None else None):
            why = (' (no role)' if role < 0 else ' (no fresh leader state)'
                   if out.mode == 'waiting' else ' ' + out.obstacle if out.obstacle else '')
            notes.append((False, '%s%s at t = %.2f s' % (out.mode, why, t)))
        with self.lock:
            self.last_cmd, self.last_out = cmd, out
        return Tick(out, role, epoch, cmd, state, status, notes)

    def check(self, now):
        """The watchdogs at time ``now``: ((health, reason), notes as in Tick). Not OK: the
        node stops the robot."""
        with self.lock:
            return self._set_status(self.health.check(now))

    def _set_status(self, status):
        """Take (health, reason); returns it and a note when the health changed."""
        was, self.status = self.status, status
        if was[0] == status[0]:
            return status, []
        if status[0] != health_mod.OK:
            return status, [(True, '%s: robot stopped (%s)' % (status[1],
                                                             health_mod.NAMES[status[0]]))]
        return status, [(False, 'OK again (was %s)' % health_mod.NAMES[was[0]])]

    # -- outputs for the heartbeat and rviz -----------------------------------------------
    def heartbeat(self):
        """The fields of formation_control/Heartbeat but header and robot: role, epoch,
        health, reason."""
        with self.lock:
            (role, epoch), (health, reason) = self.view.role_epoch(), self.status
        return dict(role=role, epoch=epoch, health=health, reason=reason)

    def snapshot(self):
        """(pose or None, role, last Output or None): what rviz draws."""
        with self.lock:
            return self.pose, self.view.role_epoch()[0], self.last_out


class HeartbeatClock:
    """When the heartbeat loop sends: at least every ``period`` s of simulated time (a pose
    tick sends one too, so in lockstep they stay in step with the simulation), and every
    ``wall_period`` s of wall time while simulated time is held (team start-up, the runner's
    events) so that the team sees the robot is up. Time may jump: a robot started while time
    is held at t > 0 first sees t = 0, then t; time going back sends at once."""

    def __init__(self, period, wall_period=0.2):
        self.period, self.wall_period = float(period), float(wall_period)
        self.last_sim, self.last_wall = None, 0.0
        self.prev_now = None        # ``now`` at the previous call

    def due(self, now, wall, last_sent):
        """True when a heartbeat is due at simulated time ``now``, wall time ``wall`` (a
        monotonic clock), the last one sent stamped ``last_sent``; a True counts as sent.
        Held means: ``now`` has not moved since the previous call (not since the last send,
        which a pose tick may have stamped ahead of /clock: lockstep then waited for
        heartbeats that never came)."""
        held, self.prev_now = now == self.prev_now, now
        due = (self.last_sim is None or now >= last_sent + self.period or now < self.last_sim
               or (held and wall - self.last_wall >= self.wall_period))
        if due:
            self.last_sim, self.last_wall = now, wall
        return due
