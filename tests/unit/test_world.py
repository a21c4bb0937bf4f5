"""The simulator's physics (formation_control.kinematics, formation_sim.world), without ROS."""
import math
import subprocess
import sys

import numpy as np
import pytest

from formation_control import profiles
from formation_control.formation_controller import FormationController
from formation_control.kinematics import (integrate_unicycle, saturate_unicycle, saturate_wheels,
                                          unicycle_from_wheels, wheels_from_unicycle)
from formation_control.limit_cycle import LimitCycleAvoider
from formation_control.profiles import get_profile, load_profiles
from formation_sim.world import DiscObstacle, WheelNoise, World


def test_exact_integration_ends_on_the_analytic_pose():
    v, w, dt = 0.1, 0.5, 0.01
    x = y = th = 0.0
    for _ in range(1000):          # 10 s in 1000 steps
        x, y, th = integrate_unicycle(x, y, th, v, w, dt)
    T = 10.0
    xa, ya = v / w * math.sin(w * T), v / w * (1.0 - math.cos(w * T))
    assert math.hypot(x - xa, y - ya) < 1e-6
    assert th == pytest.approx(math.atan2(math.sin(w * T), math.cos(w * T)), abs=1e-9)


def test_integration_of_a_straight_segment_and_arrays():
    x, y, th = integrate_unicycle(np.zeros(3), np.zeros(3), np.array([0.0, math.pi / 2, 1.0]),
                                  np.array([1.0, 1.0, 0.0]), np.zeros(3), 2.0)
    assert np.allclose(x, [2.0, 0.0, 0.0]) and np.allclose(y, [0.0, 2.0, 0.0])


def test_integration_is_exact_for_floats_and_small_turn_rates():
    x, y, th = integrate_unicycle(0.0, 0.0, 0.0, 1.0, math.pi / 2, 1.0)   # quarter circle r 2/pi
    r = 2 / math.pi
    assert (x, y, th) == pytest.approx((r, r, math.pi / 2), abs=1e-12)
    small = integrate_unicycle(1.0, 1.0, 0.2, 0.5, 1e-9, 2.0)
    assert small == pytest.approx((1.0 + math.cos(0.2), 1.0 + math.sin(0.2), 0.2 + 2e-9),
                                  abs=1e-9)
    # small turn rates (both sides of sinc's series switch-over) match the closed form
    for w in (1.99e-4, 2.01e-4, 1e-6, -0.5e-6):
        x, y, th = integrate_unicycle(0.0, 0.0, 0.0, 1.0, w, 1.0)
        assert x == pytest.approx(math.sin(w) / w, abs=1e-14)
        assert y == pytest.approx(2 * math.sin(w / 2) ** 2 / w, abs=1e-14)
    # the heading comes back wrapped to (-pi, pi]
    assert integrate_unicycle(0.0, 0.0, 3.0, 0.0, 1.0, 1.0)[2] == pytest.approx(4.0 - 2 * math.pi)


def test_float_and_array_forms_agree():
    """One formula for the controllers (floats) and the simulator (arrays)."""
    rng = np.random.default_rng(0)
    x, y, th, v = (rng.uniform(-3, 3, 50) for _ in range(4))
    w = np.concatenate([rng.uniform(-5, 5, 45), [0.0, 1e-9, -1e-6, 1.5e-2, -2e-2]])
    got = integrate_unicycle(x, y, th, v, w, 0.01)
    for k in range(len(x)):
        one = integrate_unicycle(float(x[k]), float(y[k]), float(th[k]), float(v[k]),
                                 float(w[k]), 0.01)
        assert [a[k] for a in got] == pytest.approx(one, abs=1e-14)
    r, l = wheels_from_unicycle(v, w, 0.16)
    vb, wb = unicycle_from_wheels(r, l, 0.16)
    assert np.allclose(vb, v, atol=1e-15) and np.allclose(wb, w, atol=1e-13)
    rs, ls = saturate_wheels(r, l, 0.3)
    for k in range(len(x)):
        vs, ws = saturate_unicycle(float(v[k]), float(w[k]), 0.16, 0.3)
        assert wheels_from_unicycle(vs, ws, 0.16) == pytest.approx((rs[k], ls[k]), abs=1e-15)


