"""The transitional reference of a new leader (issue 14; not in the thesis).

Why: a robot that takes over the lead from a failed leader takes over the global reference
``trajectory.sample(t)`` (thesis section 3.3), and the failed leader stands on it: the new
leader's desired point is inside the failed robot, so it orbits it (limit cycle) until the
reference has moved on by a few robot radii, 6 s on the E4 circle, while the followers chase a
leader that is going round an obstacle.

Instead the new leader follows the reference shifted ahead in time, from the first point of the
path that is clear of every failed robot, and slowed down so that the reference catches up:

    tau(t) = t + s0 g(u),   u = (t - t0) / T,   g(u) = (1 + cos(pi u)) / 2 on [0, 1], 0 after

s0 is the least shift (steps of ``SHIFT_STEP``) with the reference point at least ``clearance``
from each failed robot at the takeover t0. g goes from 1 to 0 with zero slope at both ends, so
the transitional reference starts at the clear point with the reference's own speed, slows to
tau' = 1 - pi s0 / (2 T) = RATE_MIN halfway and merges with the reference at t0 + T with its
speed and acceleration: there is no step for the followers, whose slots are built from the
leader's posture, to follow. Its rates follow from the chain rule:

    v = tau' vr(tau),  w = tau' wr(tau),
    v_dot = tau'' vr(tau) + tau'^2 vr_dot(tau),  w_dot = tau'' wr(tau) + tau'^2 wr_dot(tau).
"""
import math

from .trajectories import Reference

SHIFT_STEP = 0.05    # [s] the search step of the shift s0
SHIFT_MAX = 60.0     # [s] no clear point within this: the reference as it is
RATE_MIN = 0.5       # tau' at its least: the transitional reference never runs slower


class LeadTransition:
    """The reference of a robot that took over the lead at ``t0`` (``sample`` as a
    trajectory's), for a trajectory with ``sample(t) -> Reference``; ``blocking``: (x, y) of the
    failed robots; ``clearance`` [m]: how far from each the transitional reference starts."""

    def __init__(self, trajectory, t0, blocking, clearance):
        self.trajectory, self.t0 = trajectory, float(t0)
        self.shift = clear_shift(trajectory, t0, blocking, clearance)
        self.duration = math.pi * self.shift / (2.0 * (1.0 - RATE_MIN))

    @property
    def active(self):
        return self.shift > 0.0

    def done(self, t):
        return t >= self.t0 + self.duration

    def sample(self, t):
        if self.done(t) or t < self.t0:
            return self.trajectory.sample(t)
        u = (t - self.t0) / self.duration
        c = math.pi / self.duration
        tau = t + self.shift * 0.5 * (1.0 + math.cos(math.pi * u))
        rate = 1.0 - self.shift * 0.5 * c * math.sin(math.pi * u)
        rate_dot = -self.shift * 0.5 * c * c * math.cos(math.pi * u)
        r = self.trajectory.sample(tau)
        return Reference(r.x, r.y, r.theta, rate * r.v, rate * r.w,
                         rate_dot * r.v + rate * rate * r.v_dot,
                         rate_dot * r.w + rate * rate * r.w_dot)


def clear_shift(trajectory, t0, blocking, clearance):
    """The least s >= 0 (a multiple of SHIFT_STEP) with ``trajectory.position(t0 + s)`` at least
    ``clearance`` from every (x, y) of ``blocking``; 0 when none is within SHIFT_MAX."""
    if not blocking:
        return 0.0
    n = int(round(SHIFT_MAX / SHIFT_STEP))
    for i in range(n + 1):
        x, y = trajectory.position(t0 + i * SHIFT_STEP)
        if all(math.hypot(x - bx, y - by) >= clearance for bx, by in blocking):
            return i * SHIFT_STEP
    return 0.0
