"""epuck2_driver.wheels against the e-puck2 reference (epuck2_wifi_protocol.md sections 1.5, 2 and
3.1): 1000 steps per wheel revolution, the firmware clamp of +-1100 steps/s, int16 step counters,
and GCtronic's (unit-mixing) Twist conversion for comparison."""
import math
import random

import pytest

from epuck2_driver.wheels import Odometry, WheelGeometry, counter_delta

R, L = 0.02, 0.053                     # GCtronic's WHEEL_DIAMETER 4 cm, WHEEL_DISTANCE 0.053 m
STEPS_PER_M = 1000 / (2 * math.pi * R)  # 7957.7 steps per metre of rim travel
M_PER_STEP = 1 / STEPS_PER_M


@pytest.fixture
def geo():
    return WheelGeometry(wheel_radius=R, axle=L)


def gctronic(v, w):
    """Reference 3.1 step by step: lin = v/3, ang = w/3; wl = (lin - 2.65 ang)/4,
    wr = (lin + 2.65 ang)/4; speed = int(1000 * wheel), C truncation."""
    lin, ang = v / 3, w / 3
    wl, wr = (lin - 2.65 * ang) / 4, (lin + 2.65 * ang) / 4
    return math.trunc(wl * 1000), math.trunc(wr * 1000)


def curvature_range(left, right):
    """The curvature w / v [1/m] of wheel speeds, and its range when each wheel is moved by up to
    half a step (the integer rounding)."""
    def k(l, r):
        return 2 * (r - l) / (L * (r + l))
    corners = [k(left + a, right + b) for a in (-0.5, 0.5) for b in (-0.5, 0.5)]
    return min(corners), max(corners)


def physical(v, w):
    """The unsaturated physically correct wheel speeds [steps/s] (reference 3.1 / section 2)."""
    return (v - 0.5 * w * L) * STEPS_PER_M, (v + 0.5 * w * L) * STEPS_PER_M


def test_defaults_are_the_reference_constants(geo):
    """1000 steps per revolution (20-step motor, 50:1 gear) and the +-1100 steps/s clamp."""
    assert geo.steps_per_rev == 1000
    assert geo.clamp == 1100
    assert geo.metres_per_step == pytest.approx(math.pi * 0.04 / 1000)   # 1.2566e-4 m


def test_straight_line_is_the_physical_conversion(geo):
    """0.1 m/s with r = 0.02 m: 1000 * 0.1 / (2 pi 0.02) = 795.8 steps/s on each wheel."""
    left, right = geo.steps_from_twist(0.1, 0.0)
    expected = 1000 * 0.1 / (2 * math.pi * 0.02)
    assert isinstance(left, int) and isinstance(right, int)
    assert abs(left - expected) <= 0.5 and abs(right - expected) <= 0.5
    assert geo.steps_from_twist(-0.1, 0.0) == (-left, -right)


def test_pure_rotation(geo):
    """w = 1 rad/s: each wheel at w L / 2 = 0.0265 m/s, i.e. -+210.9 steps/s (reference 3.1)."""
    left, right = geo.steps_from_twist(0.0, 1.0)
    expected = 0.5 * L / M_PER_STEP
    assert expected == pytest.approx(210.9, abs=0.05)
    assert left == -right
    assert abs(right - expected) <= 0.5
    assert geo.steps_from_twist(0.0, -1.0) == (right, left)


def test_mixed_command_matches_the_physical_formula(geo):
    for v, w in [(0.05, 0.5), (-0.03, 1.2), (0.1, -1.0), (0.0, 0.0)]:
        left, right = geo.steps_from_twist(v, w)
        el, er = physical(v, w)
        assert abs(left - el) <= 0.5 and abs(right - er) <= 0.5


def test_gctronic_driver_is_about_95_times_too_slow_in_linear_speed(geo):
    """Reference 3.1: left = trunc(83.333 v - 220.833 w). The correct coefficient with the 4 cm
    wheel is 7957.7 steps/s per m/s: GCtronic's is about 95.5 times smaller."""
    assert gctronic(0.5, 0.0) == (41, 41)                # the reference's example
    assert gctronic(0.0, 1.0) == (-220, 220)
    assert gctronic(0.3, 0.2) == (math.trunc(83.333333 * 0.3 - 220.8333 * 0.2),
                                  math.trunc(83.333333 * 0.3 + 220.8333 * 0.2))
    ours, _ = geo.steps_from_twist(0.1, 0.0)
    ratio = ours / (83.3333333 * 0.1)
    assert ratio == pytest.approx(95.5, abs=0.1)
    assert STEPS_PER_M / (1000 / 12) == pytest.approx(95.49, abs=0.01)
    # what GCtronic's 0.5 m/s really drives: 41 steps/s, about 5 mm/s
    v_real, w_real = geo.twist_from_steps(*gctronic(0.5, 0.0))
    assert v_real == pytest.approx(0.00515, abs=1e-4) and w_real == 0.0
    # and in turning it is about 5 % too fast (220 vs 210.9 steps/s for 1 rad/s)
    _, w_real = geo.twist_from_steps(*gctronic(0.0, 1.0))
    assert w_real == pytest.approx(1.04, abs=0.01)


