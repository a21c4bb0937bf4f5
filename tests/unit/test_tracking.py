"""Tracking controller (thesis eq. 3.3 - 3.5, 3.12, with the corrected gains)."""
import itertools
import math

import numpy as np
import pytest

from formation_control.kinematics import sinc
from formation_control.tracking import Reference, TrackingController, tracking_errors
from formation_control.trajectories import Circle, Lemniscate, reference_from_derivatives

DT = 0.05       # [s] control period (zero-order hold)


def exact_step(pose, v, w, dt):
    """Exact unicycle motion (eq. 3.2) over dt with constant (v, w)."""
    x, y, th = pose
    if abs(w) < 1e-12:
        return x + v * dt * math.cos(th), y + v * dt * math.sin(th), th
    th1 = th + w * dt
    return (x + v / w * (math.sin(th1) - math.sin(th)),
            y - v / w * (math.cos(th1) - math.cos(th)), th1)


def run_closed_loop(ctrl, ref_at, pose, t_end, dt=DT):
    """Simulate; returns the final pose, final error norm and the max |v|."""
    t, vmax = 0.0, 0.0
    for _ in range(int(round(t_end / dt))):
        v, w, _ = ctrl.step(pose, ref_at(t))
        vmax = max(vmax, abs(v))
        pose = exact_step(pose, v, w, dt)
        t += dt
    ref = ref_at(t)
    return pose, math.hypot(pose[0] - ref.x, pose[1] - ref.y), vmax


def test_exact_step_matches_fine_euler():
    """The test's integrator is itself right (else the convergence tests prove nothing)."""
    pose = (1.0, 2.0, 0.3)
    fine = pose
    n = 20000
    for _ in range(n):
        x, y, th = fine
        fine = (x + 0.2 * math.cos(th) * 1.0 / n, y + 0.2 * math.sin(th) * 1.0 / n,
                th + 0.7 / n)
    assert exact_step(pose, 0.2, 0.7, 1.0) == pytest.approx(fine, abs=1e-5)


def test_sinc_is_continuous_and_accurate_at_zero():
    assert sinc(0.0) == 1.0
    for e in (1e-12, 1e-8, 9.99e-5, 1e-4, 1.01e-4, -1e-4, -5e-5):
        assert sinc(e) == pytest.approx(math.sin(e) / e, rel=1e-15, abs=1e-16)
    # continuity across the switch-over at 1e-4
    assert abs(sinc(1e-4 * (1 - 1e-12)) - sinc(1e-4 * (1 + 1e-12))) < 1e-15
    assert sinc(math.pi) == pytest.approx(0.0, abs=1e-15)
    assert sinc(math.pi / 2) == pytest.approx(2 / math.pi)
    # the array form (the simulator's) is the same function, element by element
    es = np.array([0.0, 1e-12, 9.99e-5, 1e-4, -1.01e-4, 0.3, -math.pi / 2, math.pi])
    assert list(sinc(es)) == pytest.approx([sinc(float(e)) for e in es], rel=1e-15, abs=1e-16)


def test_tracking_errors_robot_frame_and_wrapping():
    # reference 1 m ahead and 0.5 m to the left of a robot heading +90 deg
    ex, ey, eth = tracking_errors((1.0, 1.0, math.pi / 2), (0.5, 2.0, math.pi / 2))
    assert (ex, ey, eth) == pytest.approx((1.0, 0.5, 0.0), abs=1e-12)
    _, _, eth = tracking_errors((0, 0, math.radians(170)), (0, 0, math.radians(-170)))
    assert eth == pytest.approx(math.radians(20))
    _, _, eth = tracking_errors((0, 0, -math.pi / 2), (0, 0, math.pi / 2))
    assert eth == pytest.approx(math.pi)      # wrapped to (-pi, pi]


def test_control_law_and_corrected_gains():
    ctrl = TrackingController(eps=0.9, b=2.0)
    ref = Reference(1.0, 0.1, 0.1, 0.2, 0.05)
    v, w, (ex, ey, eth) = ctrl.step((0.0, 0.0, 0.0), ref)
    a = math.sqrt(0.05 ** 2 + 2.0 * 0.2 ** 2)        # sqrt(wr^2 + b vr^2), not eq. 3.5's
    assert v == pytest.approx(0.2 * math.cos(eth) + 2 * 0.9 * a * ex)
    assert w == pytest.approx(0.05 + 2.0 * 0.2 * ey * math.sin(eth) / eth + 2 * 0.9 * a * eth)
    assert ctrl.gains(0.2, 0.05) == pytest.approx((2 * 0.9 * a, 0.4, 2 * 0.9 * a))
    # ky = b vr keeps its sign in reverse
    assert ctrl.gains(-0.2, 0.05)[1] == pytest.approx(-0.4)


