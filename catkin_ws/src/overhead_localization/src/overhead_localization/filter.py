"""A per-robot planar pose filter: constant velocity in x, y and theta, outlier gating that
still accepts a jump that persists, and a stale flag (no ROS, no clock).

Reference overhead_localization.md section 8.5: a constant-velocity Kalman filter per axis on
(x, y, theta), theta kept unwrapped inside and its innovation wrapped (atan2(sin, cos)); a
measurement farther from the prediction than the robot's top speed times the elapsed time plus
a noise margin is an outlier; a jump confirmed by a few consistent measurements is accepted;
a robot without an accepted measurement for ``stale_after`` is stale.

Each axis is the discrete white-noise-acceleration model (Bar-Shalom, "Estimation with
Applications to Tracking and Navigation", 6.3.3): state (p, v), F = [[1, dt], [0, 1]],
Q = a^2 [[dt^4/4, dt^3/2], [dt^3/2, dt^2]] for an acceleration of std a held over dt,
measurement of p with variance r. The axes are independent (a 2-state filter each, in plain
floats: numpy's call overhead would cost more than the arithmetic for 2 x 2 matrices).

Time is a float argument [s] (the image stamps), never a clock, so that replayed and
simulated images filter as live ones do.

Why these defaults: the measurements are far more precise than the motion is predictable
(plane-method position noise ~0.05 mm, heading ~0.02 deg on the issue's render, NOTES.md; an
e-puck2 reaches 0.13 m/s and turns at up to 4 rad/s), so the gains stay near 1: the filter
adds almost no lag and never smooths a turn into a delayed heading, while the velocity states
give v, w and a prediction for the search windows.
"""
import math
from dataclasses import dataclass

TWO_PI = 2.0 * math.pi


def _wrap(a):
    """a [rad] wrapped to [-pi, pi)."""
    return (a + math.pi) % TWO_PI - math.pi


@dataclass(frozen=True)
class FilterParams:
    """Parameters of PoseFilter (SI units, REP 103).

    sigma_position   [m]       measurement std of x and y
    sigma_heading    [rad]     measurement std of theta
    accel            [m/s^2]   std of the linear acceleration (process noise)
    angular_accel    [rad/s^2] std of the angular acceleration (process noise)
    max_speed        [m/s]     the robot's top speed (e-puck2: 0.13)
    max_turn_rate    [rad/s]   the robot's top turn rate (e-puck2: about 4)
    gate_position    [m]       noise margin of the position gate
    gate_heading     [rad]     noise margin of the heading gate
    confirm_jump     [count]   consecutive, mutually consistent gated-out measurements that
                               make the filter accept a jump (the robot was really moved)
    stale_after      [s]       without an accepted measurement for longer than this, the
                               robot is stale (no pose is output for it)

    The gate around the prediction is gate_position + 2 max_speed dt in position and
    gate_heading + 2 max_turn_rate dt in heading, dt being the time since the last accepted
    measurement: the prediction uses the estimated velocity, and the true one can differ from
    it by up to twice the top speed (a reversal).
    """
    sigma_position: float = 0.0005
    sigma_heading: float = math.radians(0.3)
    accel: float = 2.0
    angular_accel: float = 60.0
    max_speed: float = 0.13
    max_turn_rate: float = 4.0
    gate_position: float = 0.01
    gate_heading: float = math.radians(10.0)
    confirm_jump: int = 3
    stale_after: float = 0.5

    def __post_init__(self):
        for name in ('sigma_position', 'sigma_heading', 'accel', 'angular_accel', 'max_speed',
                     'max_turn_rate', 'gate_position', 'gate_heading', 'stale_after'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value) or value <= 0:
                raise ValueError('FilterParams.%s = %r: give a finite number > 0 (SI units: '
                                 'm, rad, s)' % (name, value))
        if isinstance(self.confirm_jump, bool) or not isinstance(self.confirm_jump, int) \
                or self.confirm_jump < 1:
            raise ValueError('FilterParams.confirm_jump = %r: give a whole number >= 1 of '
                             'measurements' % (self.confirm_jump,))


@dataclass(frozen=True)
class FilteredPose:
    """The filter's estimate at time t [s]: x, y [m], theta [rad, wrapped to [-pi, pi)],
    forward speed v [m/s] (the velocity along theta, negative when reversing), turn rate w
    [rad/s], world velocity vx, vy [m/s], age [s] since the last accepted measurement, and
    whether the robot is stale at t."""
    t: float
    x: float
    y: float
    theta: float
    v: float
    w: float
    vx: float
    vy: float
    age: float
    stale: bool


class _Axis:
    """One constant-velocity axis: state (p, v) and covariance [[pp, pv], [pv, vv]]."""
    __slots__ = ('p', 'v', 'pp', 'pv', 'vv')

    def __init__(self, p, r, vv):
        self.p, self.v = p, 0.0
        self.pp, self.pv, self.vv = r, 0.0, vv

    def predicted(self, dt, q):
        """(p, v, pp, pv, vv) after dt [s] with acceleration variance q."""
        dt2 = dt * dt
        return (self.p + self.v * dt, self.v,
                self.pp + 2.0 * dt * self.pv + dt2 * self.vv + q * dt2 * dt2 / 4.0,
                self.pv + dt * self.vv + q * dt2 * dt / 2.0,
                self.vv + q * dt2)

    def update(self, dt, q, innovation, r):
        """Predict over dt, then correct by the innovation (measurement minus the predicted
        p, which the caller computes so that theta's is wrapped) of variance r."""
        p, v, pp, pv, vv = self.predicted(dt, q)
        s = pp + r
        kp, kv = pp / s, pv / s
        self.p, self.v = p + kp * innovation, v + kv * innovation
        self.pp, self.pv, self.vv = (1.0 - kp) * pp, (1.0 - kp) * pv, vv - kv * pv


