"""The per-robot pose filter (overhead_localization/filter.py, reference
overhead_localization.md section 8.5): gating, a persistent jump accepted, the stale flag, no
lag or heading jump for an e-puck2's motions, v and w estimates. ROS-free, no OpenCV."""
import math

import numpy as np
import pytest

from overhead_localization.filter import FilterParams, PoseFilter
from overhead_localization.pose import wrap_angle

DT = 1.0 / 30.0                     # [s] a 30 Hz camera
P = FilterParams()


def still(f, n, x=0.1, y=-0.2, theta=0.5, t0=0.0, rng=None, sigma=(5e-5, 4e-4)):
    """n measurements of a still robot, noise of sigma (position [m], heading [rad])."""
    rng = rng or np.random.default_rng(0)
    out = []
    for k in range(n):
        t = t0 + k * DT
        out.append(f.update(t, x + sigma[0] * rng.standard_normal(),
                            y + sigma[0] * rng.standard_normal(),
                            theta + sigma[1] * rng.standard_normal())[0])
    return out


def test_first_measurement_initialises_then_accepts():
    f = PoseFilter()
    assert f.estimate(0.0) is None and f.is_stale(0.0)
    statuses = still(f, 10)
    assert statuses[0] == 'init' and set(statuses[1:]) == {'accepted'}
    est = f.estimate(9 * DT)
    assert abs(est.x - 0.1) < 2e-4 and abs(est.y + 0.2) < 2e-4 and abs(est.theta - 0.5) < 2e-3
    assert abs(est.v) < 0.01 and abs(est.w) < 0.05 and not est.stale and est.age == 0.0


def test_single_outlier_is_gated_and_does_not_move_the_estimate():
    f = PoseFilter()
    still(f, 10)
    t = 10 * DT
    status, reason = f.update(t, 0.1 + 0.05, -0.2, 0.5)          # 50 mm off in one frame
    assert status == 'rejected' and reason.startswith('outlier: 50.')
    est = f.estimate(t)
    assert abs(est.x - 0.1) < 2e-4
    # a heading spike: the gate is 10 deg + 2 x 4 rad/s x 2 frames = 40.6 deg here
    status, _ = f.update(t + DT, 0.1, -0.2, 0.5 + math.radians(60))
    assert status == 'rejected'
    assert f.update(t + 2 * DT, 0.1, -0.2, 0.5)[0] == 'accepted'    # back to normal
    assert abs(f.estimate(t + 2 * DT).theta - 0.5) < 2e-3


def test_persistent_jump_is_accepted_after_confirm_jump_measurements():
    """The robot was carried 0.3 m away: the first confirm_jump - 1 measurements there are
    gated out, the confirm_jump-th moves the filter there."""
    f = PoseFilter()
    still(f, 10)
    t = 10 * DT
    statuses = [f.update(t + k * DT, 0.4, -0.2, 2.0)[0] for k in range(P.confirm_jump)]
    assert statuses == ['rejected'] * (P.confirm_jump - 1) + ['jump']
    est = f.estimate(t + (P.confirm_jump - 1) * DT)
    assert abs(est.x - 0.4) < 1e-9 and abs(est.theta - 2.0) < 1e-9
    assert f.update(t + P.confirm_jump * DT, 0.4, -0.2, 2.0)[0] == 'accepted'


def test_alternating_outliers_never_make_a_jump():
    """Outliers that are not consistent with each other (two places, alternating) are not a
    persistent jump: the filter stays where the accepted measurements are."""
    f = PoseFilter()
    still(f, 10)
    t = 10 * DT
    for k in range(8):
        where = 0.4 if k % 2 == 0 else -0.3
        assert f.update(t + k * DT, where, -0.2, 0.5)[0] == 'rejected'
    assert abs(f.estimate(t + 8 * DT).x - 0.1) < 2e-3


def test_stale_after_stale_after_seconds_then_reinitialised():
    f = PoseFilter()
    still(f, 5)
    last = 4 * DT
    assert not f.is_stale(last + P.stale_after)
    assert f.is_stale(last + P.stale_after + 1e-3)
    assert f.estimate(last + P.stale_after + 1e-3).stale
    # After stale, the next measurement (anywhere) initialises the filter again.
    t = last + 2 * P.stale_after
    assert f.update(t, -0.5, 0.3, -1.0)[0] == 'init'
    assert not f.is_stale(t) and abs(f.estimate(t).x + 0.5) < 1e-12


