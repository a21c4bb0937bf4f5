"""Unicycle kinematics (thesis eq. 3.2), integrated exactly over a step.

With constant (v, w) over a step dt the unicycle moves on a circular arc:
    th1 = th + w dt
    x1  = x + v dt sinc(w dt / 2) cos(th + w dt / 2)
    y1  = y + v dt sinc(w dt / 2) sin(th + w dt / 2)
which equals (v / w)(sin th1 - sin th), -(v / w)(cos th1 - cos th) for w != 0 and the straight
segment for w = 0, without the division (numerically safe near w = 0). No Euler error.
"""
import math

import numpy as np

from formation_control.angles import wrap_angle


def integrate_unicycle(x, y, th, v, w, dt):
    """Exact pose after ``dt`` [s] at constant (v [m/s], w [rad/s]); scalars or arrays.

    Returns (x1, y1, th1) with th1 wrapped to (-pi, pi].
    """
    if not any(isinstance(a, np.ndarray) for a in (x, y, th, v, w)):
        half = 0.5 * w * dt
        chord = v * dt * (math.sin(half) / half if half else 1.0)
        mid = th + half
        return x + chord * math.cos(mid), y + chord * math.sin(mid), wrap_angle(th + 2.0 * half)
    half = 0.5 * np.asarray(w, dtype=float) * dt
    # sin(h) / h, = 1 at h = 0 (no cancellation for small h: sin is accurate there)
    sinc = np.divide(np.sin(half), half, out=np.ones_like(half), where=half != 0.0)
    chord = v * dt * sinc
    mid = th + half
    return x + chord * np.cos(mid), y + chord * np.sin(mid), wrap_angle(th + 2.0 * half)


def saturate_wheels(right, left, limit):
    """Scale wheel speed arrays so that max(|right|, |left|) <= limit, keeping their ratio.

    Scaling both wheels of a robot by one factor keeps the curvature (thesis_model.md sec. 1).
    """
    peak = np.maximum(np.abs(right), np.abs(left))
    scale = np.where(peak > limit, limit / np.maximum(peak, 1e-12), 1.0)
    return right * scale, left * scale
