"""What the team monitor draws in rviz: point lists, colours, failed robots, trails, markers.

``nodes/monitor`` publishes these; the geometry (point lists, which robots failed, trails) is
plain Python, and the visualization_msgs/Marker messages are built with
``formation_control.rviz_markers``, the builders the controllers draw themselves with (message
classes only, no rospy): everything here is tested without a master. Lengths m, angles rad,
times s.
"""
from collections import deque

from visualization_msgs.msg import Marker

from formation_control import rviz_markers as rm
from formation_control.colours import ROLE_COLOURS, role_colour
from formation_control.limit_cycle import Obstacle
from formation_control.rviz_markers import ring_points   # (also mk.ring_points)

FAILED_COLOUR = (0.45, 0.45, 0.45)   # a failed robot's disc
CROSS_COLOUR = (1.0, 0.15, 0.15)     # the X over it and its "failed" label (TF's x axes: 1, 0, 0)
REFERENCE_COLOUR = (0.85, 0.85, 0.85)
OBSTACLE_COLOUR = (0.55, 0.35, 0.2)
INFLUENCE_COLOUR = (1.0, 0.55, 0.0)  # rings of radius Ri (translucent in the monitor)

PERIODIC_SAMPLES = 180     # points over one period of a closed reference (2 deg of a circle)
LINE_SAMPLES = 50
TRAIL_Z = 0.003     # [m] heights keep the flat markers apart in the top-down view


def reference_points(trajectory, spec, duration):
    """(x, y) points of the reference path ``trajectory.sample(t)``.

    Closed references (circle, lemniscate: ``spec`` has a ``period``) are sampled over one
    period, first point repeated at the end so the strip closes; a line over the scenario's
    ``duration`` (what the leader covers in the run; at least 1 s so it is never a dot)."""
    if 'period' in spec:
        span, n = float(spec['period']), PERIODIC_SAMPLES
    else:
        span, n = max(float(duration), 1.0), LINE_SAMPLES
    pts = []
    for k in range(n + 1):
        ref = trajectory.sample(span * k / n)
        pts.append((ref.x, ref.y))
    return pts


def cross_points(x, y, half):
    """The two strokes of an X centred on (x, y), as LINE_LIST point pairs."""
    return [(x - half, y - half), (x + half, y + half), (x - half, y + half), (x + half, y - half)]


def role_of(robot, slots):
    """The robot's role in a role table's ``slots`` (0 = leader), -1 when it has none."""
    slots = list(slots)
    return slots.index(robot) if robot in slots else -1


def failed_robots(roster, slots, standby):
    """Roster robots that the role table has neither in a slot nor on standby: failed (the role
    manager drops a robot from both when its heartbeats stop or it reports itself unhealthy)."""
    members = set(slots) | set(standby)
    return [r for r in roster if r not in members]


class Trail:
    """The last ``length`` poses (t, x, y, theta) of one robot, each with an optional ``item``
    (the monitor keeps the pose's ROS messages there, built once instead of every tick).

    A pose is kept only when its stamp is newer than the last one kept, so while simulated time
    is held the trail does not fill with copies; a stamp older than the last (time went back: a
    new simulation) starts the trail again."""

    def __init__(self, length):
        if int(length) < 1:
            raise ValueError('Trail: length must be >= 1, got %r' % (length,))
        self.poses = deque(maxlen=int(length))

    def add(self, t, x, y, theta, item=None):
        """Keep the pose if it is newer than the last one; returns whether it was kept."""
        if self.poses:
            last = self.poses[-1][0]
            if t < last:
                self.poses.clear()
            elif t == last:
                return False
        self.poses.append((t, x, y, theta, item))
        return True

    def points(self):
        """(x, y) of the kept poses, oldest first."""
        return [(x, y) for _, x, y, _, _ in self.poses]

    def items(self):
        """The kept poses' items, oldest first."""
        return [item for _, _, _, _, item in self.poses]

    def __len__(self):
        return len(self.poses)


