"""A controller's health for its heartbeat: the pose watchdog and the driver watchdog.

What the controller reports on ``/team/heartbeat`` (INTERFACE.md: ``health`` is one of OK,
NO_POSE, NO_DRIVER, STOPPED, with a human-readable ``reason``); anything but OK makes it stop
the robot, and the role manager takes the role of a robot that reports anything but OK:

* NO_POSE: no pose for longer than the pose timeout (simulated s), counted from the last
  pose's stamp, or, before the first pose, from the first time seen. Time 0 may only mean that
  /clock has not arrived yet, so the count starts again at the first time > 0, and again when
  time goes back past that start (a robot started while simulated time is held at t > 0 first
  sees t = 0, then t). Once reported it holds until a pose arrives.
* NO_DRIVER: the robot's ``driver/status`` (diagnostic_msgs/DiagnosticStatus from its e-puck2
  driver, or from the simulator, always OK) is ERROR or STALE, or has been silent for longer
  than the pose timeout after it was heard once. Before it is ever heard it is not required:
  a team without drivers runs as before. A status heard while time is still 0 counts as heard
  at the first time > 0, for the same reason as above; after time went back, one heard later
  in the old time counts as fresh (like a pose stamped then) until time passes it again.
  Silence counts in ROS time and, when a wall clock is given (the node's), in wall time too:
  the status arrives on its own connection, outside the simulator's lockstep, so on a loaded
  computer running faster than real time its messages may be read late in simulated time
  without the driver having stopped; then (ROS time running faster than wall time) the silence
  must last FAST_WALL_SILENCE wall seconds (fast: over the silence, or over the run so far, so
  that a stall of simulated time does not hide the pace). On real robots (wall time) the two
  are the same.
* Both at once: NO_DRIVER is reported (with a dead driver the robot cannot move whatever
  localization says, and the driver's message is the more useful reason).

Pure (no rospy, no message import): times are floats [s] of ROS time.
"""

# A status read late is not a silent driver: while simulated time runs faster than real time
# (ROS time over wall time above FAST_RATIO) the status must also be silent for this much wall
# time; two controllers on two loaded cores (three team runs at once) read theirs 0.5 s late,
# and the role manager took both their roles (a false failure). On real robots (ROS time is wall
# time) the pose timeout alone counts.
FAST_RATIO = 1.5
FAST_WALL_SILENCE = 2.0    # [s]

# formation_control/Heartbeat health constants
OK = 0
NO_POSE = 1
NO_DRIVER = 2
STOPPED = 3
NAMES = {OK: 'OK', NO_POSE: 'NO_POSE', NO_DRIVER: 'NO_DRIVER', STOPPED: 'STOPPED'}

# diagnostic_msgs/DiagnosticStatus levels
DIAG_OK = 0
DIAG_WARN = 1
DIAG_ERROR = 2
DIAG_STALE = 3
DIAG_NAMES = {DIAG_OK: 'OK', DIAG_WARN: 'WARN', DIAG_ERROR: 'ERROR', DIAG_STALE: 'STALE'}


class PoseWatchdog:
    """NO_POSE when no pose has come for longer than ``timeout`` [s]."""

    def __init__(self, timeout):
        self.timeout = float(timeout)
        self.last = None        # the last pose's stamp [s]
        self.t_start = None     # the first time seen: the first pose is due by then + timeout
        self.stale = False

    def on_pose(self, t):
        """A pose stamped t [s] arrived: fresh again."""
        self.last, self.stale = t, False

    def check(self, now):
        """True while the pose is stale at time ``now`` [s] (sticky until ``on_pose``)."""
        if (self.t_start is None or now < self.t_start
                or (self.t_start == 0.0 and now > 0.0)):
            self.t_start = now      # (t = 0 may only mean that /clock has not arrived yet)
        last = self.last if self.last is not None else self.t_start
        if now - last > self.timeout:
            self.stale = True
        return self.stale

    def reason(self):
        return 'pose older than %.2f s' % self.timeout


class DriverWatchdog:
    """NO_DRIVER when the driver's status is ERROR or STALE, or silent for longer than
    ``timeout`` [s] after it was heard once; fine before it is ever heard. ``wall_clock``: a
    callable giving wall time [s] (e.g. time.monotonic), or None to count ROS time only."""

    def __init__(self, timeout, wall_clock=None):
        self.timeout = float(timeout)
        self.wall_clock = wall_clock
        self.heard = None       # time [s] the last status arrived
        self.heard_wall = None  # wall time [s] it arrived
        self.origin = None      # (ROS, wall) time [s] at the first check with time running
        self.level = DIAG_OK
        self.message = ''

    def on_status(self, now, level, message=''):
        """A driver/status message arrived at time ``now`` [s]."""
        self.heard, self.level, self.message = now, int(level), message
        self.heard_wall = self.wall_clock() if self.wall_clock else None

    def silent(self, now):
        """Whether the status has been silent for longer than the timeout at ``now``: in ROS
        time, and in wall time when a wall clock is given; while ROS time runs faster than wall
        time (FAST_RATIO), for FAST_WALL_SILENCE wall seconds at least."""
        ros = now - self.heard
        if ros <= self.timeout:
            return False
        if self.wall_clock is None:
            return True
        wall_now = self.wall_clock()
        wall = wall_now - self.heard_wall
        allowed = max(self.timeout, FAST_WALL_SILENCE) if (
            ros > FAST_RATIO * wall or self._fast(now, wall_now)) else self.timeout
        return wall > allowed

    def _fast(self, now, wall_now):
        """Whether ROS time has run faster than wall time (FAST_RATIO) since it first ran: a
        stall of simulated time (the lockstep waiting for a slow or killed controller) makes
        one silence look like real time; the whole run's pace does not."""
        return self.origin is not None and \
            now - self.origin[0] > FAST_RATIO * (wall_now - self.origin[1])

    def check(self, now):
        """The NO_DRIVER reason at time ``now`` [s], or '' while the driver is fine."""
        if self.origin is None and now > 0.0 and self.wall_clock is not None:
            self.origin = (now, self.wall_clock())
        if self.heard is None:
            return ''
        if self.heard == 0.0 and now > 0.0:
            self.heard = now        # heard before /clock arrived: count from the first time
        if self.level in (DIAG_ERROR, DIAG_STALE):
            return 'driver %s%s' % (DIAG_NAMES[self.level],
                                    ': ' + self.message if self.message else '')
        if self.silent(now):
            return 'driver/status silent for more than %.2f s' % self.timeout
        return ''


class Health:
    """Both watchdogs; ``check`` gives the heartbeat's (health, reason).

    Parameters
    ----------
    pose_timeout : float
        [s] of simulated time without a pose before NO_POSE; also the driver/status silence
        allowed once it was heard (INTERFACE.md).
    wall_clock : callable or None
        wall time [s] for the driver watchdog (see ``DriverWatchdog``).
    """

    def __init__(self, pose_timeout, wall_clock=None):
        self.pose = PoseWatchdog(pose_timeout)
        self.driver = DriverWatchdog(pose_timeout, wall_clock)

    def on_pose(self, t):
        self.pose.on_pose(t)

    def on_driver_status(self, now, level, message=''):
        self.driver.on_status(now, level, message)

    def check(self, now):
        """(health, reason) at time ``now`` [s]: NO_DRIVER before NO_POSE; OK with reason
        'waiting for the first pose' until one came."""
        driver = self.driver.check(now)
        stale = self.pose.check(now)
        if driver:
            return NO_DRIVER, driver
        if stale:
            return NO_POSE, self.pose.reason()
        return OK, ('' if self.pose.last is not None else 'waiting for the first pose')
