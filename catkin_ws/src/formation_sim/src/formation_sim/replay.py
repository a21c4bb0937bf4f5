"""Replay of a recorded run through the ROS-free cores (no ROS): the recorded inputs of each
controller and of the role manager fed to ``robot_controller.RobotController`` and
``membership.RoleManager``, for the replay regression tests (tests/unit/test_replay.py).

Controller (``replay_controller``). Per tick the node (nodes/controller ``on_pose``) gives its
core, in this order: the role tables, leader states, other robots' poses and driver statuses
it has received, then its own pose (``RobotController.on_pose``). The tick protocol (README
"Tick order") makes that input a function of the recording but for two inputs, which
are taken from what the tick itself reported (the role table and the driver's condition):

* own pose stamped t: every recorded ``/<robot>/pose`` in the robot's life (lockstep: the
  controller answers every pose; its life runs from its first to its last ``controller/state``);
* other robots' poses stamped at or before t, and leader states stamped before t (``TeamView``
  takes the newest before t of the current leader): every recorded one stamped at or before t,
  and, for a controller launched again, after the pose before its first tick: it was started
  while simulated time was held there (the runner pauses time around events), after every
  message of that tick had been sent;
* the role table: fixed by the epoch that ``/team/poses`` carried (README "Tick order"),
  which the bag does not hold (and in camera mode a controller takes up a new table at
  whichever tick it reaches it), so it is taken from what the tick itself reported: the epoch
  of the ``controller/state`` stamped t (else of the robot's heartbeat stamped t), whose table
  (``/team/roles``, latched, every epoch recorded) is fed before the tick;
* the driver's condition: the node's driver watchdog counts ``driver/status`` by the ROS and
  wall time each message arrived, which no bag holds (rosbag stamps a message with its own
  /clock, which lags in bursts: 0.4 s and more at 5x real time), so the condition each tick
  saw is taken from what the tick reported: the health of the robot's heartbeats stamped t,
  fed as an OK ``driver/status`` at t, or an ERROR one with the heartbeat's reason when one of
  them says NO_DRIVER (NO_POSE cannot happen on a pose).

The replayed command of every tick is compared with the recorded ``controller/state`` (v, w:
the command the node sent with it, header = the pose's) and the recorded
``mobile_base/cmd_vel``, which has no stamp (rosbag's time is its own /clock, which lags) and
of which rosbag may lose a few (the controller's publisher keeps one message per subscriber):
in bag order, each recorded command must be the replayed command of a later tick than the one
before it, or an exact zero (the node's stop while not OK, or at shutdown).

Role manager (``replay_role_manager``). In ideal localization its node decides at each tick of
``/team/poses`` (the recorded poses' stamps), from the heartbeats stamped before the tick, and
polls its clock while simulated time is held (the start and the runner's events), with every
heartbeat stamped up to then; in camera mode it polls its clock (the replay: at every multiple
of the scenario's clock period, ``sim.clock_period``, the runner's default 0.02 s, and at every
heartbeat stamp). The sequence of tables (epoch, slots, standby, mode) and their stamps are
compared with the recorded ``/team/roles``. The team's start is
decided from the robots' first heartbeats while time is held at 0, before rosbag has linked
to every robot, so a bag seldom holds them all (``stamps_recorded``); without them the
replayed manager starts the way a respawned one does (one failure timeout of listening, then
the table rebuilt from the heartbeats' roles and epochs): the same table, stamped later. A
relaunched robot is taken back while time is held, from heartbeats it sends before rosbag
links to it: without them in the bag the replay takes it back at a later tick.
"""
import bisect
import math
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Dict, List, Tuple

from formation_control import health as health_mod
from formation_control.angles import yaw_from_quaternion
from formation_control.membership import RoleManager, rotation_period
from formation_control.posture import LeaderState
from formation_control.profiles import get_profile
from formation_control.robot_controller import RobotController
from formation_sim.bagio import BagError, read_messages, stamp
from formation_sim.recording import CLOCK_PERIOD

