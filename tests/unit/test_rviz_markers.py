"""formation_control.rviz_markers: the Marker messages the controllers and the monitor publish."""
import math
from types import SimpleNamespace

import pytest
from visualization_msgs.msg import Marker

from formation_control import rviz_markers as rm
from formation_control.colours import NO_ROLE_COLOUR, ROLE_COLOURS
from formation_control.limit_cycle import Cycle
from formation_control.trajectories import Reference

RR = 0.105


def rgba(m):
    return (m.color.r, m.color.g, m.color.b, m.color.a)


def quaternion(m):
    q = m.pose.orientation
    return (q.x, q.y, q.z, q.w)


def test_ring_points_close_on_the_circle():
    ring = rm.ring_points(1.0, 2.0, 0.5, n=16)
    assert len(ring) == 17 and ring[0] == pytest.approx(ring[-1])
    assert all(math.hypot(x - 1, y - 2) == pytest.approx(0.5) for x, y in ring)


def test_an_add_marker_has_a_unit_quaternion_and_the_world_frame():
    m = rm.marker('ns', 4, Marker.LINE_STRIP, (0.1, 0.2, 0.3), 0.5, [(1, 2), (3, 4)], z=0.2,
                  width=0.05)
    assert (m.ns, m.id, m.type, m.action) == ('ns', 4, Marker.LINE_STRIP, Marker.ADD)
    assert m.header.frame_id == 'world' and quaternion(m) == (0, 0, 0, 1.0)
    assert rgba(m) == pytest.approx((0.1, 0.2, 0.3, 0.5))
    assert [(p.x, p.y, p.z) for p in m.points] == [(1, 2, 0.2), (3, 4, 0.2)]
    assert m.scale.x == 0.05
    d = rm.delete('ns', 4)
    assert (d.ns, d.id, d.action, d.header.frame_id) == ('ns', 4, Marker.DELETE, 'world')


def test_place_with_a_heading():
    m = rm.place(rm.marker('ns', 0, Marker.ARROW), 1.0, 2.0, 0.3, math.pi / 2)
    assert (m.pose.position.x, m.pose.position.y, m.pose.position.z) == (1.0, 2.0, 0.3)
    assert quaternion(m) == pytest.approx((0, 0, math.sin(math.pi / 4), math.cos(math.pi / 4)))
    assert quaternion(rm.place(rm.marker('ns', 0, Marker.ARROW), 0, 0)) == (0, 0, 0, 1.0)


def test_disc_text_ring_arrow():
    d = rm.disc('n', 1, 1.0, 2.0, 0.2, 0.1, (1, 0, 0), z=0.05)
    assert d.type == Marker.CYLINDER and (d.scale.x, d.scale.y, d.scale.z) == (0.4, 0.4, 0.1)
    assert d.pose.position.z == 0.05
    t = rm.text('n', 2, 1.0, 2.0, 0.1, 0.2, 'hello', (1, 1, 1))
    assert t.type == Marker.TEXT_VIEW_FACING and t.text == 'hello' and t.scale.z == 0.2
    r = rm.ring('n', 3, 0.0, 0.0, 1.0, (1, 1, 1), 0.6, 0.02, z=0.002, n=8)
    assert len(r.points) == 9 and r.points[0].z == 0.002 and r.scale.x == 0.02
    a = rm.arrow('n', 4, 1.0, 1.0, 0.0, 0.3, 0.06, (1, 1, 1), 0.5)
    assert (a.scale.x, a.scale.y, a.scale.z) == (0.3, 0.06, 0.06) and a.color.a == 0.5


def test_marker_array_stamps_every_marker():
    ms = [rm.marker('a', 0, Marker.CYLINDER), rm.delete('a', 1)]
    stamp, life = SimpleNamespace(name='stamp'), SimpleNamespace(name='life')
    arr = rm.marker_array(ms, stamp, life)
    assert [m.header.stamp for m in arr.markers] == [stamp, stamp]
    assert [m.lifetime for m in arr.markers] == [life, life]