@pytest.mark.parametrize('eps, b', [(0.0, 2.0), (-1.0, 2.0), (0.9, 0.0), (0.9, -3.0),
                                    (float('nan'), 2.0), (0.9, float('inf'))])
def test_constructor_rejects_bad_gains(eps, b):
    with pytest.raises(ValueError) as err:
        TrackingController(eps=eps, b=b)
    assert ('eps' if not (eps > 0 and math.isfinite(eps)) else 'b') in str(err.value)


OFFSETS = list(itertools.product((-0.5, 0.0, 0.5), (-0.5, 0.5), (-math.pi / 2, 0.0, 2.5)))


@pytest.mark.parametrize('b', [2.0, 10.0])
def test_converges_to_circle_from_grid_of_offsets(b):
    """S4 circle (r 4 m, T 180 s): error < 1 mm after 60 s from every offset."""
    circle = Circle((0.0, 0.0), 4.0, 180.0)
    ctrl = TrackingController(eps=0.9, b=b)
    r0 = circle.sample(0.0)
    worst = 0.0
    for dx, dy, dth in OFFSETS:
        start = (r0.x + dx, r0.y + dy, r0.theta + dth)
        _, err, _ = run_closed_loop(ctrl, circle.sample, start, 60.0)
        worst = max(worst, err)
    assert worst < 1e-3


def test_does_not_converge_without_feedback_gains():
    """Control experiment: the same offsets with feed-forward only stay off (test can fail)."""
    circle = Circle((0.0, 0.0), 4.0, 180.0)

    class FeedForward:
        @staticmethod
        def step(pose, ref):
            return ref.v, ref.w, None

    r0 = circle.sample(0.0)
    _, err, _ = run_closed_loop(FeedForward, circle.sample, (r0.x + 0.5, r0.y, r0.theta), 60.0)
    assert err > 0.4


def test_converges_on_lemniscate_and_in_reverse():
    lem = Lemniscate((0.0, 0.0), 4.0, 240.0)
    ctrl = TrackingController(eps=0.9, b=2.0)
    r0 = lem.sample(0.0)
    _, err, _ = run_closed_loop(ctrl, lem.sample, (r0.x - 0.3, r0.y + 0.3, r0.theta + 0.5),
                                80.0)
    assert err < 1e-3

    # reverse driving of the S4 circle (thd + pi, vr < 0): ky = b vr keeps it stable
    circle = Circle((0.0, 0.0), 4.0, 180.0)

    def reverse_ref(t):
        r = circle.sample(t)
        vx, vy = r.v * math.cos(r.theta), r.v * math.sin(r.theta)
        ax, ay = -r.v * r.w * math.sin(r.theta), r.v * r.w * math.cos(r.theta)
        jx, jy = -r.v * r.w ** 2 * math.cos(r.theta), -r.v * r.w ** 2 * math.sin(r.theta)
        return reference_from_derivatives(r.x, r.y, (vx, vy), (ax, ay), (jx, jy), reverse=True)

    rr = reverse_ref(0.0)
    assert rr.v < 0
    _, err, _ = run_closed_loop(ctrl, reverse_ref, (rr.x + 0.3, rr.y - 0.2, rr.theta - 0.4),
                                60.0)
    assert err < 1e-3


def test_holds_position_when_reference_stops():
    ctrl = TrackingController()
    stopped = Reference(1.0, 1.0, 0.0, 0.0, 0.0)
    v, w, errs = ctrl.step((0.0, 0.0, 0.3), stopped)
    assert (v, w) == (0.0, 0.0)
    assert errs == pytest.approx(tracking_errors((0.0, 0.0, 0.3), (1.0, 1.0, 0.0)))
    assert ctrl.is_stopped(stopped)
    # a slow but moving reference is not "stopped": the controller still acts
    v, w, _ = ctrl.step((0.0, 0.0, 0.3), Reference(1.0, 1.0, 0.0, 1e-3, 0.0))
    assert v != 0.0 and w != 0.0

    # closed loop: circle for 20 s, then the reference freezes; the robot stays put
    circle = Circle((0.0, 0.0), 4.0, 180.0)

    def ref_at(t):
        if t < 20.0:
            return circle.sample(t)
        r = circle.sample(20.0)
        return Reference(r.x, r.y, r.theta, 0.0, 0.0)

    r0 = circle.sample(0.0)
    pose = (r0.x + 0.3, r0.y - 0.2, r0.theta)
    pose_at_stop, _, _ = run_closed_loop(ctrl, ref_at, pose, 20.0)
    t, p = 20.0, pose_at_stop
    for _ in range(200):
        v, w, _ = ctrl.step(p, ref_at(t))
        assert (v, w) == (0.0, 0.0)
        p = exact_step(p, v, w, DT)
        t += DT
    assert p == pose_at_stop