LIFE_GAP = 1.0          # [s] controller states further apart: the controller was killed between
STOP = (0.0, 0.0)       # the node's stop command (not OK, shutdown)
EPS = 1e-9              # [s] stamps are floats of simulated time


@dataclass
class Table:
    stamp: float
    epoch: int
    slots: Tuple[str, ...]
    standby: Tuple[str, ...]
    mode: str

    def key(self):
        return (self.epoch, self.slots, self.standby, self.mode)


@dataclass
class Recording:
    """The replay's inputs and the recorded outputs, from one bag."""
    poses: Dict[str, List[tuple]] = field(default_factory=lambda: defaultdict(list))
    states: Dict[str, List[tuple]] = field(default_factory=lambda: defaultdict(list))
    cmds: Dict[str, List[tuple]] = field(default_factory=lambda: defaultdict(list))
    status: Dict[str, List[tuple]] = field(default_factory=lambda: defaultdict(list))
    leader: List[tuple] = field(default_factory=list)       # (stamp, robot, LeaderState)
    # (stamp, robot, role, epoch, health, reason)
    beats: List[tuple] = field(default_factory=list)
    tables: List[Table] = field(default_factory=list)


def load(path, robots):
    """The ``Recording`` of ``robots`` in the bag at ``path``."""
    rec = Recording()
    robots = set(robots)
    for topic, m, t_bag in read_messages(path):
        parts = topic.strip('/').split('/', 1)
        if topic == '/team/leader_state':
            rec.leader.append((stamp(m.header.stamp), m.robot, LeaderState(
                m.x, m.y, m.theta, m.v, m.w, m.v_dot, m.w_dot)))
        elif topic == '/team/heartbeat':
            rec.beats.append((stamp(m.header.stamp), m.robot, m.role, m.epoch, m.health,
                              m.reason))
        elif topic == '/team/roles':
            rec.tables.append(Table(stamp(m.header.stamp), m.epoch, tuple(m.slots),
                                    tuple(m.standby), m.mode))
        elif len(parts) == 2 and parts[0] in robots:
            r, what = parts
            if what == 'pose':
                p, q = m.pose.position, m.pose.orientation
                rec.poses[r].append((stamp(m.header.stamp), p.x, p.y,
                                     yaw_from_quaternion(q.x, q.y, q.z, q.w)))
            elif what == 'controller/state':
                rec.states[r].append((stamp(m.header.stamp), m.role, m.epoch, m.v, m.w))
            elif what == 'mobile_base/cmd_vel':
                rec.cmds[r].append((t_bag, m.linear.x, m.angular.z))
            elif what == 'driver/status':
                rec.status[r].append((t_bag, m.level, m.message))
    for lst in (rec.leader, rec.beats):
        lst.sort(key=lambda e: e[0])
    for d in (rec.poses, rec.states, rec.status):
        for v in d.values():
            v.sort(key=lambda e: e[0])
    missing = [what for what, ok in (('/team/roles', rec.tables), ('/team/heartbeat', rec.beats))
               if not ok] + ['/%s/pose' % r for r in sorted(robots) if not rec.poses.get(r)]
    if missing:
        raise BagError('%s: no %s. Fix: record them (run_scenario --bag-topics minimal records '
                       'what a replay needs)' % (path, ', '.join(missing)))
    return rec


def lives(states):
    """[(first, last) stamp] of each run of a controller: its states split where they stop
    for longer than LIFE_GAP (killed, then launched again)."""
    out = []
    for s in states:
        if out and s[0] - out[-1][1] <= LIFE_GAP:
            out[-1][1] = s[0]
        else:
            out.append([s[0], s[0]])
    return [tuple(x) for x in out]


@dataclass
class Tick:
    t: float
    cmd: Tuple[float, float]
    role: int
    epoch: int


