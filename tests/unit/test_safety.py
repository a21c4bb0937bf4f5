"""Tests of the contact guard (formation_control.safety)."""
import math

import pytest

from formation_control.limit_cycle import Obstacle
from formation_control.safety import BRAKE_GAIN, STOP_GAP, guard

R = 0.105   # generic robot radius [m]


def test_free_motion_is_not_limited():
    far = [Obstacle('a', 5.0, 0.0, R, 'robot')]
    assert guard((0, 0, 0), 0.3, far, R) == (0.3, '')


def test_obstacle_behind_or_beside_does_not_brake():
    near = 2 * R + 0.01
    for x, y in ((-near, 0.0), (0.0, near), (0.0, -near)):
        v, name = guard((0, 0, 0), 0.3, [Obstacle('a', x, y, R, 'robot')], R)
        assert v == pytest.approx(0.3) and name == ''


def test_closing_speed_bounded_by_the_gap():
    gap = 0.06
    o = Obstacle('a', 2 * R + gap, 0.0, R, 'robot')
    v, name = guard((0, 0, 0), 0.3, [o], R)
    assert name == 'a'
    assert v == pytest.approx(BRAKE_GAIN * (gap - STOP_GAP))
    # at an angle only the component towards the centre is bounded
    beta = math.radians(60)
    d = 2 * R + gap
    o = Obstacle('b', d * math.cos(beta), d * math.sin(beta), R, 'robot')
    v, _ = guard((0, 0, 0), 0.3, [o], R)
    assert v * math.cos(beta) == pytest.approx(BRAKE_GAIN * (gap - STOP_GAP))


def test_stops_at_the_stop_gap_and_reverse_is_free():
    o = Obstacle('a', 2 * R + STOP_GAP * 0.5, 0.0, R, 'robot')
    assert guard((0, 0, 0), 0.2, [o], R)[0] == 0.0
    assert guard((0, 0, 0), -0.2, [o], R) == (-0.2, '')     # backing away


def _closest_approach(use_guard):
    """Two robots driving head-on at 0.3 m/s, 30 Hz control: the smallest gap."""
    dt = 1 / 30
    xa, xb = 0.0, 1.0
    gap_min = 1.0
    for _ in range(200):
        va, vb = 0.3, 0.3
        if use_guard:
            va, _ = guard((xa, 0, 0), va, [Obstacle('b', xb, 0, R, 'robot')], R)
            vb, _ = guard((xb, 0, math.pi), vb, [Obstacle('a', xa, 0, R, 'robot')], R)
        xa, xb = xa + va * dt, xb - vb * dt
        gap_min = min(gap_min, xb - xa - 2 * R)
    return gap_min


def test_two_robots_head_on_never_touch():
    assert _closest_approach(False) < 0.0          # without the guard they collide
    gap = _closest_approach(True)
    assert 0.0 < gap <= STOP_GAP + 1e-9
    assert gap > STOP_GAP - 0.3 / 30               # within one period's travel of the stop gap
