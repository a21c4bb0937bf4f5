"""Tests of formation_sim.markers: what the team monitor (nodes/monitor) draws in rviz."""
import ast
import math
import os

import pytest

from formation_sim import markers as mk
from formation_control.trajectories import make_trajectory

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CONTROLLER = os.path.join(ROOT, 'catkin_ws', 'src', 'formation_control', 'nodes', 'controller')


def test_role_colours_are_the_controllers():
    """The monitor colours trails like the controllers colour their discs: the same list."""
    with open(CONTROLLER) as f:
        tree = ast.parse(f.read())
    found = [ast.literal_eval(node.value) for node in tree.body if isinstance(node, ast.Assign)
             and any(getattr(t, 'id', None) == 'ROLE_COLOURS' for t in node.targets)]
    assert found == [mk.ROLE_COLOURS]


def test_role_colour():
    assert mk.role_colour(0) == (1.0, 0.8, 0.0)
    assert mk.role_colour(len(mk.ROLE_COLOURS) + 1) == mk.ROLE_COLOURS[1]
    assert mk.role_colour(-1) == mk.NO_ROLE_COLOUR


def test_circle_reference_is_one_closed_lap_on_the_circle():
    spec = {'type': 'circle', 'center': [1.0, -2.0], 'radius': 4.0, 'period': 180}
    pts = mk.reference_points(make_trajectory(spec), spec, duration=480)
    assert len(pts) == mk.PERIODIC_SAMPLES + 1
    assert pts[0] == pytest.approx(pts[-1], abs=1e-9)
    for x, y in pts:
        assert math.hypot(x - 1.0, y + 2.0) == pytest.approx(4.0, abs=1e-9)
    # one lap, not more: the angles cover 2 pi once, in equal steps
    angles = [math.atan2(y + 2.0, x - 1.0) for x, y in pts]
    steps = [(b - a + math.pi) % (2 * math.pi) - math.pi for a, b in zip(angles, angles[1:])]
    assert sum(steps) == pytest.approx(2 * math.pi, abs=1e-9)
    assert max(abs(s) for s in steps) == pytest.approx(2 * math.pi / mk.PERIODIC_SAMPLES)


def test_lemniscate_reference_closes():
    spec = {'type': 'lemniscate', 'center': [0, 0], 'a': 4.0, 'period': 240}
    pts = mk.reference_points(make_trajectory(spec), spec, duration=100)
    assert pts[0] == pytest.approx(pts[-1], abs=1e-9)
    assert max(x for x, _ in pts) == pytest.approx(4.0, abs=1e-3)     # half-width a
    assert min(x for x, _ in pts) == pytest.approx(-4.0, abs=1e-3)


def test_line_reference_covers_the_run():
    spec = {'type': 'line', 'start': [1, 1], 'heading_deg': 45, 'speed': 0.184}
    pts = mk.reference_points(make_trajectory(spec), spec, duration=100)
    assert pts[0] == pytest.approx((1.0, 1.0))
    end = 1 + 18.4 * math.cos(math.pi / 4)
    assert pts[-1] == pytest.approx((end, end))
    # a stopped line is a dot: the strip still has its points, all on the start
    still = {'type': 'line', 'start': [2, 3], 'heading_deg': 0, 'speed': 0.0}
    assert set(mk.reference_points(make_trajectory(still), still, 10)) == {(2.0, 3.0)}


def test_ring_and_cross():
    ring = mk.ring_points(1.0, 2.0, 0.5, n=16)
    assert len(ring) == 17 and ring[0] == pytest.approx(ring[-1])
    assert all(math.hypot(x - 1, y - 2) == pytest.approx(0.5) for x, y in ring)
    cross = mk.cross_points(1.0, 2.0, 0.1)
    assert len(cross) == 4       # two segments (LINE_LIST pairs) through the centre
    for a, b in (cross[:2], cross[2:]):
        assert ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) == pytest.approx((1.0, 2.0))
        assert math.hypot(b[0] - a[0], b[1] - a[1]) == pytest.approx(0.2 * math.sqrt(2))


def test_failed_robots_are_neither_in_a_slot_nor_on_standby():
    roster = ['robot0', 'robot1', 'robot2', 'robot3', 'robot4']
    assert mk.failed_robots(roster, ['robot1', 'robot2', 'robot3', ''], ['robot4']) == ['robot0']
    assert mk.failed_robots(roster, ['robot0', '', '', ''], []) == ['robot1', 'robot2', 'robot3',
                                                                    'robot4']
    assert mk.failed_robots(roster, roster[:4], ['robot4']) == []
    assert mk.role_of('robot2', ['robot1', 'robot2', '']) == 1
    assert mk.role_of('robot0', ['robot1', 'robot2', '']) == -1


def test_trail_is_bounded_and_skips_held_time():
    trail = mk.Trail(3)
    assert trail.add(0.0, 0, 0, 0)
    assert not trail.add(0.0, 5, 5, 0)     # time held: the same stamp is not kept twice
    for k in range(1, 6):
        assert trail.add(0.1 * k, k, 0, 0)
    assert len(trail) == 3
    assert trail.points() == [(3, 0), (4, 0), (5, 0)]     # the newest, oldest first
    assert trail.add(0.05, 9, 9, 0, 'msg')    # time went back (a new simulation): start again
    assert trail.points() == [(9, 9)]
    assert trail.items() == ['msg']
    with pytest.raises(ValueError):
        mk.Trail(0)
