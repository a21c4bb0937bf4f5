"""What the team monitor draws in rviz, without ROS: point lists, colours, failed robots, trails.

``nodes/monitor`` turns these into visualization_msgs/Marker and nav_msgs/Path messages; keeping
the geometry here lets it be tested without a master. Lengths m, angles rad, times s.
"""
import math
from collections import deque

from formation_control.colours import NO_ROLE_COLOUR, ROLE_COLOURS, role_colour  # noqa: F401 (re-exported)

FAILED_COLOUR = (0.45, 0.45, 0.45)   # a failed robot's disc
CROSS_COLOUR = (1.0, 0.15, 0.15)     # the X over it and its "failed" label (TF's x axes: 1, 0, 0)
REFERENCE_COLOUR = (0.85, 0.85, 0.85)
OBSTACLE_COLOUR = (0.55, 0.35, 0.2)
INFLUENCE_COLOUR = (1.0, 0.55, 0.0)  # rings of radius Ri (translucent in the monitor)

PERIODIC_SAMPLES = 180     # points over one period of a closed reference (2 deg of a circle)
LINE_SAMPLES = 50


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


def ring_points(x, y, radius, n=64):
    """A closed polygon of ``n`` sides around (x, y) (n + 1 points, last = first)."""
    return [(x + radius * math.cos(2 * math.pi * k / n), y + radius * math.sin(2 * math.pi * k / n))
            for k in range(n + 1)]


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
