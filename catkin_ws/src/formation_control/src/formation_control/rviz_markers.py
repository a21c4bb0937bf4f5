"""visualization_msgs/Marker building for rviz, shared by the controller and the team monitor.

Every marker is in the fixed frame ``world`` (INTERFACE.md). An ADD marker always carries a unit
quaternion (identity unless a heading is given): rviz puts a display in Warn on a zero one.
Lengths m, angles rad (heading about z, REP 103), colours RGB in 0-1.

``robot_markers`` is what each controller draws of its robot on ``/team/markers`` (namespace =
robot): its disc and label in its role's colour (``colours``), its desired slot and, while it
avoids, its active limit cycle (thesis eq. 3.13 - 3.14: the circle of radius Rc round the
obstacle). The team monitor draws the scene and the failed robots with the same builders.

Imports message classes only, never rospy: the markers can be checked without a master.
"""
import math

from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from formation_control.colours import role_colour

FRAME = 'world'
CYCLE_COLOUR = (1.0, 0.2, 0.2)    # the active limit cycle (alpha 0.9)
CYCLE_SIDES = 48                  # the limit cycle's polygon (7.5 deg per side)


def ring_points(x, y, radius, n=64):
    """A closed polygon of ``n`` sides around (x, y) (n + 1 points, last = first)."""
    return [(x + radius * math.cos(2 * math.pi * k / n), y + radius * math.sin(2 * math.pi * k / n))
            for k in range(n + 1)]


def colour(rgb, alpha=1.0):
    return ColorRGBA(rgb[0], rgb[1], rgb[2], alpha)


def marker(ns, mid, mtype, rgb=(1.0, 1.0, 1.0), alpha=1.0, points=None, z=0.0, width=None):
    """An ADD marker in ``world`` with identity orientation; ``points`` (x, y) for lines,
    placed at height ``z``; ``width`` = line width [m]."""
    m = Marker(ns=ns, id=mid, type=mtype, action=Marker.ADD, color=colour(rgb, alpha))
    m.header.frame_id = FRAME
    m.pose.orientation.w = 1.0
    if points is not None:
        m.points = [Point(x, y, z) for x, y in points]
    if width is not None:
        m.scale.x = width
    return m


def delete(ns, mid):
    """Removes marker (ns, mid) from rviz."""
    m = Marker(ns=ns, id=mid, action=Marker.DELETE)
    m.header.frame_id = FRAME
    m.pose.orientation.w = 1.0
    return m


def place(m, x, y, z=0.0, theta=None):
    """Put ``m`` (a Marker, or any message with a ``pose``: PoseStamped) at (x, y, z), heading
    ``theta`` about z when given; returns m."""
    m.pose.position.x, m.pose.position.y, m.pose.position.z = x, y, z
    if theta is not None:
        m.pose.orientation.z, m.pose.orientation.w = math.sin(theta / 2), math.cos(theta / 2)
    return m


def disc(ns, mid, x, y, radius, height, rgb, alpha=1.0, z=0.0, theta=None):
    """A CYLINDER of ``radius`` and ``height`` centred at (x, y, z)."""
    m = place(marker(ns, mid, Marker.CYLINDER, rgb, alpha), x, y, z, theta)
    m.scale.x = m.scale.y = 2 * radius
    m.scale.z = height
    return m


def text(ns, mid, x, y, z, size, label, rgb, alpha=1.0):
    """A TEXT_VIEW_FACING ``label`` of height ``size`` at (x, y, z)."""
    m = place(marker(ns, mid, Marker.TEXT_VIEW_FACING, rgb, alpha), x, y, z)
    m.scale.z = size
    m.text = label
    return m


def ring(ns, mid, x, y, radius, rgb, alpha, width, z=0.0, n=64):
    """A LINE_STRIP circle (``ring_points``) at height z."""
    return marker(ns, mid, Marker.LINE_STRIP, rgb, alpha, ring_points(x, y, radius, n), z, width)


def arrow(ns, mid, x, y, theta, length, width, rgb, alpha=1.0):
    """An ARROW from (x, y) along ``theta``, ``width`` its shaft's and head's diameter."""
    m = place(marker(ns, mid, Marker.ARROW, rgb, alpha), x, y, 0.0, theta)
    m.scale.x, m.scale.y, m.scale.z = length, width, width
    return m


def marker_array(markers, stamp, lifetime=None):
    """A MarkerArray of ``markers`` stamped ``stamp`` (rospy.Time), each living ``lifetime``
    (rospy.Duration; None: until replaced)."""
    for m in markers:
        m.header.stamp = stamp
        if lifetime is not None:
            m.lifetime = lifetime
    return MarkerArray(markers)


def robot_label(name, role):
    """'robot1 leader', 'robot1 role 2', 'robot1 no role'."""
    return '%s %s' % (name, 'leader' if role == 0 else 'role %d' % role if role > 0 else 'no role')


def robot_markers(name, pose, role, radius, ref=None, cycle=None):
    """A controller's own markers (namespace ``name``), in its role's colour (grey: no role).

    id 0: its disc (the leader's three times as tall), id 1: its label above it, id 2: its
    desired posture ``ref`` (trajectories.Reference) as a translucent arrow, id 3: the active
    limit ``cycle`` (limit_cycle.Cycle) as a red circle; 2 and 3 are DELETE without them.

    Parameters
    ----------
    name : str
    pose : (x, y, theta)
        The robot's pose [m, m, rad].
    role : int
        The role it acts on, -1 = none.
    radius : float
        Rr [m].
    """
    x, y, theta = pose
    rgb, d = role_colour(role), 2 * radius
    out = [disc(name, 0, x, y, radius, 0.06 if role == 0 else 0.02, rgb, theta=theta),
           text(name, 1, x, y + 1.5 * d, 0.1, max(0.08, d), robot_label(name, role), rgb)]
    out.append(arrow(name, 2, ref.x, ref.y, ref.theta, 1.5 * d, 0.3 * d, rgb, 0.5)
               if ref is not None else delete(name, 2))
    if cycle is not None:
        (cx, cy), rc = cycle.center, cycle.rc
        out.append(ring(name, 3, cx, cy, rc, CYCLE_COLOUR, 0.9, 0.2 * d, n=CYCLE_SIDES))
    else:
        out.append(delete(name, 3))
    return out
