"""Tests of limit-cycle obstacle avoidance (formation_control.limit_cycle, eq. 3.13 - 3.19).

Closed-loop runs use an exact unicycle integrator written here (not the package's, so the test
does not share a bug with it) and the wheel saturation of the robot profile. Each scenario runs
once per module; ``pytest -s`` prints its figures:

    clear  = min over the run of Dj - (Ro + Rr) [m] (> 0: never in contact)
    avoid  = time spent avoiding [s]
    e_max  = largest position error |p - p_ref| after the last release [m]
    settle = time after which the error stays below 1 cm [s]
"""
import math
import random
from dataclasses import dataclass, field
from typing import List

import pytest

from formation_control.angles import wrap_angle
from formation_control.limit_cycle import (Decision, LimitCycleAvoider, Obstacle,
                                           _arc_distance, desired_heading, limit_cycle_field)
from formation_control.profiles import get_profile
from formation_control.trajectories import Circle, Line, Reference
from formation_control.tracking import TrackingController

DT = 0.01                       # control and integration step [s]
GENERIC = get_profile('generic')
EPUCK = get_profile('epuck2')


# ----------------------------------------------------------------------------- helpers
def integrate(x, y, th, v, w, dt):
    """Exact unicycle step at constant (v, w) (eq. 3.2): an arc, or a segment for w ~ 0."""
    if abs(w) < 1e-9:
        return x + v * dt * math.cos(th), y + v * dt * math.sin(th), th
    th1 = th + w * dt
    return (x + v / w * (math.sin(th1) - math.sin(th)),
            y - v / w * (math.cos(th1) - math.cos(th)), wrap_angle(th1))


@dataclass
class Run:
    """What a closed-loop run recorded."""
    name: str
    delta: float
    times: List[float] = field(default_factory=list)
    errors: List[float] = field(default_factory=list)      # |p - p_ref| [m]
    modes: List[tuple] = field(default_factory=list)       # (t, mode, obstacle, s) on change
    min_clearance: float = math.inf                         # min Dj - (Ro + Rr) [m]
    t_avoid: float = 0.0                                    # [s]

    def captures(self):
        return [m for m in self.modes if m[1] == 'avoiding']

    def releases(self):
        return [m[0] for k, m in enumerate(self.modes)
                if k > 0 and m[1] == 'tracking' and self.modes[k - 1][1] == 'avoiding']

    def window(self, t0, t1=math.inf):
        return [e for t, e in zip(self.times, self.errors) if t0 <= t <= t1]

    def settle(self, t0, t1=math.inf, tol=0.01):
        """First time in [t0, t1] after which the error stays below tol up to t1."""
        last_bad = None
        for t, e in zip(self.times, self.errors):
            if t0 <= t <= t1 and e >= tol:
                last_bad = t
        return t0 if last_bad is None else last_bad + DT

    def report(self, t1=math.inf):
        rel = self.releases()
        t_rel = rel[-1] if rel else 0.0
        after = self.window(t_rel, t1) or [float("nan")]
        print('\n%-34s clear %.4f m  avoid %5.2f s  captures %s  e_max after release %.4f m'
              '  settle < 1 cm at t = %.1f s  final e %.5f m'
              % (self.name, self.min_clearance, self.t_avoid,
                 [(round(t, 2), o, s) for t, _, o, s in self.captures()], max(after),
                 self.settle(t_rel, t1), self.window(0.0, t1)[-1]))


def simulate(name, trajectory, start, obstacles, profile, avoider, tracker, t_end, t0=0.0):
    """Hierarchical action selection (Algorithm 2): the avoider decides, the tracking
    controller (eq. 3.12) runs whenever the decision is 'tracking'."""
    x, y, th = start
    run = Run(name, avoider.delta)
    last = None
    for i in range(int(round((t_end - t0) / DT))):
        t = t0 + i * DT
        ref = trajectory.sample(t)
        decision = avoider.step((x, y, th), obstacles, ref)
        key = (decision.mode, decision.obstacle)
        if key != last:
            run.modes.append((round(t, 2), decision.mode, decision.obstacle,
                              decision.cycle.s if decision.cycle else None))
            last = key
        if decision.mode == 'tracking':
            v, w, _ = tracker.step((x, y, th), ref)
        else:
            v, w = decision.cmd
            run.t_avoid += DT
        v, w = profile.saturate(v, w)
        x, y, th = integrate(x, y, th, v, w, DT)
        for o in obstacles:
            run.min_clearance = min(run.min_clearance,
                                    math.hypot(x - o.x, y - o.y) - o.radius - profile.radius)
        ref1 = trajectory.sample(t + DT)
        run.times.append(t + DT)
        run.errors.append(math.hypot(ref1.x - x, ref1.y - y))
    return run