def replay_controller(rec, scn, robot, factory=RobotController):
    """The replayed ticks of ``robot`` (scenario ``scn``), one list of ``Tick`` per life.

    ``factory`` builds the controller core (RobotController's signature): a test passes a
    changed one to see the replay fail."""
    profile = get_profile(scn.profile)
    pose_timeout = float(scn.controller.get('pose_timeout', 0.5))
    by_epoch = {}
    for tb in rec.tables:
        by_epoch.setdefault(tb.epoch, tb)
    acted = {s[0]: s[2] for s in rec.states[robot]}
    driver = {}                                 # stamp -> (level, reason) from heartbeats
    for t, r, role, epoch, health, reason in rec.beats:
        if r == robot:
            acted.setdefault(t, epoch)          # (a tick whose state rosbag lost)
            if health == health_mod.NO_DRIVER:
                driver[t] = (health_mod.DIAG_ERROR, reason)
            else:
                driver.setdefault(t, (health_mod.DIAG_OK, ''))
    others = sorted((p[0], r, p[1], p[2]) for r, ps in rec.poses.items() if r != robot
                    for p in ps)
    out = []
    own = [p[0] for p in rec.poses[robot]]
    for first, last in lives(rec.states[robot]):
        core = factory(robot, scn, profile, pose_timeout, False, None)
        k = bisect.bisect_left(own, first - EPS)
        heard_from = own[k - 1] + EPS if k > 0 else -math.inf    # started after this tick
        i_o = bisect.bisect_right([o[0] for o in others], heard_from)
        i_l = bisect.bisect_right([ls[0] for ls in rec.leader], heard_from)
        epoch = None
        ticks = []
        for t, x, y, th in rec.poses[robot]:
            if t < first - EPS or t > last + EPS:
                continue
            while i_o < len(others) and others[i_o][0] <= t + EPS:
                o = others[i_o]
                core.on_other_pose(o[1], o[2], o[3], o[0])
                i_o += 1
            while i_l < len(rec.leader) and rec.leader[i_l][0] <= t + EPS:
                ls = rec.leader[i_l]
                core.on_leader_state(ls[1], ls[0], ls[2])
                i_l += 1
            if t not in driver:
                raise BagError('%s: no heartbeat of its tick at t = %.3f s in the bag (rosbag lost '
                               'it). Fix: record again, slower (run_scenario --speedup 2)'
                               % (robot, t))
            core.on_driver_status(t, *driver[t])
            e = acted.get(t, epoch)
            if e is not None and e != epoch and e in by_epoch:
                core.on_roles(by_epoch[e])
            epoch = e
            tick = core.on_pose(t, (x, y, th))
            ticks.append(Tick(t, tuple(tick.cmd), tick.role, tick.epoch))
        out.append(ticks)
    return out


def compare_states(rec, robot, ticks, tol):
    """Recorded controller states of ``robot`` that the replay (``replay_controller``) does not
    reproduce within ``tol`` (role, epoch exactly; v, w within tol): [(t, recorded, replayed)];
    and the count compared."""
    replayed = {k.t: k for life in ticks for k in life}
    bad, n = [], 0
    for t, role, epoch, v, w in rec.states[robot]:
        k = replayed.get(t)
        n += 1
        if (k is None or k.role != role or k.epoch != epoch or abs(k.cmd[0] - v) > tol
                or abs(k.cmd[1] - w) > tol):
            bad.append((t, (role, epoch, v, w), None if k is None else (k.role, k.epoch) + k.cmd))
    return bad, n


def compare_cmd_vel(rec, robot, ticks, tol):
    """Match the recorded ``mobile_base/cmd_vel`` of ``robot`` to the replayed commands (see
    the module docstring). Returns (unmatched [(bag time, v, w)], matched, stops)."""
    flat = [k for life in ticks for k in life]
    i, matched, stops, bad = 0, 0, 0, []
    for t_bag, v, w in rec.cmds.get(robot, []):
        j = next((j for j in range(i, len(flat)) if abs(flat[j].cmd[0] - v) <= tol
                  and abs(flat[j].cmd[1] - w) <= tol), None)
        if j is not None:
            matched, i = matched + 1, j + 1
        elif (v, w) == STOP:
            stops += 1
        else:
            bad.append((t_bag, v, w))
    return bad, matched, stops


