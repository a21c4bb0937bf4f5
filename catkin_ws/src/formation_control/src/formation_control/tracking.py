"""Trajectory-tracking controller for a unicycle (thesis section 3.2, eq. 3.3 - 3.5, 3.12).

The nonlinear controller of De Luca, Oriolo & Vendittelli (2001), "Control of wheeled mobile
robots: an experimental overview", used by the thesis for the leader (eq. 3.5) and the
followers (eq. 3.12):

    [ex, ey, eth] = R(th)^T [xr - x, yr - y, thr - th]          (eq. 3.3), eth wrapped
    v = vr cos(eth) + kx ex                                        (eq. 3.4 / 3.12)
    w = wr + ky ey sinc(eth) + kth eth
    a = sqrt(wr^2 + b vr^2),  kx = kth = 2 eps a,  ky = b vr

Corrections to the printed thesis:

* eq. 3.5 prints a = sqrt(vr^2 + b wr^2) and eq. 3.12 prints sqrt(wd^2 + b vd^2); the
  controller's own gain is sqrt(wr^2 + b vr^2), used here for leader and followers alike.
* the thesis writes ky = b |vr|; ky = b vr is used: the same for forward motion, and it keeps
  reverse motion (vr < 0) stable.

Convergence needs persistent excitation (vr or wr not tending to zero). When the reference
stops (|vr| and |wr| both below a small threshold) the controller holds position: it returns
a zero command (v, w) = (0, 0) rather than chasing a residual error with vanishing gains.
"""
import math

from .angles import wrap_angle
from .kinematics import sinc
from .trajectories import Reference  # noqa: F401  (re-exported for callers of the controller)

STOP_V = 1e-6           # [m/s] |vr| below this counts as stopped
STOP_W = 1e-6           # [rad/s] |wr| below this counts as stopped


def tracking_errors(pose, ref_pose):
    """Tracking error in the robot frame (eq. 3.3).

    Parameters
    ----------
    pose : (float, float, float)
        Robot pose (x [m], y [m], theta [rad]).
    ref_pose : (float, float, float)
        Reference pose (xr [m], yr [m], thr [rad]).

    Returns
    -------
    (ex, ey, eth) : (float, float, float)
        ex along the robot's heading [m], ey to its left [m], eth = thr - th wrapped to
        (-pi, pi] [rad].
    """
    x, y, th = pose
    xr, yr, thr = ref_pose
    dx, dy = xr - x, yr - y
    c, s = math.cos(th), math.sin(th)
    return (c * dx + s * dy, -s * dx + c * dy, wrap_angle(thr - th))


class TrackingController:
    """Nonlinear tracking controller of eq. 3.12 with the corrected gains.

    Parameters
    ----------
    eps : float
        Damping-like coefficient (> 0). Thesis: 0.9 (simulations and experiments).
    b : float
        Gain coefficient [1/m^2] (> 0), so that b vr^2 has the units of wr^2. Thesis: 2
        (simulations), 10 (experiments).
    stop_v : float
        |vr| [m/s] below which (together with |wr| < stop_w) the reference counts as stopped.
    stop_w : float
        |wr| [rad/s] threshold for the same test.

    Raises
    ------
    ValueError
        If eps or b is not a finite positive number, or a threshold is negative.
    """

    def __init__(self, eps=0.9, b=2.0, stop_v=STOP_V, stop_w=STOP_W):
        for name, val in (('eps', eps), ('b', b)):
            if not (isinstance(val, (int, float)) and math.isfinite(val) and val > 0.0):
                raise ValueError('TrackingController: %s must be a finite number > 0, got %r'
                                 % (name, val))
        if stop_v < 0.0 or stop_w < 0.0:
            raise ValueError('TrackingController: stop_v and stop_w must be >= 0')
        self.eps = float(eps)
        self.b = float(b)
        self.stop_v = float(stop_v)
        self.stop_w = float(stop_w)

    def gains(self, vr, wr):
        """(kx, ky, kth) for the reference velocities (vr [m/s], wr [rad/s]) (eq. 3.12)."""
        a = math.sqrt(wr * wr + self.b * vr * vr)
        k = 2.0 * self.eps * a
        return k, self.b * vr, k

    def is_stopped(self, ref):
        """True when the reference has no persistent excitation (vr ~ 0 and wr ~ 0)."""
        return abs(ref.v) < self.stop_v and abs(ref.w) < self.stop_w

    def step(self, pose, ref):
        """One control tick.

        Parameters
        ----------
        pose : (float, float, float)
            Robot pose (x [m], y [m], theta [rad]).
        ref : Reference
            Reference posture and velocities (only x, y, theta, v, w are used).

        Returns
        -------
        v : float
            Linear velocity command [m/s].
        w : float
            Angular velocity command [rad/s].
        errors : (float, float, float)
            (ex [m], ey [m], eth [rad]) of eq. 3.3.

        Notes
        -----
        When the reference is stopped (see ``is_stopped``) the command is (0, 0): the robot
        holds its position; the errors are still returned.
        """
        ex, ey, eth = tracking_errors(pose, (ref.x, ref.y, ref.theta))
        if self.is_stopped(ref):
            return 0.0, 0.0, (ex, ey, eth)
        vr, wr = ref.v, ref.w
        kx, ky, kth = self.gains(vr, wr)
        v = vr * math.cos(eth) + kx * ex
        w = wr + ky * ey * sinc(eth) + kth * eth
        return v, w, (ex, ey, eth)