def test_euler_would_miss_the_arc_by_far_more():
    """A control that the accuracy test can fail: one Euler step per 10 ms is off by >1e-4."""
    v, w, dt = 0.1, 0.5, 0.01
    x = y = th = 0.0
    for _ in range(1000):
        x, y, th = x + v * dt * math.cos(th), y + v * dt * math.sin(th), th + w * dt
    xa, ya = v / w * math.sin(5.0), v / w * (1.0 - math.cos(5.0))
    assert math.hypot(x - xa, y - ya) > 1e-4


def test_profiles_match_the_references():
    e = get_profile('epuck2')
    assert e.radius == 0.035 and e.axle == 0.053 and e.wheel_radius == pytest.approx(0.0205)
    assert e.wheel_limit == pytest.approx(1000 * math.pi * 0.041 / 1000)   # 0.1288 m/s
    assert e.wheel_clamp == pytest.approx(1100 * math.pi * 0.041 / 1000)
    g = get_profile('generic')
    assert (g.radius, g.axle, g.wheel_limit) == (0.105, 0.16, 0.30)
    with pytest.raises(ValueError, match='unknown robot profile'):
        get_profile('turtle')


def test_profile_file_rejects_unknown_keys(tmp_path):
    p = tmp_path / 'bad.yaml'
    p.write_text('x: {radius: 1, axle: 1, wheel_diameter: 1, wheel_limit: 1, colour: red}\n')
    with pytest.raises(ValueError, match='colour'):
        load_profiles(str(p))


GOOD = 'radius: 1, axle: 1, wheel_diameter: 1, wheel_limit: 1'
GAINS = 'gains: {eps: 0.5, b: 7, k: 1.1, v_avoid: 0.4, approach: 0.2, approach_share: 0.9}'


def test_default_gains_come_from_the_profiles_file(tmp_path, monkeypatch):
    g = get_profile('generic').gains
    assert g == {'eps': 0.5, 'b': 60.0, 'k': 1.8, 'v_avoid': 0.25, 'approach': 0.3,
                 'approach_share': 1.0}     # S4's
    assert get_profile('epuck2').gains == {'eps': 0.5, 'b': 6000.0, 'k': 2.2, 'v_avoid': 0.05,
                                           'approach': 0.05, 'approach_share': 0.8}  # S4's scaled
    p = tmp_path / 'profiles.yaml'
    p.write_text('generic: {%s, %s}\n' % (GOOD, GAINS))
    monkeypatch.setattr(profiles, '_CACHE', {})
    monkeypatch.setattr(profiles, 'load_profiles', lambda path=str(p): load_profiles(path))
    other = get_profile('generic')
    c = FormationController(other, None, [])
    assert (c.tracker.eps, c.tracker.b, c.avoider.k, c.avoider.v_nominal) == (0.5, 7.0, 1.1, 0.4)
    assert (c.approach.distance, c.approach.speed) == (0.2, 0.9 * other.max_v)
    a = LimitCycleAvoider.for_profile(other)
    assert (a.k, a.v_nominal) == (1.1, 0.4)
    # a scenario's controller: keys still override the profile's
    c = FormationController(other, None, [], {'eps': 0.8, 'v_avoid': 0.2, 'approach': 0})
    assert (c.tracker.eps, c.tracker.b, c.avoider.v_nominal) == (0.8, 7.0, 0.2)
    assert c.approach is None                   # approach: 0, eq. 3.12 alone (the thesis)


