"""The simulator's loop without ROS: the physics (``world.World``), the pose sensor, lockstep,
the team wait, pausing and the timetable of outputs, behind one lock so that commands, reports
and faults may come from other threads. Wall times are passed in.

Each ``step(wall)`` advances the physics one ``dt`` unless time is held (paused, waiting for the
team, or reaching the instant set by ``set_pause_at``), and says what is due at the new
simulated time t (a ``Tick``): ground truth and the driver status at their periods of simulated
time, the pose measurements released at t (with ``sync``, their active robots then owe an
answer), in camera mode the image due at t (the robots' poses, those whose localization is
dropped hidden: their tags are covered), and /clock, the only point where pacing sleeps. While time is held, /clock repeats
and the driver status goes on at a wall period, so that late subscribers hear both.
"""
import threading
from dataclasses import dataclass, field
from typing import List, Optional

from formation_sim.lockstep import Lockstep, TeamWait
from formation_sim.pacing import Pacer, Periodic, RealTimeFactor
from formation_sim.pose_sensor import PoseSample, PoseSensor
from formation_sim.world import ContactEvent

DRIVER_STATUS_PERIOD = 0.1   # [s] of simulated time, well within the controllers' 0.5 s timeout
HELD_STATUS_PERIOD = 0.2     # [s wall] the driver status while time is held
WAKE = 0.005                 # [s wall] lockstep rechecks timeouts and links at least this often


@dataclass
class Tick:
    """What one pass of the simulator's loop brings out at simulated time ``t`` [s]."""
    t: float
    held: bool = False             # time is held: no step (then wait a little)
    paused_at: bool = False        # held from now on: the pause_at instant is reached
    team_missing: Optional[List[str]] = None   # the team wait ended now: robots never heard
    stats: bool = False            # the statistics changed (contacts, pause, real-time factor)
    contacts: List[ContactEvent] = field(default_factory=list)   # contacts that began
    ground_truth: bool = False     # ground truth is due
    driver_status: bool = False    # the driver status is due
    poses: List[PoseSample] = field(default_factory=list)        # measurements released now
    team: bool = False             # a tick of /team/poses (ideal localization: poses due now)
    epoch: int = -1                # ... and the role epoch that goes with it (lockstep.on_tick)
    frame: Optional[list] = None   # camera mode, an image is due: [(robot index, x, y, theta)]
    clock: bool = True             # /clock is due (then pace)