class PoseFilter:
    """One robot's planar pose filter (reference 8.5). Feed it measurements with update();
    read the estimate at any time with estimate(). It starts uninitialised: the first
    measurement initialises it (velocity zero), and so does the first one after it went
    stale (the robot may have been carried anywhere while unseen)."""

    def __init__(self, params=FilterParams()):
        self.params = params
        self.reset()

    def reset(self):
        """Forget the robot (e.g. after the stamps jumped back: a bag restarted)."""
        self._axes = None              # x, y, theta (unwrapped)
        self.t = None                  # [s] time of the last accepted measurement
        self._last_t = None            # [s] time of the last measurement of any kind
        self._pending = []             # gated-out measurements (t, x, y, theta) in a row

    @property
    def initialised(self):
        return self._axes is not None

    def is_stale(self, t):
        """True when uninitialised or when no measurement was accepted for more than
        stale_after [s] before t [s]."""
        return self.t is None or t - self.t > self.params.stale_after

    def _start(self, t, x, y, theta, vx=0.0, vy=0.0, w=0.0):
        p = self.params
        self._axes = (_Axis(float(x), p.sigma_position ** 2, p.max_speed ** 2),
                      _Axis(float(y), p.sigma_position ** 2, p.max_speed ** 2),
                      _Axis(_wrap(float(theta)), p.sigma_heading ** 2, p.max_turn_rate ** 2))
        for axis, v in zip(self._axes, (vx, vy, w)):
            axis.v = v
        self.t = float(t)
        self._pending = []

    def update(self, t, x, y, theta):
        """Filter a measured pose (x, y [m], theta [rad]) taken at t [s]. Returns (status,
        reason): status 'init' (first or after stale), 'accepted', 'jump' (a persistent jump
        accepted: the filter restarts there) or 'rejected' (an outlier, reason says how far
        from the prediction); reason is '' unless rejected. Raises ValueError when t is older
        than the previous measurement."""
        t = float(t)
        if not all(math.isfinite(v) for v in (t, x, y, theta)):
            raise ValueError('PoseFilter.update: t, x, y, theta must be finite numbers, got '
                             '%r' % ((t, x, y, theta),))
        if self._last_t is not None and t < self._last_t:
            raise ValueError('PoseFilter.update: the measurement at t = %.6f s is older than '
                             'the previous one (%.6f s); stamps must not go back: call reset() '
                             'after a time jump (e.g. a bag restarted)' % (t, self._last_t))
        self._last_t = t
        p = self.params
        if self.is_stale(t):
            self._start(t, x, y, theta)
            return 'init', ''
        dt = t - self.t
        ax, ay, ah = self._axes
        px, _, _, _, _ = ax.predicted(dt, p.accel ** 2)
        py, _, _, _, _ = ay.predicted(dt, p.accel ** 2)
        ph, _, _, _, _ = ah.predicted(dt, p.angular_accel ** 2)
        dx, dy, dh = x - px, y - py, _wrap(theta - ph)
        dist = math.hypot(dx, dy)
        gate_xy = p.gate_position + 2.0 * p.max_speed * dt
        gate_h = p.gate_heading + 2.0 * p.max_turn_rate * dt
        if dist <= gate_xy and abs(dh) <= gate_h:
            ax.update(dt, p.accel ** 2, dx, p.sigma_position ** 2)
            ay.update(dt, p.accel ** 2, dy, p.sigma_position ** 2)
            ah.update(dt, p.angular_accel ** 2, dh, p.sigma_heading ** 2)
            self.t = t
            self._pending = []
            return 'accepted', ''
        if self._consistent_with_pending(t, x, y, theta):
            self._pending.append((t, x, y, theta))
        else:
            self._pending = [(t, x, y, theta)]
        if len(self._pending) >= p.confirm_jump:
            # The robot was really moved: restart at the newest measurement, with the
            # velocity the confirming measurements show (zero for a single one).
            t0, x0, y0, h0 = self._pending[0]
            span = t - t0
            if span > 0:
                self._start(t, x, y, theta, (x - x0) / span, (y - y0) / span,
                            _wrap(theta - h0) / span)
            else:
                self._start(t, x, y, theta)
            return 'jump', ''
        return 'rejected', ('outlier: %.1f mm and %.1f deg from the prediction (gate %.1f mm, '
                            '%.1f deg)' % (dist * 1e3, math.degrees(abs(dh)), gate_xy * 1e3,
                                           math.degrees(gate_h)))

    def _consistent_with_pending(self, t, x, y, theta):
        """The measurement could follow the last gated-out one: within the noise margin plus
        the top speed (turn rate) times the time between them."""
        if not self._pending:
            return False
        p = self.params
        t0, x0, y0, h0 = self._pending[-1]
        dt = t - t0
        return (math.hypot(x - x0, y - y0) <= p.gate_position + p.max_speed * dt
                and abs(_wrap(theta - h0)) <= p.gate_heading + p.max_turn_rate * dt)

    def estimate(self, t):
        """The FilteredPose predicted at t [s] (the corrected state itself when t is the last
        accepted measurement's time), or None before the first measurement. A stale estimate
        is still returned, flagged: callers that publish must skip it."""
        if self._axes is None:
            return None
        p = self.params
        t = float(t)
        dt = t - self.t
        ax, ay, ah = self._axes
        x, vx = ax.p + ax.v * dt, ax.v
        y, vy = ay.p + ay.v * dt, ay.v
        theta, w = ah.p + ah.v * dt, ah.v
        c, s = math.cos(theta), math.sin(theta)
        return FilteredPose(t, x, y, _wrap(theta), vx * c + vy * s, w, vx, vy, dt,
                            dt > p.stale_after)
