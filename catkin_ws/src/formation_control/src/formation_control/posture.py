"""Leader-follower desired posture (thesis section 3.3, eq. 3.6 - 3.11) and leader filter.

Follower i keeps the offset (l, phi) from the leader's pose (xl, yl, thl):

    xd = xl + l cos(phi + thl)                                    (eq. 3.6)
    yd = yl + l sin(phi + thl)                                    (eq. 3.7)
    thd = atan2(yd', xd') + k pi,  k = 1 for reverse              (eq. 3.8)
    vd = +-sqrt(xd'^2 + yd'^2)                                    (eq. 3.10)
    wd = (xd' yd'' - yd' xd'') / (xd'^2 + yd'^2)                  (eq. 3.11, corrected)

Correction: eq. 3.11 prints "+" between the two products, a typo: the curvature formula has "-".
The derivatives are analytic, from the leader's unicycle model (eq. 3.2) with psi = phi + thl,
C = cos psi, S = sin psi, c = cos thl, s = sin thl:

    xd'   = vl c - l wl S                     yd'   = vl s + l wl C
    xd''  = vl' c - vl wl s - l wl' S - l wl^2 C
    yd''  = vl' s + vl wl c + l wl' C - l wl^2 S
    xd''' = -vl wl^2 c - (2 vl' wl + vl wl') s + l wl^3 S - 3 l wl wl' C
    yd''' = -vl wl^2 s + (2 vl' wl + vl wl') c - l wl^3 C - 3 l wl wl' S

The third derivatives (needed only for the rates vd', wd' of the desired posture) assume the
leader's vl' and wl' are constant over the instant: vl'' = wl'' = 0.

The follower then runs the tracking controller (eq. 3.12, ``tracking.py``) on the result.

The thesis's experiments show non-smooth generated trajectories (its Fig. 4.15) because the
leader's measured pose is noisy; :class:`LeaderStateFilter` produces the smooth leader state
(pose, v, w, v', w') from a model, not from raw finite differences of a noisy pose.
"""
import math
from dataclasses import dataclass

from .angles import wrap_angle
from .kinematics import cos_sin, integrate_unicycle
from .trajectories import Reference, reference_from_derivatives

DEGENERATE_SPEED = 1e-9     # [m/s] below this |(xd', yd')| the desired heading is undefined


@dataclass
class LeaderState:
    """The leader's (filtered) planar state, as published on ``/team/leader_state``.

    Attributes
    ----------
    x, y : float
        Position [m] in ``world``.
    theta : float
        Heading [rad].
    v, w : float
        Linear [m/s] and angular [rad/s] velocity.
    v_dot, w_dot : float
        Their rates [m/s^2], [rad/s^2].
    """
    x: float
    y: float
    theta: float
    v: float = 0.0
    w: float = 0.0
    v_dot: float = 0.0
    w_dot: float = 0.0


def slot_position(leader_pose, l, phi):
    """Slot position (xd [m], yd [m]) for offset (l [m], phi [rad]) from the leader's pose
    (xl, yl, thl) (eq. 3.6 - 3.7); floats, or arrays of leader poses."""
    xl, yl, thl = leader_pose
    c, s = cos_sin(phi + thl)
    return xl + l * c, yl + l * s


def slot_derivatives(leader, l, phi):
    """First three time derivatives of the slot position (see the module docstring).

    Parameters
    ----------
    leader : LeaderState
    l : float
        Distance [m] from the leader.
    phi : float
        Bearing [rad] from the leader's heading.

    Returns
    -------
    ((xd', yd'), (xd'', yd''), (xd''', yd''')) : [m/s], [m/s^2], [m/s^3]
        Assumes vl'' = wl'' = 0 for the third derivatives.
    """
    v, w, a, b = leader.v, leader.w, leader.v_dot, leader.w_dot
    c, s = math.cos(leader.theta), math.sin(leader.theta)
    C, S = math.cos(phi + leader.theta), math.sin(phi + leader.theta)
    d1 = (v * c - l * w * S, v * s + l * w * C)
    d2 = (a * c - v * w * s - l * b * S - l * w * w * C,
          a * s + v * w * c + l * b * C - l * w * w * S)
    k = 2.0 * a * w + v * b
    d3 = (-v * w * w * c - k * s + l * w ** 3 * S - 3.0 * l * w * b * C,
          -v * w * w * s + k * c - l * w ** 3 * C - 3.0 * l * w * b * S)
    return d1, d2, d3


