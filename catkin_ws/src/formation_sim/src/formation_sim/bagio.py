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


class Bag:
    """One bag opened once (a context manager): its topics and its messages from one read of
    its index, which is most of the time a bag takes to open (a second open cost the report
    about 0.8 s of its 7 s on an S4 run's 90 MB bag)."""

    def __init__(self, path):
        self.path = path
        self.reader = _reader(path)
        _open(self.reader, path)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.reader.close()

    def topics(self):
        """{topic: (message type, e.g. 'formation_control/RoleTable', message count)}."""
        out = {}
        for c in self.reader.connections:
            kind = c.msgtype.replace('/msg/', '/')
            n = out.get(c.topic, (kind, 0))[1] + c.msgcount
            out[c.topic] = (kind, n)
        return out

    def messages(self, wanted=None):
        """(topic, message, bag time [s]) of every message in bag-time order, or only of the
        topics for which ``wanted(topic)`` is true."""
        conns = [c for c in self.reader.connections if wanted is None or wanted(c.topic)]
        if not conns:
            return          # (rosbags reads every connection when given none)
        for c, t, raw in self.reader.messages(connections=conns):
            yield c.topic, self.reader.deserialize(raw, c.msgtype), t * 1e-9


def topics(path):
    """``Bag.topics`` of the bag at ``path``."""
    with Bag(path) as bag:
        return bag.topics()


def read_messages(path, wanted=None):
    """``Bag.messages`` of the bag at ``path`` (opened at the first message asked for)."""
    with Bag(path) as bag:
        yield from bag.messages(wanted)