def replay_role_manager(rec, scn, factory=RoleManager):
    """The role tables a ``RoleManager`` (``factory``, its signature) makes from the recorded
    heartbeats: [Table], stamped with the poll time that made each.

    In ideal localization the node decides at each tick (``/team/poses``, whose stamps are the
    recorded poses'), from the heartbeats stamped before it, and, while simulated time is held
    (the start and the runner's events: ``held``), polls at the held instant with every
    heartbeat stamped up to it. Otherwise (camera) it polls its clock: at every multiple of the
    clock period and at every heartbeat stamp, with the heartbeats stamped up to then."""
    rm = scn.role_manager
    core = factory(scn.n_roles, scn.robots, scn.mode,
                   failure_timeout=float(rm.get('failure_timeout', 0.15)), wall_grace=0.0,
                   rotate_period=rotation_period(scn.rotate_period, scn.trajectory.get('period')))
    stamps = [b[0] for b in rec.beats]
    t_end = max(stamps)
    if scn.localization == 'ideal':
        ticks = {p[0] for ps in rec.poses.values() for p in ps}
        held = {0.0} | {e.t for e in scn.events}
        # time held at an instant: first the tick's decision, then the polls while held
        polls = [(t, tick) for t, _, tick in sorted([(t, 0, True) for t in ticks]
                                                    + [(t, 1, False) for t in held])]
    else:
        period = float(scn.sim.get('clock_period', CLOCK_PERIOD))
        polls = sorted((t, False) for t in {round(k * period, 9) for k in range(
            int(math.floor(t_end / period)) + 2)} | set(stamps))
    out, i = [], 0
    for now, tick in polls:
        j = bisect.bisect_right(stamps, now + EPS)
        for t, r, role, epoch, health, _ in rec.beats[i:j]:
            core.detector.heartbeat(r, t, role, epoch, health, 0.0)
        i = j
        if core.started:
            made = [tb for tb, _ in core.update(now, 1.0, tick)]
        else:
            core.listen(now)
            made = [core.start(now)[0]] if core.should_start(now) else []
        out += [Table(now, tb.epoch, tuple(tb.slots), tuple(tb.standby), tb.mode) for tb in made]
    return out


def stamps_recorded(rec, tables, robots):
    """For each of ``tables`` (the recorded ones, in order): whether the bag holds what its
    stamp was decided from, so that a replay can reproduce the stamp. The start: a fresh
    heartbeat (no role, epoch 0) of every one of ``robots`` up to it. A later table that takes
    robots in (a relaunch, decided while time is held): a heartbeat of each of them stamped
    after the table before and up to this one; a relaunched node sends its first heartbeats
    before rosbag has linked to it, so a bag may lack them. Other tables: True."""
    out = []
    for k, tb in enumerate(tables):
        if k == 0:
            fresh = {b[1] for b in rec.beats if b[0] <= tb.stamp + EPS and b[2] < 0 and b[3] == 0}
            out.append(set(robots) <= fresh)
            continue
        prev = tables[k - 1]
        added = (set(tb.slots) | set(tb.standby)) - (set(prev.slots) | set(prev.standby)) - {''}
        heard = {b[1] for b in rec.beats if prev.stamp + EPS < b[0] <= tb.stamp + EPS}
        out.append(added <= heard)
    return out


def recorded_tables(rec):
    """The recorded tables, each epoch once (a latched table is recorded again by a late
    subscriber)."""
    seen, out = set(), []
    for tb in sorted(rec.tables, key=lambda tb: (tb.epoch, tb.stamp)):
        if tb.epoch not in seen:
            seen.add(tb.epoch)
            out.append(tb)
    return out
