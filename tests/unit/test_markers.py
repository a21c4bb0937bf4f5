"""Tests of formation_sim.markers: what the team monitor (nodes/monitor) draws in rviz."""
import math
from types import SimpleNamespace

import pytest
from geometry_msgs.msg import Point
from visualization_msgs.msg import Marker

from formation_control.colours import NO_ROLE_COLOUR, ROLE_COLOURS, role_colour
from formation_control.trajectories import make_trajectory
from formation_sim import markers as mk


def test_role_colour_cycles_through_the_roles_and_greys_no_role():
    assert role_colour(0) == (1.0, 0.8, 0.0)
    assert role_colour(len(ROLE_COLOURS) + 1) == ROLE_COLOURS[1]
    assert role_colour(-1) == NO_ROLE_COLOUR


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


# -- the monitor's Marker messages ----------------------------------------------------------
ROSTER = ['robot0', 'robot1', 'robot2', 'robot3', 'robot4']
RR = 0.105


def region(obstacle):
    """A stand-in for the avoider's Ri = Ro + Rr + delta (delta = 0.2), 0.01 more for a
    'failed' obstacle so that the tests see which kind was asked for."""
    return obstacle.radius + RR + 0.2 + (0.01 if obstacle.kind == 'failed' else 0.0)


def rgba(m):
    return (m.color.r, m.color.g, m.color.b, m.color.a)


def trails_of(**points):
    trails = {r: mk.Trail(10) for r in ROSTER}
    for r, pts in points.items():
        for k, (x, y) in enumerate(pts):
            trails[r].add(float(k), x, y, 0.0, (None, Point(x, y, mk.TRAIL_Z)))
    return trails


def test_scene_reference_obstacles_and_regions_of_influence():
    ref = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)]
    out = mk.scene_markers(ref, [(5.0, 5.0, 0.14), (1.0, -1.0, 0.3)], region)
    assert [(m.ns, m.id, m.type) for m in out] == [
        ('reference', 0, Marker.LINE_STRIP), ('obstacles', 0, Marker.CYLINDER),
        ('influence', 0, Marker.LINE_STRIP), ('obstacles', 1, Marker.CYLINDER),
        ('influence', 1, Marker.LINE_STRIP)]
    assert [(p.x, p.y, p.z) for p in out[0].points] == [(0, 0, 0.001), (1, 0, 0.001), (1, 1, 0.001)]
    assert out[0].scale.x == 0.04 and rgba(out[0]) == pytest.approx(mk.REFERENCE_COLOUR + (1.0,))
    body, ring = out[1], out[2]
    assert (body.pose.position.x, body.pose.position.y, body.pose.position.z) == (5.0, 5.0, 0.05)
    assert (body.scale.x, body.scale.y, body.scale.z) == pytest.approx((0.28, 0.28, 0.1))
    assert rgba(body) == pytest.approx(mk.OBSTACLE_COLOUR + (1.0,))
    assert all(math.hypot(p.x - 5, p.y - 5) == pytest.approx(0.14 + RR + 0.2) for p in ring.points)
    assert rgba(ring) == pytest.approx(mk.INFLUENCE_COLOUR + (0.6,)) and ring.scale.x == 0.02
    assert all(m.action == Marker.ADD and m.pose.orientation.w == 1.0 for m in out)


def test_failed_robot_markers():
    disc, cross, label, ring = mk.failed_markers('robot0', 1.0, 2.0, RR, 0.5, [10, 11, 12, 13])
    assert [m.id for m in (disc, cross, label, ring)] == [10, 11, 12, 13]
    assert {m.ns for m in (disc, cross, label, ring)} == {'failed'}
    assert disc.type == Marker.CYLINDER and disc.pose.position.z == 0.04
    assert rgba(disc) == pytest.approx(mk.FAILED_COLOUR + (1.0,)) and disc.scale.z == 0.02
    assert cross.type == Marker.LINE_LIST and len(cross.points) == 4
    assert rgba(cross) == pytest.approx(mk.CROSS_COLOUR + (1.0,))
    assert cross.scale.x == pytest.approx(0.4 * RR) and cross.points[0].z == 0.06
    assert label.text == 'robot0 failed' and label.pose.position.y == pytest.approx(2 + 3 * RR)
    assert label.scale.z == pytest.approx(0.21)
    assert rgba(label)[:3] == pytest.approx(mk.CROSS_COLOUR)
    assert all(math.hypot(p.x - 1, p.y - 2) == pytest.approx(0.5) for p in ring.points)


def by_key(markers):
    return {(m.ns, m.id): m for m in markers}


def test_team_markers_before_any_table():
    poses = {'robot0': (1.0, 4.0, 0.0, 0.0)}
    out = by_key(mk.team_markers(ROSTER, poses, None, trails_of(), RR, region))
    assert out[('leader', 0)].action == Marker.DELETE          # no table: no leader yet
    assert all(out[('trails', i)].action == Marker.DELETE for i in range(5))   # < 2 poses
    assert all(out[('failed', j)].action == Marker.DELETE for j in range(50) if j % 10 < 4)
    assert len(out) == 1 + 5 + 20


def test_team_markers_leader_ring_trails_and_a_failed_robot():
    table = SimpleNamespace(slots=['robot1', 'robot2', 'robot3', ''], standby=['robot4'])
    poses = {'robot0': (9.0, 3.0, -1.0, 0.0), 'robot1': (9.0, 4.0, 0.0, 0.0)}
    trails = trails_of(robot0=[(0, 0), (1, 0)], robot1=[(0, 1), (1, 1), (2, 1)])
    out = by_key(mk.team_markers(ROSTER, poses, table, trails, RR, region))
    ring = out[('leader', 0)]
    assert ring.action == Marker.ADD and len(ring.points) == 33
    assert all(math.hypot(p.x - 4.0, p.y) == pytest.approx(1.7 * RR) for p in ring.points)
    assert rgba(ring) == pytest.approx(ROLE_COLOURS[0] + (1.0,))
    # robot0 failed (neither in a slot nor on standby): grey trail, its four markers at 10 * 0
    assert rgba(out[('trails', 0)]) == pytest.approx(mk.FAILED_COLOUR + (0.5,))
    assert [(p.x, p.y, p.z) for p in out[('trails', 0)].points] == [(0, 0, mk.TRAIL_Z),
                                                                     (1, 0, mk.TRAIL_Z)]
    assert rgba(out[('trails', 1)]) == pytest.approx(ROLE_COLOURS[0] + (0.5,))   # leader
    assert out[('failed', 0)].action == Marker.ADD
    assert (out[('failed', 0)].pose.position.x, out[('failed', 0)].pose.position.y) == (3.0, -1.0)
    assert out[('failed', 2)].text == 'robot0 failed'
    assert all(math.hypot(p.x - 3.0, p.y + 1.0) == pytest.approx(RR + RR + 0.2 + 0.01)
               for p in out[('failed', 3)].points)       # Ri of a 'failed' obstacle of radius Rr
    assert out[('trails', 4)].action == Marker.DELETE and out[('failed', 40)].action == \
        Marker.DELETE                                      # on standby: not failed


def test_a_failed_robot_without_a_pose_is_not_drawn():
    table = SimpleNamespace(slots=['robot1', 'robot2', 'robot3', 'robot4'], standby=[])
    out = by_key(mk.team_markers(ROSTER, {}, table, trails_of(), RR, region))
    assert out[('failed', 0)].action == Marker.DELETE and out[('leader', 0)].action == Marker.DELETE