def follow_field(x, y, rc, s, form, length, steps=4000, gain=1.0):
    """Follow the field's direction at unit speed (what a robot does) for ``length`` [m];
    the final radius [m]. Midpoint rule."""
    ds = length / steps
    for _ in range(steps):
        fx, fy = limit_cycle_field(x, y, rc, s, form, gain)
        n = math.hypot(fx, fy)
        mx, my = x + 0.5 * ds * fx / n, y + 0.5 * ds * fy / n
        fx, fy = limit_cycle_field(mx, my, rc, s, form, gain)
        n = math.hypot(fx, fy)
        x, y = x + ds * fx / n, y + ds * fy / n
    return math.hypot(x, y)


# ----------------------------------------------------------------------------- validation
def test_obstacle_rejects_bad_kind_and_radius():
    with pytest.raises(ValueError, match='kind'):
        Obstacle('o', 0.0, 0.0, 0.1, 'wall')
    with pytest.raises(ValueError, match='radius'):
        Obstacle('o', 0.0, 0.0, -0.1)


@pytest.mark.parametrize('kwargs, match', [
    (dict(eps_c=0.2), 'eps_c < delta'),          # eq. 3.19: eps_c < delta
    (dict(eps_c=0.3), 'eps_c < delta'),
    (dict(form='polar'), 'form'),
    (dict(clear_margin=0.16), 'clear_margin'),   # keep-out disc must lie inside the cycle
    (dict(k=0.0), 'k'),
    (dict(back_deg=180.0), 'back_deg'),
    (dict(back_deg=0.0), 'back_deg'),
])
def test_avoider_validates_parameters(kwargs, match):
    params = dict(robot_radius=0.105, delta=0.2, eps_c=0.05)
    params.update(kwargs)
    with pytest.raises(ValueError, match=match):
        LimitCycleAvoider(**params)


def test_profile_defaults_scale_with_robot_radius():
    g = LimitCycleAvoider.for_profile(GENERIC)
    e = LimitCycleAvoider.for_profile(EPUCK)
    assert (g.k, e.k) == (1.8, 2.2)                               # thesis: sims / experiments
    assert (g.k, g.v_nominal) == (GENERIC.gains['k'], GENERIC.gains['v_avoid'])   # profiles.yaml
    assert (e.k, e.v_nominal) == (EPUCK.gains['k'], EPUCK.gains['v_avoid'])
    assert g.v_nominal < GENERIC.wheel_limit and e.v_nominal < EPUCK.wheel_limit
    assert g.delta == pytest.approx(2 * 0.105) and e.delta == pytest.approx(2 * 0.035)
    for a in (g, e):
        assert a.eps_c == pytest.approx(a.delta / 4) and a.hysteresis == pytest.approx(a.delta / 2)
        assert a.form == 'normalised' and not a.literal
    o = Obstacle('o', 0.0, 0.0, 0.14)
    assert g.region_radius(o) == pytest.approx(0.14 + 0.105 + 0.21)          # eq. 3.18
    assert g.cycle_radius(o) == pytest.approx(0.14 + 0.105 + 0.21 - 0.0525)  # eq. 3.19
    assert LimitCycleAvoider.for_profile(GENERIC, literal=True).form == 'printed'


# ----------------------------------------------------------------------------- the field
@pytest.mark.parametrize('form', ['printed', 'normalised'])
def test_field_on_cycle_is_tangent_clockwise_for_s_plus_one(form):
    rc = 0.7
    for a in (0.3, 2.0, -2.5):
        xs, ys = rc * math.cos(a), rc * math.sin(a)
        for s in (1, -1):
            fx, fy = limit_cycle_field(xs, ys, rc, s, form)
            assert xs * fx + ys * fy == pytest.approx(0.0, abs=1e-12)       # tangent
            assert math.copysign(1, xs * fy - ys * fx) == -s               # s = +1: clockwise


def test_normalised_form_is_printed_form_with_gain_over_rc_squared():
    rng = random.Random(1)
    for _ in range(50):
        rc, g = rng.uniform(0.05, 5.0), rng.uniform(0.2, 3.0)
        xs, ys = rng.uniform(-2, 2) * rc, rng.uniform(-2, 2) * rc
        assert limit_cycle_field(xs, ys, rc, -1, 'normalised', g) == pytest.approx(
            limit_cycle_field(xs, ys, rc, -1, 'printed', g / rc ** 2), rel=1e-12, abs=1e-15)


