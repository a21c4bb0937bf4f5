"""Reference trajectories (thesis eq. 3.20 - 3.21): analytic rates vs finite differences."""
import math

import numpy as np
import pytest

from formation_control.angles import wrap_angle
from formation_control.trajectories import (Circle, Lemniscate, Line, Reference,
                                            make_trajectory)

def _d(f, h):
    """Fourth-order central difference of the samples f (axis 0), 2 samples lost per side."""
    return (f[:-4] - 8 * f[1:-3] + 8 * f[3:-1] - f[4:]) / (12 * h)


def fd_reference(traj, t, h):
    """Heading, v, w, v_dot, w_dot at t from central differences of position(t) only."""
    p = np.array([traj.position(t + k * h) for k in range(-6, 7)])   # t-6h .. t+6h
    d1 = _d(p, h)                                   # velocity at t-4h .. t+4h
    heading = np.unwrap(np.arctan2(d1[:, 1], d1[:, 0]))
    speed = np.hypot(d1[:, 0], d1[:, 1])
    w = _d(heading, h)                              # at t-2h .. t+2h
    v_dot = _d(speed, h)
    return dict(heading=heading[4], v=speed[4], w=w[2], v_dot=v_dot[2], w_dot=_d(w, h)[0])


TRAJS = [
    Circle((0.0, 0.0), 4.0, 180.0),
    Circle((7.0, 7.0), 4.0, 160.0, clockwise=True, phase=0.3),
    Circle((0.0, 0.0), 0.4, 180.0),
    Line((1.0, 1.0), 45.0, 0.184),
    Line((-2.0, 3.0), -120.0, 0.3),
    Lemniscate((0.0, 0.0), 4.0, 240.0),
    Lemniscate((1.0, -2.0), 0.4, 30.0),
]


@pytest.mark.parametrize('traj', TRAJS, ids=repr)
def test_analytic_rates_match_finite_differences(traj):
    period = getattr(traj, 'period', 100.0)
    h = period / 2000.0                      # [s] FD step: alpha h = 3e-3 rad
    ws = 2 * math.pi / period                # [rad/s] scale of w
    vs = max(traj.sample(t).v for t in np.linspace(0, period, 13))   # [m/s] scale of v
    rtol = 1e-7                              # FD error <= 4e-8 here (scales as h^4)
    for t in np.linspace(0.0, period, 37):
        ref = traj.sample(t)
        fd = fd_reference(traj, t, h)
        x, y = traj.position(t)
        assert (ref.x, ref.y) == pytest.approx((x, y), abs=1e-12)
        assert abs(wrap_angle(ref.theta - fd['heading'])) < rtol
        assert -math.pi < ref.theta <= math.pi
        assert ref.v == pytest.approx(fd['v'], abs=rtol * vs)
        assert ref.w == pytest.approx(fd['w'], abs=rtol * ws)
        assert ref.v_dot == pytest.approx(fd['v_dot'], abs=rtol * vs * ws)
        assert ref.w_dot == pytest.approx(fd['w_dot'], abs=rtol * ws * ws)
        # the reference is a forward unicycle motion: its heading is the velocity direction
        assert ref.v > 0.0


def test_lemniscate_rates_are_not_trivial():
    """Guards the FD test above: the lemniscate really has varying v and w."""
    lem = Lemniscate((0.0, 0.0), 4.0, 240.0)
    samples = [lem.sample(t) for t in np.linspace(0, 240, 97)]
    assert max(abs(s.v_dot) for s in samples) > 1e-4
    assert max(abs(s.w_dot) for s in samples) > 1e-4
    assert min(s.w for s in samples) < -0.01 < 0.01 < max(s.w for s in samples)


def test_circle_radius_period_and_start():
    c = Circle((7.0, 7.0), 4.0, 160.0)
    assert c.position(160.0) == pytest.approx(c.position(0.0), abs=1e-12)
    assert c.position(80.0) == pytest.approx((3.0, 7.0), abs=1e-12)
    for t in np.linspace(0, 160, 17):
        x, y = c.position(t)
        assert math.hypot(x - 7.0, y - 7.0) == pytest.approx(4.0, abs=1e-12)
    # eq. 3.20: starts at angle 0 heading +90 deg, counter-clockwise (w > 0)
    r0 = c.sample(0.0)
    assert r0.pose == pytest.approx((11.0, 7.0, math.pi / 2), abs=1e-12)
    assert r0.w == pytest.approx(2 * math.pi / 160.0)
    assert r0.v == pytest.approx(4.0 * 2 * math.pi / 160.0)
    assert c.position(40.0) == pytest.approx((7.0, 11.0), abs=1e-12)


def test_s4_leader_position_at_kill_time():
    c = make_trajectory({'type': 'circle', 'center': [0, 0], 'radius': 4.0, 'period': 180})
    assert c.sample(0.0).pose == pytest.approx((4.0, 0.0, math.pi / 2), abs=1e-12)
    x, y = c.position(259.0)
    assert math.hypot(x + 3.8, y - 1.6) < 0.2


