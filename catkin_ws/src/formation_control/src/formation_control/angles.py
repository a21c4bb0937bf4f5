"""Angle helpers (REP 103: radians)."""
import math

import numpy as np


def wrap_angle(a):
    """Wrap an angle [rad] to (-pi, pi]; works on floats and numpy arrays.

    >>> round(wrap_angle(3 * math.pi / 2), 6)
    -1.570796
    """
    if isinstance(a, np.ndarray):
        w = np.mod(a + np.pi, 2.0 * np.pi) - np.pi
        w[w == -np.pi] = np.pi
        return w
    w = math.fmod(a + math.pi, 2.0 * math.pi)
    if w <= 0.0:
        w += 2.0 * math.pi
    return w - math.pi


def yaw_from_quaternion(x, y, z, w):
    """Heading [rad] in (-pi, pi] of the body's +x axis projected on the floor plane, from a
    unit quaternion (x, y, z, w): atan2 of the rotated x axis' (y, x) components. For a planar
    rotation (x = y = 0) it equals 2 atan2(z, w), wrapped.

    >>> round(yaw_from_quaternion(0.0, 0.0, math.sin(0.5), math.cos(0.5)), 6)
    1.0
    """
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