@pytest.mark.parametrize('form, rc', [('printed', 1.0), ('printed', 2.0),
                                      ('normalised', 0.1225), ('normalised', 0.4025),
                                      ('normalised', 4.0)])
@pytest.mark.parametrize('start', [0.2, 0.8, 1.3, 2.5])     # r0 / Rc: inside and outside
@pytest.mark.parametrize('s', [1, -1])
def test_field_converges_to_cycle_radius(form, rc, start, s):
    r = follow_field(start * rc * math.cos(0.4), start * rc * math.sin(0.4), rc, s, form,
                     length=25.0 * rc)
    assert abs(r - rc) < 1e-3 * rc


def test_printed_field_barely_converges_at_small_scale():
    """docs/thesis_model.md section 7: at Rc ~ 0.1 m the printed radial term is ~1e-2, so the
    robot keeps orbiting near its entry radius; the normalised form converges."""
    rc = 0.1225                                        # e-puck2 around an e-puck2
    length = 20.0 * rc                                 # ~80 s at 0.03 m/s
    r_printed = follow_field(1.14 * rc, 0.0, rc, -1, 'printed', length)
    r_normal = follow_field(1.14 * rc, 0.0, rc, -1, 'normalised', length)
    assert abs(r_printed - rc) > 0.4 * 0.14 * rc       # more than 40 % of the offset left
    assert abs(r_normal - rc) < 1e-4 * rc


@pytest.mark.parametrize('form', ['printed', 'normalised'])
def test_analytic_thd_dot_matches_finite_differences(form):
    rng = random.Random(7)
    h = 1e-6                                            # [s]
    checked = 0
    for _ in range(200):
        rc = rng.choice([0.12, 0.4, 1.0])
        s = rng.choice([1, -1])
        xs, ys = rng.uniform(-2, 2) * rc, rng.uniform(-2, 2) * rc
        if math.hypot(xs, ys) < 0.05 * rc:
            continue
        th, v = rng.uniform(-math.pi, math.pi), rng.uniform(0.02, 0.3)
        thd, thd_dot = desired_heading(xs, ys, th, v, rc, s, form)
        dx, dy = v * h * math.cos(th), v * h * math.sin(th)
        ahead = desired_heading(xs + dx, ys + dy, th, v, rc, s, form)[0]
        behind = desired_heading(xs - dx, ys - dy, th, v, rc, s, form)[0]
        fd = wrap_angle(ahead - behind) / (2 * h)
        assert thd_dot == pytest.approx(fd, rel=1e-5, abs=1e-6)
        checked += 1
    assert checked > 150


@pytest.mark.parametrize('profile, form, r0', [(GENERIC, 'normalised', 0.1),
                                               (GENERIC, 'normalised', 0.6),
                                               (GENERIC, 'printed', 0.6),
                                               (EPUCK, 'normalised', 0.03),
                                               (EPUCK, 'normalised', 0.2)])
def test_unicycle_orbit_converges_to_rc(profile, form, r0):
    """Orientation control w = thd' + k the at constant v, wheels saturated: the robot ends on
    the cycle, from inside and outside."""
    av = LimitCycleAvoider.for_profile(profile, form=form)
    o = Obstacle('o', 0.0, 0.0, profile.radius)
    rc = av.cycle_radius(o)
    x, y, th = r0, 0.0, 0.0
    for _ in range(int(40.0 / DT)):
        v, w = profile.saturate(*av.orbit_command((x, y, th), (0.0, 0.0), rc, -1))
        x, y, th = integrate(x, y, th, v, w, DT)
    assert abs(math.hypot(x, y) - rc) < 2e-3
    assert abs(wrap_angle(th - (math.atan2(y, x) + math.pi / 2))) < 0.05   # CCW tangent


def test_arc_distance_is_exact():
    rng = random.Random(3)
    for _ in range(200):
        x, y, th = rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-3, 3)
        kappa, length = rng.choice([0.0, rng.uniform(-8, 8)]), rng.uniform(0.1, 2.0)
        ox, oy = rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)
        sampled = math.inf
        for k in range(2001):
            sig = length * k / 2000
            if abs(kappa) < 1e-12:
                px, py = x + sig * math.cos(th), y + sig * math.sin(th)
            else:
                px = x + (math.sin(th + kappa * sig) - math.sin(th)) / kappa
                py = y - (math.cos(th + kappa * sig) - math.cos(th)) / kappa
            sampled = min(sampled, math.hypot(px - ox, py - oy))
        assert _arc_distance(x, y, th, kappa, length, ox, oy) == pytest.approx(sampled, abs=2e-4)


# ----------------------------------------------------------------------------- decisions
O1 = Obstacle('o1', 0.0, 0.0, 0.14)


