"""formation_control.lead_transition: a new leader's reference starts clear of the failed
leader, never runs slower than RATE_MIN of the reference and merges with it smoothly (issue 14);
and the formation controller takes it on a takeover with the approach on."""
import math

import numpy as np
import pytest

from formation_control.formation_controller import FormationController
from formation_control.lead_transition import RATE_MIN, LeadTransition, clear_shift
from formation_control.limit_cycle import Obstacle
from formation_control.posture import LeaderState
from formation_control.profiles import get_profile
from formation_control.scenario import Slot
from formation_control.trajectories import make_trajectory

EPUCK = get_profile('epuck2')
E4 = make_trajectory({'type': 'circle', 'center': [0.0, 0.0], 'radius': 0.4, 'period': 180})
T0 = 259.0
FAILED = tuple(E4.position(T0))          # the failed leader stands on the reference
CLEAR = 0.095                           # [m] the e-puck2 keep-out radius with delta 0.05


def test_the_shift_is_the_least_with_the_reference_point_clear():
    s = clear_shift(E4, T0, [FAILED], CLEAR)
    speed = 2 * math.pi * 0.4 / 180
    assert s == pytest.approx(CLEAR / speed, abs=0.1)         # 6.8 s on the E4 circle
    x, y = E4.position(T0 + s)
    assert math.hypot(x - FAILED[0], y - FAILED[1]) >= CLEAR
    x, y = E4.position(T0 + s - 0.05)
    assert math.hypot(x - FAILED[0], y - FAILED[1]) < CLEAR
    assert clear_shift(E4, T0, [], CLEAR) == 0.0
    assert clear_shift(E4, T0, [(5.0, 5.0)], CLEAR) == 0.0     # nothing on the path


def test_the_transitional_reference_slows_and_merges_smoothly():
    tr = LeadTransition(E4, T0, [FAILED], CLEAR)
    assert tr.active and tr.duration == pytest.approx(math.pi * tr.shift / (2 * (1 - RATE_MIN)))
    start = tr.sample(T0)
    x0, y0 = E4.position(T0 + tr.shift)
    assert (start.x, start.y) == pytest.approx((x0, y0))
    ref = E4.sample(T0)
    assert start.v == pytest.approx(ref.v) and start.w == pytest.approx(ref.w)
    ts = np.arange(T0, T0 + tr.duration + 1.0, 0.01)
    rates = [tr.sample(t).v / E4.sample(t).v for t in ts]
    assert min(rates) == pytest.approx(RATE_MIN, abs=1e-3)
    # merged: the reference itself, position and rates continuous through the merge
    end = T0 + tr.duration
    a, b = tr.sample(end - 1e-4), E4.sample(end + 1e-4)
    assert (a.x, a.y, a.v, a.w) == pytest.approx((b.x, b.y, b.v, b.w), abs=1e-4)
    assert tr.sample(end + 1.0) == E4.sample(end + 1.0)
    # its v_dot is the derivative of its v (chain rule)
    t, h = T0 + 0.3 * tr.duration, 1e-4
    dv = (tr.sample(t + h).v - tr.sample(t - h).v) / (2 * h)
    assert tr.sample(t).v_dot == pytest.approx(dv, rel=1e-3, abs=1e-9)


def controller():
    slots = [Slot(0.15, math.radians(a)) for a in (270, 225, 180)]
    return FormationController(EPUCK, E4, slots, {'delta': 0.05})


def test_a_robot_taking_the_lead_from_a_failed_leader_follows_the_transition():
    fc = controller()
    leader = LeaderState(*E4.sample(T0).pose, v=E4.sample(T0).v, w=E4.sample(T0).w)
    x, y = E4.position(T0)
    beside = (x + 0.15 * math.cos(E4.sample(T0).theta - math.pi / 2),
              y + 0.15 * math.sin(E4.sample(T0).theta - math.pi / 2), E4.sample(T0).theta)
    fc.step(T0 - 0.02, beside, 1, leader, T0 - 0.02)
    failed = [Obstacle('robot0', x, y, EPUCK.radius, 'failed')]
    out = fc.step(T0, beside, 0, obstacles=failed)
    target = E4.position(T0 + fc.transition.shift)
    assert (out.ref.x, out.ref.y) == pytest.approx(target)
    assert math.hypot(out.ref.x - x, out.ref.y - y) >= fc.avoider.keep_out_radius(failed[0])
    # the same takeover with the approach off (the thesis's gains): the reference itself
    fc = FormationController(EPUCK, E4, controller().slots, {'delta': 0.05, 'approach': 0})
    fc.step(T0 - 0.02, beside, 1, leader, T0 - 0.02)
    out = fc.step(T0, beside, 0, obstacles=failed)
    assert (out.ref.x, out.ref.y) == pytest.approx((x, y))


def test_a_leader_from_the_start_or_with_a_clear_reference_takes_the_reference():
    fc = controller()
    out = fc.step(0.0, E4.sample(0.0).pose, 0)
    assert (out.ref.x, out.ref.y) == pytest.approx(E4.position(0.0))
    fc.step(10.0, E4.sample(10.0).pose, 1, LeaderState(*E4.sample(10.0).pose, v=0.014, w=0.035),
            10.0)
    alive = [Obstacle('robot0', *E4.position(10.02), EPUCK.radius, 'robot')]
    out = fc.step(10.02, E4.sample(10.0).pose, 0, obstacles=alive)   # a periodic switch
    assert (out.ref.x, out.ref.y) == pytest.approx(E4.position(10.02))
