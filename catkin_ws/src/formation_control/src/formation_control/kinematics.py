"""Unicycle / differential-drive kinematics (thesis eq. 3.2): the one home of the model.

Differential drive with wheel rim speeds vR, vL [m/s] and axle length L [m]:
    v = (vR + vL) / 2,   w = (vR - vL) / L         and inversely   vR, vL = v +- w L / 2.

Wheel limits: a command is saturated by scaling both wheels by one factor, which keeps the path
curvature w / v (scaling one wheel alone would bend the path).

With constant (v, w) over a step dt the unicycle moves on a circular arc:
    th1 = th + w dt
    x1  = x + v dt sinc(w dt / 2) cos(th + w dt / 2)
    y1  = y + v dt sinc(w dt / 2) sin(th + w dt / 2)
which equals (v / w)(sin th1 - sin th), -(v / w)(cos th1 - cos th) for w != 0 and the straight
segment for w = 0, without the division (numerically safe near w = 0). No Euler error.

Every function takes floats (computed with ``math``) or numpy arrays (element-wise).
"""
import math

import numpy as np

from formation_control.angles import wrap_angle

SINC_TAYLOR = 1e-4      # [rad] below this |e|, sinc uses its Taylor series
_TINY = 1e-12           # [m/s] guards the saturation factor against a zero peak


def _is_array(*values):
    return any(isinstance(a, np.ndarray) for a in values)


def cos_sin(a):
    """(cos a, sin a) of an angle [rad]: ``math`` for a float, numpy for an array."""
    if _is_array(a):
        return np.cos(a), np.sin(a)
    return math.cos(a), math.sin(a)


def _sinc_series(e):
    e2 = e * e
    return 1.0 - e2 / 6.0 + e2 * e2 / 120.0


def sinc(e):
    """sin(e) / e, equal to 1 at e = 0, computed safely; a float or an array of angles [rad].

    For |e| < 1e-4 the series 1 - e^2/6 + e^4/120 (error < 1e-20).

    >>> sinc(0.0)
    1.0
    """
    if _is_array(e):
        e = np.asarray(e, dtype=float)
        small = np.abs(e) < SINC_TAYLOR
        safe = np.where(small, 1.0, e)          # no 0 / 0 where the series is used
        return np.where(small, _sinc_series(e), np.sin(safe) / safe)
    return _sinc_series(e) if abs(e) < SINC_TAYLOR else math.sin(e) / e


def integrate_unicycle(x, y, th, v, w, dt):
    """Exact pose after ``dt`` [s] at constant (v [m/s], w [rad/s]) (eq. 3.2, module docstring).

    Returns (x1, y1, th1) with th1 wrapped to (-pi, pi].
    """
    array = _is_array(x, y, th, v, w)
    half = 0.5 * (np.asarray(w, dtype=float) if array else w) * dt
    chord = v * dt * sinc(half)
    c, s = cos_sin(th + half)                   # the chord's direction, mid-arc
    return x + chord * c, y + chord * s, wrap_angle(th + 2.0 * half)


def wheels_from_unicycle(v, w, axle):
    """(right, left) rim speeds [m/s] for a unicycle command (v, w) (eq. 3.2 inverted)."""
    half = 0.5 * w * axle
    return v + half, v - half


def unicycle_from_wheels(right, left, axle):
    """(v [m/s], w [rad/s]) from rim speeds [m/s] (eq. 3.2)."""
    return 0.5 * (right + left), (right - left) / axle


def wheel_scale(right, left, limit):
    """The one factor in (0, 1] by which both wheels are scaled so that
    max(|right|, |left|) <= ``limit`` [m/s]: 1 when they are within it already."""
    if _is_array(right, left):
        peak = np.maximum(np.abs(right), np.abs(left))
        return np.where(peak > limit, limit / np.maximum(peak, _TINY), 1.0)
    peak = max(abs(right), abs(left))
    return limit / max(peak, _TINY) if peak > limit else 1.0


def saturate_wheels(right, left, limit):
    """Rim speeds [m/s] scaled by one factor so that neither exceeds ``limit``; their ratio,
    hence the curvature, is kept."""
    s = wheel_scale(right, left, limit)
    return right * s, left * s


def saturate_unicycle(v, w, axle, limit):
    """(v, w) scaled by one factor so that neither wheel exceeds ``limit`` [m/s]; the curvature
    w / v is kept. A command within the limit is returned unchanged."""
    s = wheel_scale(*wheels_from_unicycle(v, w, axle), limit)
    return v * s, w * s