def _ref(x, y, th=0.0, v=0.15, w=0.0):
    return Reference(x, y, th, v, w)


def test_decision_when_tracking_has_no_command():
    d = LimitCycleAvoider.for_profile(GENERIC).step((-3.0, 0.0, 0.0), [O1], _ref(-3.0, 0.0))
    assert d == Decision('tracking') and d.cmd is None and d.cycle is None


@pytest.mark.parametrize('pose, design, literal', [
    ((-0.40, 0.00, 0.0), 'avoiding', 'avoiding'),          # inside Ri, heading at it
    ((-0.50, 0.00, 0.0), 'tracking', 'tracking'),          # outside Ri (0.455 m)
    ((0.40, 0.00, 0.0), 'tracking', 'avoiding'),           # inside Ri, moving away
    ((-0.40, 0.00, math.pi / 2), 'tracking', 'avoiding'),  # inside Ri, moving across
    ((-0.30, -0.40, 0.0), 'tracking', 'tracking'),         # outside, passing (D = 0.5)
    ((-0.20, -0.40, 0.0), 'tracking', 'avoiding'),         # inside Ri, path clears Rk 0.35
    ((-0.20, -0.30, 0.0), 'avoiding', 'avoiding'),         # inside Ri, path enters Rk
])
def test_capture_only_when_the_obstacle_matters(pose, design, literal):
    ref = _ref(pose[0], pose[1], pose[2])
    d = LimitCycleAvoider.for_profile(GENERIC).step(pose, [O1], ref)
    assert d.mode == design
    assert LimitCycleAvoider.for_profile(GENERIC, literal=True).step(pose, [O1], ref).mode \
        == literal
    if d.mode == 'avoiding':
        assert d.obstacle == 'o1' and d.cycle.center == (0.0, 0.0)
        assert d.cycle.rc == pytest.approx(0.14 + 0.105 + 0.21 - 0.0525)
        assert d.v == pytest.approx(0.25)


def test_orbit_direction_turns_toward_the_reference():
    pose = (-0.42, 0.0, 0.0)
    for ry, s in ((0.6, 1), (-0.6, -1)):
        av = LimitCycleAvoider.for_profile(GENERIC)
        assert av.step(pose, [O1], _ref(-0.42, ry)).cycle.s == s      # left: clockwise
    # on the path: the side the heading already points to, then the thesis's s = -1
    av = LimitCycleAvoider.for_profile(GENERIC)
    assert av.step((-0.42, 0.0, 0.1), [O1], _ref(-0.42, 0.0)).cycle.s == 1
    av = LimitCycleAvoider.for_profile(GENERIC)
    assert av.step((-0.42, 0.0, -0.1), [O1], _ref(-0.42, 0.0)).cycle.s == -1
    # active team-mates: always counter-clockwise (thesis, dynamic obstacles)
    mate = Obstacle('robot1', 0.0, 0.0, 0.105, 'robot')
    av = LimitCycleAvoider.for_profile(GENERIC)
    assert av.step((-0.40, 0.0, 0.0), [mate], _ref(-0.40, 0.6)).cycle.s == -1
    # literal: counter-clockwise whatever the reference
    lit = LimitCycleAvoider.for_profile(GENERIC, literal=True)
    assert lit.step(pose, [O1], _ref(-0.42, 0.6)).cycle.s == -1


def test_release_then_hysteresis_then_rearm():
    av = LimitCycleAvoider.for_profile(GENERIC)
    ri, rc = av.region_radius(O1), av.cycle_radius(O1)
    assert av.step((-0.42, 0.0, 0.0), [O1], _ref(-0.42, 0.0)).mode == 'avoiding'
    s = av.direction
    # on the far side, reference clear ahead: released, the obstacle is disarmed
    d = av.step((rc, 0.0, -s * math.pi / 2), [O1], _ref(ri + 0.3, 0.0))
    assert d.mode == 'tracking' and 'o1' in av.disarmed
    # back inside Ri (but outside Rc) heading at it: no recapture (hysteresis)
    between = -0.5 * (ri + rc)
    assert av.step((between, 0.0, 0.0), [O1], _ref(between, 0.0)).mode == 'tracking'
    # safety net: inside Rc heading into the contact disc recaptures even when disarmed
    av2 = LimitCycleAvoider.for_profile(GENERIC)
    av2.disarmed.add('o1')
    assert av2.step((-0.9 * rc, 0.0, 0.0), [O1], _ref(0.0, 0.0)).mode == 'avoiding'
    # beyond Ri + h: re-armed; back inside Ri heading at it: captured again
    assert av.step((-(ri + av.hysteresis + 0.01), 0.0, 0.0), [O1], _ref(-1.0, 0.0)).mode \
        == 'tracking'
    assert not av.disarmed
    assert av.step((-0.42, 0.0, 0.0), [O1], _ref(-0.42, 0.0)).mode == 'avoiding'


