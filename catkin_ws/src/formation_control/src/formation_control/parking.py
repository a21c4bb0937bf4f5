"""Parking places: where a robot without a role waits, clear of the team's path (issue 14; not
in the thesis).

A standby robot that holds still where it was (behind the formation, on the reference path)
sits where the team drives: every lap the formation meets it and orbits it. So each robot has
a parking place, from the scenario (``parking: {robot: {x, y}}``) or, on a circle, one chosen
clear of the path: on the side of the circle where the formation reaches out least (the slots'
lateral offsets l sin(phi), eq. 3.6), PARK_CLEARANCE robot radii beyond it, the robots one after
another behind the start at PARK_SPACING radii. A standby robot drives there (forward,
``approach``) and waits; given a role, it drives from there to its slot. Other trajectories
have no default: a standby robot without a place holds still, as before.

Lengths [m], angles [rad]; no ROS.
"""
import math

from formation_control.trajectories import Circle

PARK_CLEARANCE = 6.0   # [robot radii] between the formation's reach and the parking places
PARK_SPACING = 3.0     # [robot radii] between neighbouring parking places


def circle_parking(trajectory, slots, radius, n):
    """The ``n`` default parking places (x, y, theta) for a circle ``trajectory``
    (trajectories.Circle) and ``slots`` (scenario.Slot list, role 1 first), robots of body
    radius ``radius``; None for another trajectory."""
    if not isinstance(trajectory, Circle):
        return None
    center, r_path = trajectory.center, trajectory.radius
    left = [s.l * math.sin(s.phi) for s in slots] or [0.0]
    reach_left, reach_right = max(0.0, max(left)), max(0.0, -min(left))
    ccw = trajectory.alpha > 0.0      # counter-clockwise: the robots' left is the inside
    inside_reach = reach_left if ccw else reach_right
    outside_reach = reach_right if ccw else reach_left
    gap = PARK_CLEARANCE * radius
    r_in = r_path - inside_reach - gap
    if inside_reach <= outside_reach and r_in >= 2.0 * radius:
        r_park = r_in
    else:
        r_park = r_path + outside_reach + gap
    start = trajectory.sample(0.0)
    a0 = math.atan2(start.y - center[1], start.x - center[0])
    step = (1.0 if ccw else -1.0) * PARK_SPACING * radius / r_park
    places = []
    for k in range(n):
        a = a0 - (k + 1) * step                       # behind the start, one after another
        heading = a + (math.pi / 2 if ccw else -math.pi / 2)
        places.append((center[0] + r_park * math.cos(a), center[1] + r_park * math.sin(a),
                       math.atan2(math.sin(heading), math.cos(heading))))
    return places