@pytest.mark.parametrize('gains, match', [
    ('{eps: 0.5, b: 7, k: 1.1, v_avoid: 0.4, approach: 1, approach_share: 1, kp: 3}',
     r"unknown gain key\(s\) \['kp'\]"),
    ('{eps: 0.5, b: 7, k: 1.1, approach: 1, approach_share: 1}',
     r"missing gain key\(s\) \['v_avoid'\]"),
    ('{eps: 0.5, b: 7, k: 1.1, v_avoid: 0.4, approach_share: 1}',
     r"missing gain key\(s\) \['approach'\]"),
    ('{eps: 0.5, b: 7, k: 1.1, v_avoid: -1, approach: 1, approach_share: 1}',
     'v_avoid: expected a finite number > 0'),
    ('{eps: 0.5, b: 7, k: 1.1, v_avoid: 0.4, approach: 1, approach_share: 1.5}',
     'approach_share: a share of the top speed, expected at most 1, got 1.5'),
    ('[0.9, 2]', 'expected a mapping'),
])
def test_profile_file_rejects_bad_gains_naming_file_and_key(tmp_path, gains, match):
    p = tmp_path / 'bad.yaml'
    p.write_text('x: {%s, gains: %s}\n' % (GOOD, gains))
    with pytest.raises(ValueError, match=match) as e:
        load_profiles(str(p))
    assert str(p) in str(e.value) and "profile 'x'" in str(e.value)
    p.write_text('x: {%s}\n' % GOOD)
    with pytest.raises(ValueError, match='missing key gains'):
        load_profiles(str(p))


def test_reverse_distance_comes_from_the_profiles_file(tmp_path):
    """The distance beyond which a robot must drive forward (``always: {max_reverse}``)."""
    assert get_profile('epuck2').reverse_distance == 0.1
    assert get_profile('generic').reverse_distance == 0.5
    p = tmp_path / 'p.yaml'
    p.write_text('x: {%s, %s}\ny: {%s, %s, reverse_distance: 0.3}\n' % (GOOD, GAINS, GOOD, GAINS))
    loaded = load_profiles(str(p))
    assert loaded['x'].reverse_distance == profiles.REVERSE_DISTANCE     # without the key
    assert loaded['y'].reverse_distance == 0.3


@pytest.mark.parametrize('value', ['0', '-0.1', 'far', '.nan', 'true'])
def test_profile_file_rejects_a_bad_reverse_distance(tmp_path, value):
    p = tmp_path / 'bad.yaml'
    p.write_text('x: {%s, %s, reverse_distance: %s}\n' % (GOOD, GAINS, value))
    with pytest.raises(ValueError, match='reverse_distance: expected a finite number > 0') as e:
        load_profiles(str(p))
    assert str(p) in str(e.value) and "profile 'x'" in str(e.value)


@pytest.mark.parametrize('v,w', [(1.0, 2.0), (-0.5, 4.0), (0.0, 10.0), (0.2, 0.1)])
def test_saturation_keeps_curvature_and_limits_each_wheel(v, w):
    p = get_profile('generic')
    vs, ws = p.saturate(v, w)
    r, l = p.wheels(vs, ws)
    assert max(abs(r), abs(l)) <= p.wheel_limit + 1e-12
    if v:
        assert ws / vs == pytest.approx(w / v)
    else:
        assert vs == 0
    r0, l0 = p.wheels(v, w)
    if max(abs(r0), abs(l0)) <= p.wheel_limit:
        assert (vs, ws) == (v, w)
    rr, ll = saturate_wheels(np.array([0.6, 0.1]), np.array([0.3, -0.2]), 0.3)
    assert np.allclose(rr, [0.3, 0.1]) and np.allclose(ll, [0.15, -0.2])


def make_world(n=1, **kw):
    return World(['robot%d' % i for i in range(n)], get_profile('generic'),
                 [(i * 1.0, 0.0, 0.0) for i in range(n)], **kw)


def test_world_applies_saturated_commands():
    w = make_world()
    w.set_command('robot0', 1.0, 1.0)
    w.step()
    v, om = w.applied[0]
    assert om / v == pytest.approx(1.0)
    assert max(abs(x) for x in w.wheels[0]) == pytest.approx(0.30)