def test_no_release_while_the_reference_is_behind_the_obstacle():
    av = LimitCycleAvoider.for_profile(GENERIC)
    av.step((-0.42, 0.0, 0.0), [O1], _ref(-0.42, 0.0))
    s = av.direction
    rc = av.cycle_radius(O1)
    for ref in (_ref(0.0, 0.0), _ref(-0.3, 0.0), _ref(-0.6, 0.0)):   # inside, ahead of it
        assert av.step((rc, 0.0, -s * math.pi / 2), [O1], ref).mode == 'avoiding'


def test_literal_sign_test_escape():
    """Algorithm 1: signs recorded on entry; tracking once BOTH differ; avoidance again as
    soon as one sign returns (the baseline's re-capture)."""
    av = LimitCycleAvoider.for_profile(GENERIC, literal=True)
    assert av.step((-0.40, -0.01, 0.0), [O1]).mode == 'avoiding'      # entry (-, -)
    assert av.step((-0.01, 0.40, 0.0), [O1]).mode == 'avoiding'       # (-, +): one differs
    assert av.step((0.40, 0.01, 0.0), [O1]).mode == 'tracking'        # (+, +): escaped
    assert av.step((0.40, -0.01, 0.0), [O1]).mode == 'avoiding'       # (+, -): captured again
    assert av.step((0.60, -0.01, 0.0), [O1]).mode == 'tracking'       # left Ri: record cleared
    assert av.step((0.40, -0.01, 0.0), [O1]).mode == 'avoiding'       # new entry (+, -)


def test_nearest_capturing_obstacle_wins():
    far = Obstacle('far', 0.0, 0.0, 0.14)
    near = Obstacle('near', 0.0, 0.25, 0.14)
    d = LimitCycleAvoider.for_profile(GENERIC).step((-0.40, 0.15, 0.0), [far, near],
                                                    _ref(-0.40, 0.15))
    assert d.obstacle == 'near'


# ----------------------------------------------------------------------------- scenarios
def s3_1(literal=False):
    av = LimitCycleAvoider.for_profile(GENERIC, k=1.8, literal=literal)
    return simulate('S3-1 literal' if literal else 'S3-1', Circle((7, 7), 4, 160),
                    (11.3, 6.8, math.radians(90)), [Obstacle('obstacle', 7, 11, 0.14)],
                    GENERIC, av, TrackingController(eps=0.9, b=2), 160.0)


@pytest.fixture(scope='module')
def run_s3_1():
    return s3_1()


@pytest.fixture(scope='module')
def run_s3_1_literal():
    return s3_1(literal=True)


def check_one_avoidance(run, obstacle):
    caps, rels = run.captures(), run.releases()
    assert len(caps) == 1 and caps[0][2] == obstacle, run.modes
    assert len(rels) == 1 and rels[0] > caps[0][0], run.modes
    return caps[0][0], rels[0]


def test_s3_1_avoids_and_returns_to_the_circle(run_s3_1):
    run = run_s3_1
    run.report()
    t_cap, t_rel = check_one_avoidance(run, 'obstacle')
    assert 30.0 < t_cap < 45.0                     # near (7, 11): a quarter lap, t ~ 40 s
    assert run.min_clearance > 0.4 * run.delta     # never closer than Ro + Rr (+ 8.4 cm)
    assert run.t_avoid < 8.0
    assert max(run.window(t_rel)) < 0.4
    assert max(run.window(100.0)) < 0.01           # back under 1 cm, and stays there
    assert run.errors[-1] < 1e-3


def test_s3_1_literal_baseline_works_but_passes_closer(run_s3_1_literal, run_s3_1):
    """The printed algorithm (CCW only, sign-test escape, printed field) also completes S3-1,
    as in the thesis (its Fig. 3.8). It escapes after a quarter turn, with the reference still
    inside the obstacle, and the tracking controller then drives past the obstacle inside Ri:
    its clearance is about half the design's."""
    run = run_s3_1_literal
    run.report()
    check_one_avoidance(run, 'obstacle')
    assert run.captures()[0][3] == -1
    assert run.min_clearance > 0.0
    assert run.min_clearance < 0.8 * run_s3_1.min_clearance
    assert max(run.window(100.0)) < 0.01