def test_outliers_alone_let_it_go_stale():
    f = PoseFilter()
    still(f, 5)
    t = 5 * DT
    k = 0
    while t + k * DT - 4 * DT <= P.stale_after:
        where = 0.4 if k % 2 == 0 else -0.3
        f.update(t + k * DT, where, -0.2, 0.5)
        k += 1
    assert f.is_stale(t + k * DT)


def test_time_going_back_is_an_error_naming_the_fix():
    f = PoseFilter()
    f.update(1.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match='older than the previous one.*reset'):
        f.update(0.5, 0.0, 0.0, 0.0)
    f.reset()
    assert f.update(0.5, 0.0, 0.0, 0.0)[0] == 'init'


@pytest.mark.parametrize('bad', [dict(max_speed=0), dict(stale_after=-1.0),
                                 dict(confirm_jump=0), dict(gate_heading=float('nan'))])
def test_bad_parameters_are_value_errors(bad):
    with pytest.raises(ValueError, match='FilterParams'):
        FilterParams(**bad)


def e_puck_path(n, v=0.13, w=4.0, switch=45):
    """Poses of an e-puck2 at top speed: straight, then turning at 4 rad/s, then turning back
    the other way, then still (ground truth, 30 Hz)."""
    x, y, th = 0.0, 0.0, 0.3
    out = []
    for k in range(n):
        phase = (k // switch) % 4
        vk, wk = ((v, 0.0), (v, w), (v, -w), (0.0, 0.0))[phase]
        out.append((k * DT, x, y, th, vk, wk))
        x += vk * math.cos(th) * DT
        y += vk * math.sin(th) * DT
        th = wrap_angle(th + wk * DT)
    return out


def test_top_speed_motion_is_tracked_without_outliers_or_lag():
    """An e-puck2 at 0.13 m/s turning at +-4 rad/s (thesis robot, INTERFACE.md profile), noisy
    measurements as the plane method gives them: every measurement is accepted (the gate holds
    a reversal of the turn), and the filtered pose stays within 1 mm and 1 deg of the truth
    (no lag worth the name), v and w close to the truth away from the switches."""
    rng = np.random.default_rng(4)
    f = PoseFilter()
    pos_err, head_err, v_err, w_err = [], [], [], []
    path = e_puck_path(360)
    for k, (t, x, y, th, v, w) in enumerate(path):
        status, reason = f.update(t, x + 5e-5 * rng.standard_normal(),
                                  y + 5e-5 * rng.standard_normal(),
                                  wrap_angle(th + 4e-4 * rng.standard_normal()))
        assert status in ('init', 'accepted'), (k, reason)
        est = f.estimate(t)
        pos_err.append(math.hypot(est.x - x, est.y - y))
        head_err.append(abs(wrap_angle(est.theta - th)))
        if k % 45 > 10:                              # settled after a switch of v or w
            v_err.append(abs(est.v - v))
            w_err.append(abs(est.w - w))
    print('top-speed path: position error max %.3f mm, heading max %.3f deg, v err max %.4f '
          'm/s, w err max %.3f rad/s' % (1e3 * max(pos_err), math.degrees(max(head_err)),
                                         max(v_err), max(w_err)))
    assert max(pos_err) < 1e-3
    assert math.degrees(max(head_err)) < 1.0
    assert max(v_err) < 0.01 and max(w_err) < 0.15


def test_no_heading_jump_on_a_still_robot_and_theta_wraps():
    """A still robot at theta = pi (the wrap point): 1,000 noisy measurements either side of
    +-pi are all accepted (none mistaken for a 360-degree jump), every consecutive filtered
    heading differs by <= 0.5 deg, and theta stays wrapped."""
    rng = np.random.default_rng(5)
    f = PoseFilter()
    thetas, statuses = [], set()
    for k in range(1000):
        t = k * DT
        statuses.add(f.update(t, 0.2 + 5e-5 * rng.standard_normal(),
                              0.1 + 5e-5 * rng.standard_normal(),
                              wrap_angle(math.pi + 4e-4 * rng.standard_normal()))[0])
        thetas.append(f.estimate(t).theta)
    assert statuses == {'init', 'accepted'}
    thetas = np.array(thetas)
    steps = np.degrees(np.abs([wrap_angle(d) for d in np.diff(thetas)]))
    assert np.all(thetas >= -math.pi) and np.all(thetas < math.pi)
    assert steps.max() <= 0.5