def desired_posture(leader, l, phi, reverse=False):
    """Desired posture of the follower at slot (l, phi) (eq. 3.6 - 3.11, corrected).

    Parameters
    ----------
    leader : LeaderState
        Leader pose and velocities, including v_dot and w_dot (needed for the exact wd).
    l : float
        Distance [m] from the leader.
    phi : float
        Bearing [rad] from the leader's heading (CCW positive).
    reverse : bool
        k = 1 in eq. 3.8: drive the slot path backwards (thd + pi, vd < 0).

    Returns
    -------
    Reference
        (xd, yd, thd, vd, wd, vd', wd'). vd' and wd' use vl'' = wl'' = 0.

    Notes
    -----
    Degenerate case: when xd'^2 + yd'^2 ~ 0 (the leader stopped, or the slot is the
    instantaneous centre of rotation) the heading is undefined; the leader's heading is kept
    and vd = wd = vd' = wd' = 0 (the tracking controller then holds position).
    """
    xd, yd = slot_position((leader.x, leader.y, leader.theta), l, phi)
    d1, d2, d3 = slot_derivatives(leader, l, phi)
    if math.hypot(d1[0], d1[1]) < DEGENERATE_SPEED:
        return Reference(xd, yd, wrap_angle(leader.theta), 0.0, 0.0, 0.0, 0.0)
    return reference_from_derivatives(xd, yd, d1, d2, d3, reverse=reverse)


def _finite(name, val):
    if val is None or isinstance(val, bool) or not math.isfinite(float(val)):
        raise ValueError('LeaderStateFilter.update: %s must be a finite number, got %r'
                         % (name, val))
    return float(val)


