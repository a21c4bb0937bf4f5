"""Reading a ROS 1 bag without ROS: the one reader the report, check_bag and the replay tests
take their messages from.

It uses the ``rosbags`` library (pure Python, requirements.txt), which reads the message
definitions stored in the bag itself, so the team's own types (formation_control/RoleTable, ...)
need neither a catkin workspace nor a master; plain, bz2 and lz4 chunks alike (rosbag record
--bz2 / --lz4). Its messages have the fields of the ROS ones, with stamps as (sec, nanosec):
``stamp`` turns either kind of stamp into seconds.

Bad input raises ``BagError`` with the problem and the fix.
"""
import os
from pathlib import Path


class BagError(Exception):
    """A file that is not a readable ROS 1 bag, or lacks what is asked of it."""


def stamp(t):
    """Seconds [s] of a stamp: a rosbags Time (sec, nanosec), a rospy Time (secs, nsecs) or a
    float."""
    if hasattr(t, 'nanosec'):
        return t.sec + 1e-9 * t.nanosec
    if hasattr(t, 'nsecs'):
        return t.secs + 1e-9 * t.nsecs
    return float(t)


def _reader(path):
    from rosbags.highlevel import AnyReader     # (imported here: slow, and only for bags)
    if not os.path.isfile(path):
        raise BagError('%s: no such file. Fix: give the path of a .bag file (rosbag record, or '
                       'the run.bag in a run_scenario output folder)' % path)
    try:
        return AnyReader([Path(path)])
    except Exception as e:      # rosbags raises its own errors per format
        raise BagError('%s: not a readable ROS 1 bag (%s). Fix: give a file written by rosbag '
                       'record (a .bag that is still being recorded, or one recorded without '
                       'a clean stop, needs `rosbag reindex` first)' % (path, e)) from e


def _open(reader, path):
    try:
        reader.open()
    except Exception as e:
        raise BagError('%s: not a readable ROS 1 bag (%s). Fix: give a file written by rosbag '
                       'record (a .bag recorded without a clean stop needs `rosbag reindex` '
                       'first)' % (path, e)) from e


def topics(path):
    """{topic: (message type, e.g. 'formation_control/RoleTable', message count)}."""
    reader = _reader(path)
    _open(reader, path)
    try:
        out = {}
        for c in reader.connections:
            kind = c.msgtype.replace('/msg/', '/')
            n = out.get(c.topic, (kind, 0))[1] + c.msgcount
            out[c.topic] = (kind, n)
        return out
    finally:
        reader.close()


def read_messages(path, wanted=None):
    """(topic, message, bag time [s]) of every message of ``path`` in bag-time order, or only
    of the topics for which ``wanted(topic)`` is true."""
    reader = _reader(path)
    _open(reader, path)
    try:
        conns = [c for c in reader.connections if wanted is None or wanted(c.topic)]
        if not conns:
            return          # (rosbags reads every connection when given none)
        for c, t, raw in reader.messages(connections=conns):
            yield c.topic, reader.deserialize(raw, c.msgtype), t * 1e-9
    finally:
        reader.close()
