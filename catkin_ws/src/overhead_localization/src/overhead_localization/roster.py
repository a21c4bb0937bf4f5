"""The roster as localization needs it: tag id -> robot, heading offsets, tag size and height
(no ROS, no formation_control: the localization package depends on no other package of the
project, INTERFACE.md "Packages").

The roster (INTERFACE.md "Roster, tags and camera") is a mapping, as loaded from its YAML:

    robots:
      - {name: robot0, tag_id: 0, address: 192.168.1.10, heading_offset_deg: 0}
    tag_size: 0.04      # [m] edge of a tag's black square
    tag_height: 0.05    # [m] tag above the floor

Only name, tag_id and heading_offset_deg (default 0) are read from each robot; the other keys
(address, port, machine) belong to the driver and the launch files and are left alone.
"""
import math

from .pose import RobotTag
from .tags import TAG36H11_IDS


def _number(value):
    return not isinstance(value, bool) and isinstance(value, (int, float)) \
        and math.isfinite(value)


def robot_tags(roster):
    """[RobotTag] of a roster mapping, in its order, heading offsets in rad. Raises ValueError
    naming the robot and the fix for a missing, invalid or duplicate name or tag_id."""
    if not isinstance(roster, dict):
        raise ValueError('roster: expected a mapping with robots, tag_size and tag_height, got '
                         '%s' % type(roster).__name__)
    robots = roster.get('robots')
    if not isinstance(robots, list) or not robots:
        raise ValueError('roster: robots must be a non-empty list of {name, tag_id, ...}, got '
                         '%r' % (robots,))
    out, names, by_tag = [], set(), {}
    for k, r in enumerate(robots):
        where = 'roster robots[%d]' % k
        if not isinstance(r, dict):
            raise ValueError('%s: expected a mapping {name, tag_id, ...}, got %r' % (where, r))
        name = r.get('name')
        if not isinstance(name, str) or not name:
            raise ValueError('%s: name missing or not a string (%r): give each robot a name'
                             % (where, name))
        where = '%s (%s)' % (where, name)
        if name in names:
            raise ValueError('%s: the name %r is listed twice: list each robot once'
                             % (where, name))
        names.add(name)
        if 'tag_id' not in r:
            raise ValueError('%s: tag_id missing: give the id of the tag36h11 tag the robot '
                             'carries (0..%d)' % (where, TAG36H11_IDS - 1))
        tag = r['tag_id']
        if isinstance(tag, bool) or not isinstance(tag, int) or not 0 <= tag < TAG36H11_IDS:
            raise ValueError('%s: tag_id %r is not a tag36h11 id: give a whole number in 0..%d'
                             % (where, tag, TAG36H11_IDS - 1))
        if tag in by_tag:
            raise ValueError('%s: tag_id %d is also %s\'s: give each robot its own tag'
                             % (where, tag, by_tag[tag]))
        by_tag[tag] = name
        offset = r.get('heading_offset_deg', 0.0)
        if not _number(offset):
            raise ValueError('%s: heading_offset_deg %r is not a number: give degrees'
                             % (where, offset))
        out.append(RobotTag(name, tag, math.radians(offset)))
    return out


def tag_geometry(roster):
    """(tag_size, tag_height) [m] of a roster mapping: the black square's edge (> 0) and the
    tag's height above the floor (>= 0)."""
    size, height = roster.get('tag_size'), roster.get('tag_height')
    if not _number(size) or size <= 0:
        raise ValueError('roster: tag_size %r must be a number > 0: the edge of a tag\'s black '
                         'square in metres (e.g. 0.04)' % (size,))
    if not _number(height) or height < 0:
        raise ValueError('roster: tag_height %r must be a number >= 0: the tag\'s height above '
                         'the floor in metres (e.g. 0.05)' % (height,))
    return float(size), float(height)