class LeaderStateFilter:
    """Fixed-gain estimator of the leader's smooth state from noisy pose measurements.

    Model: constant-turn-rate unicycle, state (x, y, theta, v, w). Each update

    1. predicts the pose with the exact unicycle motion over dt, driven by the commanded
       (v_cmd, w_cmd) when given (plus a slowly estimated offset that absorbs saturation or
       slip), else by the estimated (v, w);
    2. corrects with two steady-state alpha-beta filters: the along-track position residual
       drives v, the heading residual drives w; the whole position residual corrects (x, y).
       Gains are the critically damped discrete design alpha = 1 - p^2, beta = (1 - p)^2 with
       double pole p = exp(-dt / tau), so a time constant tau [s] sets the bandwidth
       independently of the sampling rate;
    3. derives v_dot and w_dot from first-order low-pass-filtered differences of the *filtered*
       v and w (time constant ``tau_rate``), never from raw poses.

    Parameters
    ----------
    tau_pos : float
        Time constant [s] of the position / speed loop (default 1.0).
    tau_heading : float
        Time constant [s] of the heading / turn-rate loop (default 3.0). The turn-rate noise is
        about sigma_theta sqrt(dt / (4 tau^3)): 3e-4 rad/s at 30 Hz with 1 deg heading noise,
        1 % of the S4 leader's w = 2 pi / 180 s; the estimate settles in about 5 tau.
    tau_rate : float
        Time constant [s] of the low-pass filter on v_dot and w_dot (default 2.0). On the S4
        circle (30 Hz, 5 mm, 1 deg) the resulting wd of a follower slot is within about 2 %
        (std) of the true one.
    max_dt : float
        A gap longer than this [s] re-initialises the pose from the measurement, keeps v and w
        and zeroes the rates (default 1.0).
    reset_back : float
        Time going backwards by more than this [s] (a looping bag, a restarted clock) resets
        the filter; a sample with t <= the last t otherwise is ignored and the last state is
        returned (default 0.5).

    Notes
    -----
    Without commands the loops are type 2 (zero steady-state error at constant v and w), so a
    constant acceleration a makes v lag by 2 tau_pos a (and w by 2 tau_heading w_dot); the
    commands, when given, remove this lag. With commands the offset states play the role of
    v and w: v = v_cmd + dv, w = w_cmd + dw. When commands appear or disappear, the offsets are
    re-based so that the estimate is continuous.
    """

    def __init__(self, tau_pos=1.0, tau_heading=3.0, tau_rate=2.0, max_dt=1.0, reset_back=0.5):
        for name, val in (('tau_pos', tau_pos), ('tau_heading', tau_heading),
                          ('tau_rate', tau_rate), ('max_dt', max_dt)):
            if not (math.isfinite(val) and val > 0.0):
                raise ValueError('LeaderStateFilter: %s must be > 0 [s], got %r' % (name, val))
        if not (math.isfinite(reset_back) and reset_back >= 0.0):
            raise ValueError('LeaderStateFilter: reset_back must be >= 0 [s], got %r'
                             % (reset_back,))
        self.tau_pos = float(tau_pos)
        self.tau_heading = float(tau_heading)
        self.tau_rate = float(tau_rate)
        self.max_dt = float(max_dt)
        self.reset_back = float(reset_back)
        self.reset()

    def reset(self):
        """Forget everything; the next update initialises the filter."""
        self._t = None
        self._state = None
        self._dv = 0.0          # [m/s] v offset (v itself without commands)
        self._dw = 0.0          # [rad/s] w offset
        self._has_cmd = False

    @property
    def initialised(self):
        """True once a first sample has been taken."""
        return self._state is not None

    @property
    def state(self):
        """The last estimate (LeaderState) or None before the first sample."""
        return self._state

    @staticmethod
    def _gains(dt, tau):
        p = math.exp(-dt / tau)
        return 1.0 - p * p, (1.0 - p) ** 2

    def _initialise(self, t, x, y, theta, v_cmd, w_cmd, v=0.0, w=0.0):
        self._t = t
        self._has_cmd = v_cmd is not None
        if self._has_cmd:
            v, w = v_cmd, w_cmd
        self._dv, self._dw = (0.0, 0.0) if self._has_cmd else (v, w)
        self._state = LeaderState(x, y, wrap_angle(theta), v, w, 0.0, 0.0)
        return self._state

    def update(self, t, x, y, theta, v_cmd=None, w_cmd=None):
        """Fold in one pose measurement.

        Parameters
        ----------
        t : float
            Measurement time [s].
        x, y, theta : float
            Measured pose [m], [m], [rad] (any winding; wrapped internally).
        v_cmd, w_cmd : float, optional
            The leader's commanded velocities [m/s], [rad/s] over the last interval; give both
            or neither.

        Returns
        -------
        LeaderState
            The filtered state at t (theta wrapped to (-pi, pi]).

        Raises
        ------
        ValueError
            A NaN or infinite input, or only one of v_cmd / w_cmd.
        """
        t, x, y, theta = (_finite(n, val) for n, val in
                          (('t', t), ('x', x), ('y', y), ('theta', theta)))
        if (v_cmd is None) != (w_cmd is None):
            raise ValueError('LeaderStateFilter.update: give both v_cmd and w_cmd, or neither')
        if v_cmd is not None:
            v_cmd, w_cmd = _finite('v_cmd', v_cmd), _finite('w_cmd', w_cmd)
        if self._state is None:
            return self._initialise(t, x, y, theta, v_cmd, w_cmd)
        dt = t - self._t
        if dt <= 0.0:
            if -dt > self.reset_back:
                self.reset()
                return self._initialise(t, x, y, theta, v_cmd, w_cmd)
            return self._state
        prev = self._state
        if dt > self.max_dt:
            return self._initialise(t, x, y, theta, v_cmd, w_cmd, prev.v, prev.w)

        # re-base the offsets when commands appear or disappear (continuous estimate)
        has_cmd = v_cmd is not None
        if has_cmd != self._has_cmd:
            self._dv = prev.v - (v_cmd if has_cmd else 0.0)
            self._dw = prev.w - (w_cmd if has_cmd else 0.0)
            self._has_cmd = has_cmd
        uv, uw = (v_cmd, w_cmd) if has_cmd else (0.0, 0.0)

        # 1. prediction, constant turn rate over dt
        v_p, w_p = uv + self._dv, uw + self._dw
        xp, yp, thp = integrate_unicycle(prev.x, prev.y, prev.theta, v_p, w_p, dt)

        # 2. correction: alpha-beta on the along-track position and on the heading
        a_p, b_p = self._gains(dt, self.tau_pos)
        a_h, b_h = self._gains(dt, self.tau_heading)
        rx, ry = x - xp, y - yp
        r_along = rx * math.cos(thp) + ry * math.sin(thp)
        r_th = wrap_angle(theta - thp)
        xe, ye = xp + a_p * rx, yp + a_p * ry
        the = wrap_angle(thp + a_h * r_th)
        self._dv += b_p * r_along / dt
        self._dw += b_h * r_th / dt
        v_e, w_e = uv + self._dv, uw + self._dw

        # 3. rates: low-pass-filtered differences of the filtered v and w
        g = 1.0 - math.exp(-dt / self.tau_rate)
        v_dot = prev.v_dot + g * ((v_e - prev.v) / dt - prev.v_dot)
        w_dot = prev.w_dot + g * ((w_e - prev.w) / dt - prev.w_dot)

        self._t = t
        self._state = LeaderState(xe, ye, the, v_e, w_e, v_dot, w_dot)
        return self._state