# -- the monitor's markers ------------------------------------------------------------------
def scene_markers(reference, obstacles, region_radius):
    """The run's fixed scene: the reference path (``reference``: (x, y) points), the static
    obstacles (x, y, r) and their regions of influence Ri = Ro + Rr + delta (eq. 3.18;
    ``region_radius(Obstacle)``, the controllers' avoider's, so the drawn Ri is theirs)."""
    out = [rm.marker('reference', 0, Marker.LINE_STRIP, REFERENCE_COLOUR, 1.0, reference,
                     z=0.001, width=0.04)]
    for k, (x, y, r) in enumerate(obstacles):
        ri = region_radius(Obstacle('obstacle%d' % k, x, y, r))
        out.append(rm.disc('obstacles', k, x, y, r, 0.1, OBSTACLE_COLOUR, z=0.05))
        out.append(rm.ring('influence', k, x, y, ri, INFLUENCE_COLOUR, 0.6, 0.02, z=0.002))
    return out


def failed_markers(robot, x, y, radius, ri, ids):
    """Grey disc, red X, "failed" label and region of influence ``ri`` of a failed robot at
    (x, y), marker ids ``ids`` (four) of namespace 'failed' (drawn over any marker its
    controller left)."""
    cross = rm.marker('failed', ids[1], Marker.LINE_LIST, CROSS_COLOUR, 1.0,
                      cross_points(x, y, radius), z=0.06, width=0.4 * radius)
    return [rm.disc('failed', ids[0], x, y, radius, 0.02, FAILED_COLOUR, z=0.04), cross,
            rm.text('failed', ids[2], x, y + 3 * radius, 0.1, max(0.08, 2 * radius),
                    '%s failed' % robot, CROSS_COLOUR),
            rm.ring('failed', ids[3], x, y, ri, INFLUENCE_COLOUR, 0.6, 0.02, z=0.002)]


def team_markers(robots, poses, table, trails, radius, region_radius):
    """What changes per tick: a ring round the leader, every robot's trail in its role's
    colour (grey when failed) and each failed robot's markers (``failed_markers``) at its last
    pose; DELETE markers for what is not there (any more).

    Parameters
    ----------
    robots : list of str
        The roster (the marker ids follow its order).
    poses : dict
        robot -> (t, x, y, theta), the last ground truth.
    table : object with slots and standby, or None
        The newest role table; before one, nobody is failed.
    trails : dict
        robot -> Trail whose items are (PoseStamped, geometry_msgs/Point) pairs.
    radius : float
        Rr [m].
    region_radius : callable
        Obstacle -> Ri [m], the controllers' avoider's.
    """
    slots = list(table.slots) if table is not None else []
    failed = failed_robots(robots, slots, table.standby) if table is not None else []
    leader = slots[0] if slots and slots[0] in poses else None
    if leader:
        _, x, y, _ = poses[leader]
        out = [rm.marker('leader', 0, Marker.LINE_STRIP, ROLE_COLOURS[0], 1.0,
                         ring_points(x, y, 1.7 * radius, 32), z=0.03, width=0.3 * radius)]
    else:
        out = [rm.delete('leader', 0)]
    for i, r in enumerate(robots):
        rgb = FAILED_COLOUR if r in failed else role_colour(role_of(r, slots))
        if len(trails[r]) >= 2:
            line = rm.marker('trails', i, Marker.LINE_STRIP, rgb, 0.5, width=0.02)
            line.points = [pt for _, pt in trails[r].items()]
            out.append(line)
        else:
            out.append(rm.delete('trails', i))
        ids = [10 * i + k for k in range(4)]
        if r in failed and r in poses:
            _, x, y, _ = poses[r]
            ri = region_radius(Obstacle(r, x, y, radius, 'failed'))
            out.extend(failed_markers(r, x, y, radius, ri, ids))
        else:
            out.extend(rm.delete('failed', j) for j in ids)
    return out