def test_s3_2_line_two_obstacles():
    av = LimitCycleAvoider.for_profile(GENERIC, k=1.8)
    run = simulate('S3-2', Line((1, 1), 45.0, 0.184), (0.5, 1.0, math.pi / 4),
                   [Obstacle('o55', 5, 5, 0.14), Obstacle('o1010', 10, 10, 0.14)],
                   GENERIC, av, TrackingController(eps=0.9, b=2), 100.0)
    run.report()
    assert [c[2] for c in run.captures()] == ['o55', 'o1010'], run.modes
    assert len(run.releases()) == 2
    assert run.min_clearance > 0.4 * run.delta
    assert max(run.window(95.0)) < 0.01
    # between the obstacles the robot is back on the line (under 1 cm for > 5 s)
    t_cap2 = run.captures()[1][0]
    assert run.settle(run.releases()[0], t_cap2) < t_cap2 - 5.0


def test_s3_3_circle_three_obstacles():
    av = LimitCycleAvoider.for_profile(GENERIC, k=1.8)
    obstacles = [Obstacle('o11_7', 11, 7, 0.14), Obstacle('o3_7', 3, 7, 0.14),
                 Obstacle('o7_3', 7, 3, 0.14)]
    run = simulate('S3-3', Circle((7, 7), 4, 160), (11.2, 6.5, math.radians(90)), obstacles,
                   GENERIC, av, TrackingController(eps=0.9, b=2), 160.0)
    caps = run.captures()
    # (11, 7) at the start, (3, 7) at t ~ 80 s, (7, 3) at t ~ 120 s, and (11, 7) again as
    # the lap closes at t = 160 s
    assert [c[2] for c in caps[:3]] == ['o11_7', 'o3_7', 'o7_3'], run.modes
    assert caps[0][0] < 1.0 and 70 < caps[1][0] < 80 and 110 < caps[2][0] < 120
    t_next = caps[3][0] if len(caps) > 3 else 160.0
    assert t_next > 150.0
    run.report(t1=t_next)
    assert run.min_clearance > 0.4 * run.delta
    t_rel = run.releases()[2]
    assert run.settle(t_rel, t_next) < t_next - 5.0   # under 1 cm before the next encounter
    assert max(run.window(60.0, caps[1][0])) < 0.01   # and between the encounters


@pytest.fixture(scope='module', params=['robot', 'failed'])
def run_e3_1(request):
    """E3-1: e-puck2 on the 0.4 m circle avoiding a static e-puck2 at (-0.18, -0.36), on the
    path at t ~ 122 s. Start (chosen) 1 cm off the reference. Run to 270 s (one lap and a
    half: the e-puck's tracking gains, a ~ 0.06 1/s, converge slowly; the next encounter is at
    t ~ 302 s)."""
    av = LimitCycleAvoider.for_profile(EPUCK, k=2.2, v_nominal=0.03)   # e3_1.yaml's
    return simulate('E3-1 (%s)' % request.param, Circle((0, 0), 0.4, 180),
                    (0.41, -0.01, math.radians(90)),
                    [Obstacle('robot1', -0.18, -0.36, 0.035, request.param)],
                    EPUCK, av, TrackingController(eps=0.9, b=10), 270.0)


def test_e3_1_epuck_avoids_static_epuck(run_e3_1):
    run = run_e3_1
    run.report()
    t_cap, t_rel = check_one_avoidance(run, 'robot1')
    assert 105.0 < t_cap < 120.0
    kind = run.name.split('(')[1][:-1]
    if kind == 'robot':
        assert run.captures()[0][3] == -1                     # team-mate: counter-clockwise
    assert run.min_clearance > 0.5 * run.delta                # > 3.5 cm from contact
    assert run.t_avoid < 25.0
    assert max(run.window(t_rel)) < 0.15
    assert max(run.window(240.0)) < 0.01


@pytest.mark.parametrize('offset, literal_avoids', [(0.505, False), (0.40, True)])
def test_passing_near_does_not_switch_to_avoidance(offset, literal_avoids):
    """A straight reference passing an obstacle at ``offset``: outside Ri (0.455 m), and
    inside Ri but clear of the keep-out disc Rk (0.35 m). The design keeps tracking in both;
    the literal algorithm switches whenever Dj <= Ri (documented baseline behaviour)."""
    obstacle = [Obstacle('side', 4.0, offset, 0.14)]
    line = Line((0.0, 0.0), 0.0, 0.184)
    run = simulate('pass at %.3f m' % offset, line, (0.0, 0.0, 0.0), obstacle, GENERIC,
                   LimitCycleAvoider.for_profile(GENERIC), TrackingController(0.9, 2), 40.0)
    assert run.captures() == [] and run.t_avoid == 0.0
    assert max(run.errors) < 1e-9
    assert run.min_clearance == pytest.approx(offset - 0.245, abs=1e-3)
    lit = simulate('pass (literal)', line, (0.0, 0.0, 0.0), obstacle, GENERIC,
                   LimitCycleAvoider.for_profile(GENERIC, literal=True),
                   TrackingController(0.9, 2), 40.0)
    assert bool(lit.captures()) is literal_avoids


