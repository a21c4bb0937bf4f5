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