class Simulator:
    """The simulator of configuration ``cfg`` (sim_config.SimConfig), created at wall time
    ``wall`` [s]. ``alive(name)``: whether a robot's controller (or, for lockstep.MANAGER, the
    role manager) is linked to the simulator; None: unknown (lockstep then gives up whoever is
    late after ``cfg.sync_timeout``)."""

    def __init__(self, cfg, wall, alive=None):
        self.cfg = cfg
        self.alive = alive
        self.world = cfg.make_world()
        self.sensor = PoseSensor(cfg.robots, cfg.pose_noise_xy, cfg.pose_noise_theta,
                                 cfg.pose_latency, cfg.pose_dropout, cfg.seed)
        self.lockstep = Lockstep(cfg.sync, cfg.sync_timeout)
        self.pacer = Pacer(cfg.speedup)
        self.rtf = RealTimeFactor()
        self.lock = threading.Lock()
        self.answered = threading.Condition(self.lock)   # notified by every answer and report
        self.paused, self.pause_at = cfg.start_paused, None
        self.team_wait = None
        if cfg.wait_for_team > 0 and not self.paused:
            self.paused = True
            self.team_wait = TeamWait(cfg.robots, wall + cfg.wait_for_team)
        self._held_status_wall = wall
        self._due = [Periodic(p) for p in (cfg.ground_truth_period, DRIVER_STATUS_PERIOD,
                                           cfg.pose_period)]
        # clock_period 0: /clock only with a pass's outputs (nothing observes the steps between)
        self._clock_due = Periodic(cfg.clock_period) if cfg.clock_period > 0 else None
        self._frame_due = Periodic(1.0 / cfg.camera.rate) if cfg.camera is not None else None

    # -- inputs, from any thread --------------------------------------------------------
    def command(self, robot, v, w, answer=True):
        """A command of ``robot``; returns the world's error string for a refused one.
        ``answer``: it answers the last poses (lockstep); False for one that does not (in hil,
        a driver's watchdog stop after its controller died)."""
        with self.lock:
            if answer:
                self.lockstep.on_command(robot)
                self.answered.notify_all()
            return self.world.set_command(robot, v, w)

    def localized(self, stamp, robots):
        """The localization's report on the image of ``stamp`` [s]: poses of ``robots`` went out."""
        with self.lock:
            self.lockstep.on_localized(stamp, robots)
            self.answered.notify_all()

    def heard(self, robots, stamps, tick=-1.0, epoch=-1):
        """A role manager report (``Lockstep.on_heard``)."""
        with self.lock:
            self.lockstep.on_heard(robots, stamps, tick, epoch)
            self.answered.notify_all()

    def team_beat(self, robot):
        """A heartbeat of ``robot`` (the team wait)."""
        with self.lock:
            if self.team_wait is not None:
                self.team_wait.heard(robot)

    def set_paused(self, paused):
        """Hold (True) or run simulated time; pacing starts afresh from the next step."""
        with self.lock:
            self.paused = paused
            self.pacer.hold()

    def set_pause_at(self, t):
        """Hold time when simulated time reaches ``t`` [s] (within half a step)."""
        with self.lock:
            self.pause_at = t

    def unknown(self, robot):
        """An error message when ``robot`` is not simulated, else None."""
        if robot in self.world.index:
            return None
        return 'unknown robot %r; known: %s' % (robot, ' '.join(self.cfg.robots))

    def freeze(self, robot, enable):
        """The freeze fault: while enabled, ``robot`` does not move whatever it commands."""
        with self.lock:
            self.world.set_frozen(robot, enable)

    def drop_localization(self, robot, enable, duration):
        """The drop_localization fault from now for ``duration`` [s] (<= 0: until ended with
        enable False). Returns the end time [s] (-inf when ended)."""
        with self.lock:
            if enable:
                return self.sensor.drop(robot, self.world.t, duration)
            self.sensor.restore(robot)
            return self.sensor.dropped_until[robot]

    # -- lockstep -----------------------------------------------------------------------
    def wait_for_answers(self, clock, sleep=None, stop=lambda: False, poll=0.0002, until=None):
        """Hold until the answers to the last poses and the role manager's report are in, or
        ``cfg.sync_timeout`` passed on ``clock()`` [s wall] and who is late is gone (``alive``),
        or ``stop()``. Waits on the inputs (each answer and report wakes it, WAKE s at most),
        or with ``sleep`` polls every ``poll`` s. Returns (robots no longer waited for,
        whether the role manager is no longer waited for); None when answers are still owed
        at wall time ``until`` (the wait goes on at the next call)."""
        with self.lock:
            while not stop() and self.lockstep.waiting(clock(), self.alive):
                if until is not None and clock() >= until:
                    return None
                if sleep is None:
                    self.answered.wait(WAKE)
                else:
                    self.lock.release()
                    try:
                        sleep(poll)
                    finally:
                        self.lock.acquire()
            return self.lockstep.end_wait()

    def blocked(self):
        """Whether time must wait for answers (lockstep)."""
        if not self.lockstep.enabled:   # the common case, asked at every step: no lock
            return False
        with self.lock:
            return self.lockstep.blocked()

    # -- the loop -----------------------------------------------------------------------
    def step(self, wall):
        """One pass at wall time ``wall`` [s]: a physics step and what is then due, or, while
        time is held, /clock again and the driver status every HELD_STATUS_PERIOD wall s."""
        tick = Tick(self.world.t, stats=self.rtf.update(wall, self.world.t))
        with self.lock:
            if self.team_wait is not None:
                tick.team_missing = self.team_wait.over(wall)
                if tick.team_missing is not None:   # the team is up, or some never came
                    self.paused = False
                    self.pacer.hold()
            if self.pause_at is not None and self.world.t + 0.5 * self.cfg.dt >= self.pause_at:
                self.paused, self.pause_at, tick.paused_at = True, None, True
                self.pacer.hold()
            tick.stats = tick.stats or tick.paused_at or tick.team_missing is not None
            if self.paused:
                tick.held = True
                if wall - self._held_status_wall >= HELD_STATUS_PERIOD:
                    self._held_status_wall, tick.driver_status = wall, self.cfg.driver_status
                return tick
            self.pacer.run(wall, self.world.t)
            tick.contacts = self.world.step()
        tick.t = t = self.world.t
        tick.ground_truth, status, sample = (d.due(t) for d in self._due)
        tick.driver_status = status and self.cfg.driver_status
        tick.stats = tick.stats or bool(tick.contacts)
        if self.cfg.ideal:
            if sample:
                self.sensor.sample(t, self.world.pose)
            tick.poses = self.sensor.release(t)
        if self._frame_due is not None and self._frame_due.due(t):
            with self.lock:   # noted before the image goes out, so an answer cannot come first
                tick.frame = [(i, float(p[0]), float(p[1]), float(p[2]))
                              for i, (name, p) in enumerate(zip(self.cfg.robots, self.world.pose))
                              if not t < self.sensor.dropped_until[name]]
                self.lockstep.on_frame(t, self.cfg.robots, lambda r: self.alive(r)
                                       if self.alive else None)
        tick.team = self.cfg.ideal and (sample or bool(tick.poses))
        if tick.team:
            with self.lock:   # noted before the poses go out, so an answer cannot come first
                for s in tick.poses:
                    self.lockstep.on_poses(s.robot, s.stamp,
                                           self.alive(s.robot) if self.alive else None)
                tick.epoch = self.lockstep.on_tick(t, [s.robot for s in tick.poses])
        tick.clock = self._clock_due.due(t) if self._clock_due is not None else bool(
            tick.ground_truth or status or tick.poses or tick.contacts or tick.frame is not None)
        return tick

    def delay(self, t, wall):
        """Wall seconds to sleep at wall time ``wall`` before publishing simulated time ``t``."""
        return self.pacer.delay(t, wall)