def test_reference_beyond_a_failed_robot():
    """Thesis_model.md section 7: a follower whose reference lies beyond a failed robot on
    its path. Design: orbit chosen toward the reference, released once the way is clear. The
    literal algorithm also gets through here but cuts within a few cm of contact."""
    start = (4 * math.cos(-0.35), 4 * math.sin(-0.35), -0.35 + math.pi / 2)
    traj = Circle((0, 0), 3.5, 180, phase=math.radians(30))
    dead = [Obstacle('robot0', 4.0, 0.0, 0.105, 'failed')]
    runs = {}
    for literal in (False, True):
        runs[literal] = simulate('beyond failed (%s)' % ('literal' if literal else 'design'),
                                 traj, start, dead, GENERIC,
                                 LimitCycleAvoider.for_profile(GENERIC, literal=literal),
                                 TrackingController(0.9, 2), 40.0)
        runs[literal].report()
    design, literal = runs[False], runs[True]
    check_one_avoidance(design, 'robot0')
    assert design.min_clearance > 0.4 * design.delta
    assert design.errors[-1] < 0.01
    assert 0.0 < literal.min_clearance < 0.5 * design.min_clearance


def run_head_on(dy, literal):
    """Two robots whose references run through each other (lines 6 m apart, 0.15 m/s, meeting
    at t = 20 s); each sees the other as an obstacle of kind 'robot'. Min centre distance [m]."""
    trajs = [Line((0.0, 0.0), 0.0, 0.15), Line((6.0, dy), 180.0, 0.15)]
    poses = [(0.0, 0.0, 0.0), (6.0, dy, math.pi)]
    avoiders = [LimitCycleAvoider.for_profile(GENERIC, literal=literal) for _ in range(2)]
    tracker = TrackingController(0.9, 2)
    d_min, avoided = math.inf, [0.0, 0.0]
    for i in range(int(40.0 / DT)):
        cmds = []
        for k in (0, 1):
            other = poses[1 - k]
            mate = [Obstacle('robot%d' % (1 - k), other[0], other[1], GENERIC.radius, 'robot')]
            ref = trajs[k].sample(i * DT)
            d = avoiders[k].step(poses[k], mate, ref)
            if d.cmd is None:
                cmds.append(GENERIC.saturate(*tracker.step(poses[k], ref)[:2]))
            else:
                assert d.cycle.s == -1
                avoided[k] += DT
                cmds.append(GENERIC.saturate(*d.cmd))
        poses = [integrate(*poses[k], *cmds[k], DT) for k in (0, 1)]
        d_min = min(d_min, math.hypot(poses[0][0] - poses[1][0], poses[0][1] - poses[1][1]))
    return d_min, avoided


@pytest.mark.parametrize('dy', [0.0, -0.1])
def test_two_robots_head_on_pass_on_the_same_hand(dy):
    """Both orbit counter-clockwise (kind 'robot', thesis s = -1): each keeps the other on its
    left and they pass. The design keeps > 2 Rr + 3 cm; the literal algorithm (escape by the
    sign test) comes within 2 Rr + 0.1 cm head-on and touches at dy = -0.1 m."""
    d_min, avoided = run_head_on(dy, literal=False)
    lit_min, _ = run_head_on(dy, literal=True)
    print('\nhead-on dy %+.2f: min distance - 2 Rr: design %.4f m, literal %.4f m; '
          'avoiding %.2f / %.2f s' % (dy, d_min - 2 * GENERIC.radius,
                                     lit_min - 2 * GENERIC.radius, *avoided))
    assert d_min > 2 * GENERIC.radius + 0.03
    assert all(0.0 < a < 5.0 for a in avoided)
    assert lit_min < d_min


class Creeping:
    """A reference that moves in a straight line from (x, y) with heading th at speed v
    (v = 0: still): a slot that a failed robot's disc sweeps over, or one that stays on it."""

    def __init__(self, x, y, th, v):
        self.x, self.y, self.th, self.v = x, y, th, v

    def sample(self, t):
        return Reference(self.x + self.v * t * math.cos(self.th),
                         self.y + self.v * t * math.sin(self.th), self.th, self.v, 0.0)