# -- a controller's own markers -------------------------------------------------------------
def test_robot_markers_of_a_follower_without_reference():
    body, label, slot, cycle = rm.robot_markers('robot1', (1.0, 2.0, 0.5), 2, RR)
    assert [m.ns for m in (body, label, slot, cycle)] == ['robot1'] * 4
    assert [m.id for m in (body, label, slot, cycle)] == [0, 1, 2, 3]
    assert body.type == Marker.CYLINDER and body.action == Marker.ADD
    assert rgba(body) == rgba(label) == pytest.approx(ROLE_COLOURS[2] + (1.0,))
    assert (body.pose.position.x, body.pose.position.y, body.pose.position.z) == (1.0, 2.0, 0.0)
    assert quaternion(body) == pytest.approx((0, 0, math.sin(0.25), math.cos(0.25)))
    assert (body.scale.x, body.scale.y, body.scale.z) == pytest.approx((2 * RR, 2 * RR, 0.02))
    assert label.type == Marker.TEXT_VIEW_FACING and label.text == 'robot1 role 2'
    assert (label.pose.position.x, label.pose.position.y, label.pose.position.z) == \
        pytest.approx((1.0, 2.0 + 3 * RR, 0.1))
    assert label.scale.z == pytest.approx(0.21) and quaternion(label) == (0, 0, 0, 1.0)
    assert slot.action == Marker.DELETE and cycle.action == Marker.DELETE


def test_the_leader_is_taller_and_a_robot_without_role_grey():
    body, label = rm.robot_markers('robot0', (0, 0, 0), 0, RR)[:2]
    assert body.scale.z == 0.06 and label.text == 'robot0 leader'
    assert rgba(body) == pytest.approx(ROLE_COLOURS[0] + (1.0,))
    body, label = rm.robot_markers('robot4', (0, 0, 0), -1, RR)[:2]
    assert label.text == 'robot4 no role' and rgba(body) == pytest.approx(NO_ROLE_COLOUR + (1.0,))
    assert rm.robot_markers('r', (0, 0, 0), 7, RR)[0].color.r == ROLE_COLOURS[1][0]   # 7 mod 6


def test_robot_markers_desired_slot_and_limit_cycle():
    ref = Reference(3.0, 4.0, math.pi, 0.1, 0.0)
    cyc = Cycle(center=(5.0, 5.0), rc=0.4, s=-1, ri=0.5)
    _, _, slot, ring = rm.robot_markers('robot3', (1.0, 2.0, 0.0), 3, RR, ref, cyc)
    assert slot.type == Marker.ARROW and slot.action == Marker.ADD
    assert (slot.pose.position.x, slot.pose.position.y) == (3.0, 4.0)
    assert quaternion(slot) == pytest.approx((0, 0, 1.0, 0.0), abs=1e-12)
    assert (slot.scale.x, slot.scale.y, slot.scale.z) == pytest.approx((0.315, 0.063, 0.063))
    assert rgba(slot) == pytest.approx(ROLE_COLOURS[3] + (0.5,))
    assert ring.type == Marker.LINE_STRIP and ring.action == Marker.ADD
    assert rgba(ring) == pytest.approx((1.0, 0.2, 0.2, 0.9))
    assert ring.scale.x == pytest.approx(0.042)
    assert len(ring.points) == 49 and quaternion(ring) == (0, 0, 0, 1.0)
    assert all(math.hypot(p.x - 5.0, p.y - 5.0) == pytest.approx(0.4) and p.z == 0.0
               for p in ring.points)
    assert (ring.points[0].x, ring.points[0].y) == pytest.approx((5.4, 5.0))


def test_every_add_marker_has_a_unit_quaternion():
    """rviz puts the display in Warn on a zero quaternion (the label and the cycle have no
    heading of their own)."""
    ref = Reference(3.0, 4.0, -2.0)
    for m in rm.robot_markers('r', (1.0, 2.0, -3.0), 1, RR, ref, Cycle((0.0, 0.0), 0.3, 1, 0.4)):
        assert m.header.frame_id == 'world'
        assert sum(c * c for c in quaternion(m)) == pytest.approx(1.0)