def test_saturation_keeps_the_curvature(geo):
    """Beyond the clamp both wheels are scaled by one factor: w / v is kept."""
    v, w = 1.0, 2.0
    left, right = geo.steps_from_twist(v, w)
    assert max(abs(left), abs(right)) == 1100
    v2, w2 = geo.twist_from_steps(left, right)
    assert v2 < v
    lo, hi = curvature_range(left, right)
    assert lo <= w / v <= hi                      # 2 1/m, within the rounding of the wheels
    assert w2 / v2 == pytest.approx(w / v, rel=1e-2)


def test_saturation_never_exceeds_the_clamp_and_is_a_scaled_command(geo):
    rng = random.Random(5)
    for _ in range(2000):
        v, w = rng.uniform(-3, 3), rng.uniform(-40, 40)
        left, right = geo.steps_from_twist(v, w)
        assert abs(left) <= 1100 and abs(right) <= 1100
        el, er = physical(v, w)
        peak = max(abs(el), abs(er))
        scale = min(1.0, 1100 / peak) if peak else 1.0
        # the same direction in wheel space, within the integer rounding of each wheel
        assert abs(left - el * scale) <= 0.5 + 1e-9
        assert abs(right - er * scale) <= 0.5 + 1e-9


def test_saturation_pure_rotation_and_reverse(geo):
    assert geo.steps_from_twist(0.0, 100.0) == (-1100, 1100)
    assert geo.steps_from_twist(-5.0, 0.0) == (-1100, -1100)
    left, right = geo.steps_from_twist(-1.0, 2.0)
    assert min(left, right) == -1100
    lo, hi = curvature_range(left, right)
    assert lo <= -2.0 <= hi


@pytest.mark.parametrize('v,w', [(math.nan, 0.0), (0.0, math.nan), (math.inf, 0.0),
                                 (0.0, -math.inf), (math.nan, math.nan)])
def test_non_finite_commands_raise(geo, v, w):
    with pytest.raises(ValueError):
        geo.steps_from_twist(v, w)


def test_twist_from_steps_inverts(geo):
    """v = (vR + vL) / 2, w = (vR - vL) / L with v = steps * 2 pi r / 1000."""
    assert geo.twist_from_steps(1000, 1000) == pytest.approx((2 * math.pi * R, 0.0))
    v, w = geo.twist_from_steps(-100, 100)
    assert v == pytest.approx(0.0) and w == pytest.approx(200 * M_PER_STEP / L)
    rng = random.Random(2)
    for _ in range(500):
        left, right = rng.randint(-1100, 1100), rng.randint(-1100, 1100)
        assert geo.steps_from_twist(*geo.twist_from_steps(left, right)) == (left, right)
    for _ in range(500):
        v, w = rng.uniform(-0.06, 0.06), rng.uniform(-2, 2)
        v2, w2 = geo.twist_from_steps(*geo.steps_from_twist(v, w))
        assert abs(v2 - v) <= 0.5 * M_PER_STEP + 1e-12
        assert abs(w2 - w) <= M_PER_STEP / L + 1e-12


@pytest.mark.parametrize('field', ['wheel_radius', 'axle', 'steps_per_rev', 'clamp'])
@pytest.mark.parametrize('bad', [0, 0.0, -1, -0.02, math.nan, math.inf, None, '0.02'])
def test_geometry_rejects_bad_fields(field, bad):
    kw = dict(wheel_radius=R, axle=L, steps_per_rev=1000, clamp=1100)
    kw[field] = bad
    with pytest.raises(ValueError):
        WheelGeometry(**kw)


def test_custom_geometry():
    g = WheelGeometry(wheel_radius=0.0205, axle=0.05685, clamp=1000)
    left, right = g.steps_from_twist(0.12, 0.0)
    assert left == right and abs(left - 0.12 / (2 * math.pi * 0.0205 / 1000)) <= 0.5
    assert g.steps_from_twist(1.0, 0.0) == (1000, 1000)


# ---------------------------------------------------------------------------------------------
# Step counters: int16 in the packet, wrapping at +-32768 (reference 1.5).

def test_counter_delta_plain():
    assert counter_delta(10, 3) == 7
    assert counter_delta(3, 10) == -7
    assert counter_delta(0, 0) == 0
    assert counter_delta(-500, 500) == -1000


def test_counter_delta_across_the_wrap():
    assert counter_delta(-32768, 32767) == 1
    assert counter_delta(32767, -32768) == -1
    assert counter_delta(-32700, 32700) == 136
    assert counter_delta(32700, -32700) == -136
    assert counter_delta(-32768 + 99, 32767 - 100) == 200