def test_circle_clockwise_and_phase():
    c = make_trajectory({'type': 'circle', 'center': [0, 0], 'radius': 2.0, 'period': 60,
                         'clockwise': True, 'phase_deg': 90})
    r = c.sample(0.0)
    assert r.pose == pytest.approx((0.0, 2.0, 0.0), abs=1e-12)
    assert r.w == pytest.approx(-2 * math.pi / 60) and r.v > 0
    assert c.position(15.0) == pytest.approx((2.0, 0.0), abs=1e-12)


def test_line_is_eq_3_21():
    # S3-2: T = 100 s, alpha = 4.14 pi / T per axis
    alpha = 4.14 * math.pi / 100.0
    line = make_trajectory({'type': 'line', 'start': [1, 1], 'heading_deg': 45,
                            'speed': alpha * math.sqrt(2)})
    for t in (0.0, 10.0, 57.3, 100.0):
        assert line.position(t) == pytest.approx((1 + alpha * t, 1 + alpha * t), abs=1e-12)
    r = line.sample(20.0)
    assert r.theta == pytest.approx(math.pi / 4) and r.w == 0.0
    assert r.v == pytest.approx(0.184, abs=1e-3)


def test_lemniscate_shape_and_period():
    lem = make_trajectory({'type': 'lemniscate', 'center': [1, 2], 'a': 4.0, 'period': 240})
    pts = np.array([lem.position(t) for t in np.linspace(0, 240, 2001)])
    assert pts[:, 0].max() == pytest.approx(5.0, abs=1e-9)
    assert pts[:, 0].min() == pytest.approx(-3.0, abs=1e-6)
    assert np.abs(pts[:, 1] - 2).max() == pytest.approx(4.0 / (2 * math.sqrt(2)), abs=1e-4)
    assert lem.position(240.0) == pytest.approx(lem.position(0.0), abs=1e-12)
    # Bernoulli: (x^2 + y^2)^2 = a^2 (x^2 - y^2) about the centre
    d = pts - [1, 2]
    r2 = (d ** 2).sum(axis=1)
    assert np.allclose(r2 ** 2, 16.0 * (d[:, 0] ** 2 - d[:, 1] ** 2), atol=1e-9)
    v = [lem.sample(t).v for t in np.linspace(0, 240, 241)]
    vmax = 2 * math.pi * 4.0 / 240
    assert min(v) == pytest.approx(vmax / math.sqrt(2), rel=1e-6)
    assert max(v) == pytest.approx(vmax, rel=1e-6)


def test_reference_pose_and_frozen():
    r = Reference(1.0, 2.0, 0.5, 0.1, 0.2, 0.0, 0.0)
    assert r.pose == (1.0, 2.0, 0.5)
    with pytest.raises(Exception):
        r.x = 3.0


@pytest.mark.parametrize('spec, words', [
    ({'type': 'spiral', 'center': [0, 0]}, ['spiral', 'circle', 'lemniscate', 'line']),
    ({'center': [0, 0], 'radius': 1, 'period': 10}, ['type']),
    ({'type': 'circle', 'center': [0, 0], 'radius': 1, 'period': 10, 'speed': 1},
     ['speed', 'radius', 'phase_deg', 'clockwise']),
    ({'type': 'circle', 'center': [0, 0], 'period': 10}, ['radius', 'center']),
    ({'type': 'line', 'start': [0, 0], 'speed': 0.1}, ['heading_deg', 'start']),
    ({'type': 'lemniscate', 'center': [0, 0], 'a': 1, 'period': 10, 'phase_deg': 3},
     ['phase_deg', 'a']),
    ({'type': 'circle', 'center': [0, 0], 'radius': -1, 'period': 10}, ['radius']),
    ({'type': 'circle', 'center': [0, 0], 'radius': 1, 'period': 0}, ['period']),
    ({'type': 'circle', 'center': [0], 'radius': 1, 'period': 10}, ['center']),
    ({'type': 'circle', 'center': [0, 0], 'radius': 1, 'period': 10, 'clockwise': 'yes'},
     ['clockwise']),
    ({'type': 'line', 'start': [0, 0], 'heading_deg': 0, 'speed': -0.1}, ['speed']),
])
def test_make_trajectory_rejects_bad_specs(spec, words):
    with pytest.raises(ValueError) as err:
        make_trajectory(spec)
    for word in words:
        assert word in str(err.value)


def test_make_trajectory_builds_each_type():
    assert isinstance(make_trajectory({'type': 'circle', 'center': [0, 0], 'radius': 4.0,
                                       'period': 180}), Circle)
    assert isinstance(make_trajectory({'type': 'line', 'start': [1, 1], 'heading_deg': 45,
                                       'speed': 0.184}), Line)
    assert isinstance(make_trajectory({'type': 'lemniscate', 'center': [0, 0], 'a': 4.0,
                                       'period': 240}), Lemniscate)
