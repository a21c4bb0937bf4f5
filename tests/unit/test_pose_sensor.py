"""formation_sim.pose_sensor: the simulator's imitation of the overhead camera, without ROS."""
import math

import numpy as np
import pytest

from formation_sim.pose_sensor import PoseSensor

NAMES = ['robot0', 'robot1', 'robot2']
TRUE = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 0.5], [-1.0, 0.5, -3.0]])


def measured(sensor, t, poses=TRUE):
    sensor.sample(t, poses)
    return sensor.release(t)


def test_without_noise_the_measurement_is_the_true_pose_stamped_when_taken():
    out = measured(PoseSensor(NAMES), 1.25)
    assert [(s.index, s.robot) for s in out] == list(enumerate(NAMES))
    assert all(s.stamp == 1.25 for s in out)
    assert np.array_equal([(s.x, s.y, s.theta) for s in out], TRUE)
    assert all(type(v) is float for s in out for v in (s.x, s.y, s.theta))


def test_noise_has_the_configured_spread_and_no_bias():
    sensor = PoseSensor(NAMES, noise_xy=0.02, noise_theta=math.radians(3), seed=7)
    err = []
    for k in range(2000):
        err += [(s.x - TRUE[s.index, 0], s.y - TRUE[s.index, 1], s.theta - TRUE[s.index, 2])
                for s in measured(sensor, 0.1 * k)]
    err = np.array(err)                  # 6000 samples: std known to about 1 %
    assert err.std(axis=0) == pytest.approx([0.02, 0.02, math.radians(3)], rel=0.05)
    assert np.all(np.abs(err.mean(axis=0)) < 3 * err.std(axis=0) / math.sqrt(len(err)) + 1e-12)
    assert abs(np.corrcoef(err[:, 0], err[:, 1])[0, 1]) < 0.05   # x and y drawn independently


def test_only_the_noisy_components_move():
    out = measured(PoseSensor(NAMES, noise_xy=0.0, noise_theta=0.1, seed=1), 0.0)
    assert [(s.x, s.y) for s in out] == [tuple(p[:2]) for p in TRUE]
    assert all(s.theta != TRUE[s.index, 2] for s in out)


def test_same_seed_same_measurements_and_the_stream_is_seed_plus_one():
    a, b, c = (PoseSensor(NAMES, 0.01, 0.02, dropout=0.2, seed=s) for s in (3, 3, 4))
    runs = [[tuple(s) for k in range(50) for s in measured(x, 0.1 * k)] for x in (a, b, c)]
    assert runs[0] == runs[1]
    assert runs[0] != runs[2]
    # The draw order of the simulator's releases so far (x, y noise, then theta, then dropout)
    # from numpy's generator seeded with seed + 1: seeded runs reproduce the earlier ones.
    rng = np.random.default_rng(3 + 1)
    xy, th = rng.normal(0.0, 0.01, (3, 2)), rng.normal(0.0, 0.02, 3)
    lost = rng.random(3) < 0.2
    first = [s for s in runs[0] if s[0] == 0.0]
    assert [s[1] for s in first] == [i for i in range(3) if not lost[i]]
    for s in first:
        assert (s[3], s[4], s[5]) == tuple(TRUE[s[1]] + np.r_[xy[s[1]], th[s[1]]])


def test_latency_releases_each_measurement_once_in_the_order_taken():
    sensor = PoseSensor(['r'], latency=0.25)
    for t in (0.0, 0.1, 0.2):
        sensor.sample(t, [[t, 0.0, 0.0]])
    assert sensor.release(0.2) == [] and sensor.pending == 3
    assert [s.stamp for s in sensor.release(0.25)] == [0.0]
    assert [(s.stamp, s.x) for s in sensor.release(0.5)] == [(0.1, 0.1), (0.2, 0.2)]
    assert sensor.release(10.0) == [] and sensor.pending == 0


def test_a_measurement_due_at_t_is_released_at_t_despite_rounding():
    sensor = PoseSensor(['r'], latency=0.1)
    sensor.sample(0.2, [[0.0, 0.0, 0.0]])     # due at 0.2 + 0.1 = 0.30000000000000004
    assert len(sensor.release(0.3)) == 1


def test_dropout_loses_that_fraction_of_the_samples():
    sensor = PoseSensor(NAMES, dropout=0.3, seed=11)
    got = sum(len(measured(sensor, 0.1 * k)) for k in range(2000))
    assert got / 6000.0 == pytest.approx(0.7, abs=0.03)
    assert sum(len(measured(PoseSensor(NAMES, dropout=1.0), 0.1 * k)) for k in range(20)) == 0


def test_drop_localization_for_a_duration_and_until_restored():
    sensor = PoseSensor(NAMES)
    seen = {}
    for k in range(25):
        t = round(0.1 * k, 1)
        if t == 1.0:
            assert sensor.drop('robot1', t, 0.5) == 1.5
        seen[t] = {s.robot for s in measured(sensor, t)}
    assert all(seen[t] == set(NAMES) for t in seen if not 1.0 <= t < 1.5)
    assert all(seen[t] == {'robot0', 'robot2'} for t in (1.0, 1.2, 1.4))
    assert sensor.drop('robot2', 3.0) == math.inf      # no duration: until restored
    assert {s.robot for s in measured(sensor, 1000.0)} == {'robot0', 'robot1'}
    sensor.restore('robot2')
    assert {s.robot for s in measured(sensor, 1000.1)} == set(NAMES)


def test_a_drop_does_not_recall_measurements_already_taken():
    sensor = PoseSensor(['r'], latency=0.2)
    sensor.sample(0.0, [[0.0, 0.0, 0.0]])
    sensor.drop('r', 0.1, 1.0)
    sensor.sample(0.1, [[0.0, 0.0, 0.0]])
    assert [s.stamp for s in sensor.release(1.0)] == [0.0]