def test_watchdog_stops_a_robot_and_can_be_disabled():
    for timeout, moving in ((0.5, False), (None, True)):
        w = make_world(cmd_timeout=timeout)
        w.set_command('robot0', 0.2, 0.0)
        for _ in range(100):            # 1 s, no new command
            w.step()
        assert (w.applied[0, 0] != 0.0) == moving


def test_non_finite_commands_are_refused_and_stop_the_robot():
    w = make_world()
    w.set_command('robot0', 0.2, 0.0)
    w.step()
    err = w.set_command('robot0', float('nan'), 0.0)
    assert 'non-finite' in err and 'robot0' in err
    assert w.set_command('robot0', 0.1, float('inf')) is not None
    w.step()
    assert tuple(w.applied[0]) == (0.0, 0.0)


def test_contacts_are_reported_once_and_counted():
    w = World(['a', 'b'], get_profile('generic'), [(0, 0, 0), (1.0, 0, math.pi)],
              obstacles=[DiscObstacle(0.5, 2.0, 0.2)], bounds=(-1, -1, 3, 1.5))
    events = []
    for _ in range(500):
        w.set_command('a', 0.2, 0.0)
        w.set_command('b', 0.2, 0.0)
        events += w.step()
    robot = [e for e in events if e.kind == 'robot']
    assert len(robot) == 1 and robot[0].distance < 0.21 and w.counts['robot'] == 1
    # turn a towards the obstacle and out of bounds
    w2 = World(['a'], get_profile('generic'), [(0.5, 1.0, math.pi / 2)],
               obstacles=[DiscObstacle(0.5, 2.0, 0.2)], bounds=(-1, -1, 3, 1.5))
    ev = []
    for _ in range(400):
        w2.set_command('a', 0.2, 0.0)
        ev += w2.step()
    kinds = [e.kind for e in ev]
    assert kinds.count('obstacle') == 1 and kinds.count('bounds') == 1
    assert w2.counts == {'robot': 0, 'obstacle': 1, 'bounds': 1}


def test_frozen_robot_ignores_commands():
    w = make_world()
    w.set_frozen('robot0')
    w.set_command('robot0', 0.2, 0.0)
    w.step()
    assert w.pose[0, 0] == 0.0


def test_wheel_noise_is_seeded_and_biased_per_robot():
    def run(seed):
        w = make_world(2, noise=WheelNoise(bias_std=0.01, factor_std=0.05, seed=seed))
        for _ in range(200):
            w.set_command('robot0', 0.2, 0.0)
            w.set_command('robot1', 0.2, 0.0)
            w.step()
        return w.pose.copy()
    a, b, c = run(1), run(1), run(2)
    assert np.array_equal(a, b) and not np.allclose(a, c)
    assert abs(a[0, 1]) > 1e-4   # a bias makes a straight command curve


def test_acceleration_limit():
    w = make_world(accel_limit=0.5)
    w.set_command('robot0', 0.3, 0.0)
    w.step()
    assert w.applied[0, 0] == pytest.approx(0.005)


def test_core_imports_without_rospy(tmp_path):
    """The ROS-free core must not import rospy (style guide: cores never import rospy); the
    generated messages and ros_node (how the nodes start rospy) are the ROS side."""
    code = ("import sys; sys.modules['rospy'] = None\n"
            "import importlib, pkgutil, formation_control\n"
            "for m in pkgutil.iter_modules(formation_control.__path__):\n"
            "    if m.name not in ('msg', 'srv', 'ros_node'):\n"
            "        importlib.import_module('formation_control.' + m.name)\n"
            "print('ok')\n")
    import os
    src = os.path.join(os.path.dirname(__file__), '..', '..', 'catkin_ws', 'src',
                       'formation_control', 'src')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         env=dict(os.environ, PYTHONPATH=src))
    assert out.returncode == 0 and out.stdout.strip() == 'ok', out.stderr