def test_counter_delta_matches_the_true_motion_for_any_short_move():
    rng = random.Random(4)

    def wrap(n):
        return (n + 32768) % 65536 - 32768
    for _ in range(2000):
        start, move = rng.randint(-10 ** 6, 10 ** 6), rng.randint(-32767, 32767)
        assert counter_delta(wrap(start + move), wrap(start)) == move


# ---------------------------------------------------------------------------------------------
# Odometry from the counters.

def _drive(odo, left_speed, right_speed, seconds, rate=50, start=(0, 0), t0=0.0,
           wrap=False):
    """Feeds readings every 1/rate s of integer counters (exact: speeds are multiples of
    rate); returns the last result."""
    def w(n):
        return (n + 32768) % 65536 - 32768 if wrap else n
    n = int(round(seconds * rate))
    dl, dr = left_speed // rate, right_speed // rate
    out = None
    for k in range(n + 1):
        out = odo.update(t0 + k / rate, w(start[0] + k * dl), w(start[1] + k * dr))
    return out


def test_odometry_first_reading_only_sets_the_reference(geo):
    odo = Odometry(geo, x=1.0, y=2.0, theta=0.5)
    assert odo.update(0.0, 12345, -3000) == (1.0, 2.0, 0.5, 0.0, 0.0)


def test_odometry_straight_line(geo):
    odo = Odometry(geo)
    x, y, th, v, w = _drive(odo, 500, 500, 2.0)
    assert x == pytest.approx(1000 * M_PER_STEP, abs=1e-12)        # 0.1257 m
    assert y == pytest.approx(0.0, abs=1e-12) and th == pytest.approx(0.0, abs=1e-12)
    assert v == pytest.approx(500 * M_PER_STEP) and w == pytest.approx(0.0, abs=1e-12)


def test_odometry_straight_line_from_a_heading(geo):
    odo = Odometry(geo, x=1.0, y=-1.0, theta=math.pi / 2)
    x, y, th, _, _ = _drive(odo, -250, -250, 2.0)
    assert x == pytest.approx(1.0, abs=1e-12)
    assert y == pytest.approx(-1.0 - 500 * M_PER_STEP, abs=1e-12)
    assert th == pytest.approx(math.pi / 2)


def test_odometry_turn_on_the_spot(geo):
    odo = Odometry(geo)
    x, y, th, v, w = _drive(odo, -200, 200, 1.0)
    expected = 2 * 200 * M_PER_STEP / L                       # (dR - dL) / L
    assert th == pytest.approx(expected, abs=1e-12)
    assert x == pytest.approx(0.0, abs=1e-12) and y == pytest.approx(0.0, abs=1e-12)
    assert v == pytest.approx(0.0, abs=1e-12) and w == pytest.approx(expected, rel=1e-9)


def test_odometry_heading_stays_wrapped(geo):
    odo = Odometry(geo)
    _, _, th, _, _ = _drive(odo, -1000, 1000, 3.0)           # 3 x 2.37 rad = 7.1 rad
    true = 3.0 * 2 * 1000 * M_PER_STEP / L
    assert -math.pi <= th <= math.pi
    assert math.cos(th) == pytest.approx(math.cos(true), abs=1e-9)
    assert math.sin(th) == pytest.approx(math.sin(true), abs=1e-9)


def test_odometry_arc_matches_the_analytic_circle(geo):
    odo = Odometry(geo)
    T = 3.0
    x, y, th, v, w = _drive(odo, 400, 600, T)
    v_true = 0.5 * (400 + 600) * M_PER_STEP
    w_true = (600 - 400) * M_PER_STEP / L
    xa = v_true / w_true * math.sin(w_true * T)
    ya = v_true / w_true * (1 - math.cos(w_true * T))
    assert math.hypot(x - xa, y - ya) < 1e-5
    assert th == pytest.approx(w_true * T, abs=1e-9)
    assert v == pytest.approx(v_true) and w == pytest.approx(w_true)


@pytest.mark.parametrize('speeds,start', [((1000, 1000), (32000, 32500)),
                                          ((-1000, -800), (-32000, -32300)),
                                          ((600, 1000), (32600, 32700)),
                                          ((-1000, 1000), (-32700, 32700))])
def test_odometry_across_the_counter_wrap_equals_no_wrap(geo, speeds, start):
    """Counters passed as the firmware sends them (int16, wrapped) give the same pose."""
    plain = _drive(Odometry(geo), *speeds, 2.0, start=(0, 0))
    wrapped_odo = Odometry(geo)
    wrapped = _drive(wrapped_odo, *speeds, 2.0, start=start, wrap=True)
    # the counters really did wrap
    l_end, r_end = start[0] + 2 * speeds[0], start[1] + 2 * speeds[1]
    assert not (-32768 <= l_end <= 32767 and -32768 <= r_end <= 32767)
    assert wrapped == pytest.approx(plain, abs=1e-12)
    assert plain[0] != 0.0 or plain[2] != 0.0