def beside_run(ref_traj, start_phi, t_end):
    """An e-puck2 on the cycle round a failed e-puck2 at the origin (E4's delta 0.05), at
    polar angle ``start_phi`` [rad] heading at it (captured at once), its reference
    ``ref_traj``: the run and the avoider."""
    dead = [Obstacle('robot0', 0.0, 0.0, EPUCK.radius, 'failed')]
    av = LimitCycleAvoider.for_profile(EPUCK, delta=0.05)
    rc = av.cycle_radius(dead[0])
    start = (rc * math.cos(start_phi), rc * math.sin(start_phi), start_phi + math.pi)
    run = simulate('beside', ref_traj, start, dead, EPUCK, av,
                   TrackingController(EPUCK.gains['eps'], EPUCK.gains['b']), t_end)
    return run, av


def test_beside_a_slot_a_failed_robot_sweeps_out_of_the_robot_waits_then_joins_it():
    """e4_standby_six, the leader's failure: the slot (0.014 m/s) moves out of the failed
    robot's keep-out disc. The robot, on the cycle 45 deg before it (clockwise), stops at the
    cycle's point nearest the slot and joins it once it is clear; it does not pass the slot
    and go round the failed robot once more (which took 12 s more)."""
    av = LimitCycleAvoider.for_profile(EPUCK, delta=0.05)
    dead = Obstacle('robot0', 0.0, 0.0, EPUCK.radius, 'failed')
    rk = av.keep_out_radius(dead)
    slot = Creeping(0.04 * math.cos(-2.2), 0.04 * math.sin(-2.2), -2.2, 0.014)
    clear = (rk - 0.04) / 0.014                      # [s] the slot leaves Rk
    run, _ = beside_run(slot, -2.2 + math.radians(45), 30.0)
    run.report()
    assert run.errors[-1] < 0.005
    within = [t for t, e in zip(run.times, run.errors) if e < 0.01]
    assert within and within[0] < clear + 3.0, (within[:1], clear)
    assert run.min_clearance > 0.0


@pytest.mark.parametrize('side', [1, -1])
def test_beside_a_still_slot_on_a_failed_robot_the_robot_waits_at_its_nearest_point(side):
    """A slot that stays inside the keep-out disc (it creeps out at 0.5 mm/s, from 3 cm
    to 5 cm of the failed robot's centre): the robot goes the shorter way (reversing its
    orbit when the slot is behind it) to the cycle's point nearest the slot, and waits there,
    whichever side it starts on."""
    slot = Creeping(0.03, 0.0, 0.0, 0.0005)
    run, av = beside_run(slot, side * math.radians(100), 40.0)
    run.report()
    rc = av.cycle_radius(Obstacle('robot0', 0.0, 0.0, EPUCK.radius, 'failed'))
    for t in (30.0, 40.0):                       # at the cycle's point nearest the slot
        gap = rc - (0.03 + 0.0005 * t)
        assert run.window(t - 0.01, t)[-1] == pytest.approx(gap, abs=0.005)
    assert len(run.captures()) == 1 and not run.releases()
    assert run.min_clearance > 0.0


def test_a_reference_crossing_the_obstacle_or_a_team_mate_is_not_waited_for():
    av = LimitCycleAvoider.for_profile(EPUCK, delta=0.05)
    dead = Obstacle('robot0', 0.0, 0.0, EPUCK.radius, 'failed')
    mate = Obstacle('robot1', 0.0, 0.0, EPUCK.radius, 'robot')
    pose = (0.1, 0.0, -math.pi / 2)
    toward = Reference(-0.05, 0.0, 0.0, 0.014, 0.0)           # inside Rk, toward the centre
    away = Reference(-0.05, 0.0, math.pi, 0.014, 0.0)
    assert av.to_go(pose, dead, 1, toward) is None
    assert av.to_go(pose, dead, 1, away) == pytest.approx(-math.pi) or \
        av.to_go(pose, dead, 1, away) == pytest.approx(math.pi)
    assert av.to_go(pose, mate, 1, away) is None
    assert av.to_go(pose, dead, 1, Reference(-0.2, 0.0, math.pi, 0.014, 0.0)) is None   # clear
    assert LimitCycleAvoider.for_profile(EPUCK, delta=0.05, pace=False).to_go(
        pose, dead, 1, away) is None
    # clockwise (s = +1) goes toward decreasing angles: a slot 30 deg clockwise is ahead
    ahead = Reference(0.05 * math.cos(-0.5), 0.05 * math.sin(-0.5), -0.5, 0.0, 0.0)
    assert av.to_go((0.1, 0.0, -math.pi / 2), dead, 1, ahead) == pytest.approx(0.5)
    assert av.to_go((0.1, 0.0, math.pi / 2), dead, -1, ahead) == pytest.approx(-0.5)
