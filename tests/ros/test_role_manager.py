"""The role manager node alone, fed heartbeats from this process (wall-clock time)."""
import threading
import time

import pytest
import rospy

from formation_control.msg import Heartbeat, RoleTable
from harness import Recorder, wait_until

ROSTER = ['robot0', 'robot1', 'robot2', 'robot3']


class Beats:
    """Heartbeats at 20 Hz for each robot in ``health`` (robot -> Heartbeat health), acting on
    the newest table (as the controllers do)."""

    def __init__(self, health):
        self.health = dict(health)
        self.table = None
        self.pub = rospy.Publisher('/team/heartbeat', Heartbeat, queue_size=50)
        self.sub = rospy.Subscriber('/team/roles', RoleTable, self._on_table)
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _on_table(self, msg):
        self.table = msg

    def _run(self):
        while not self.stop.is_set():
            t = self.table
            for robot, health in list(self.health.items()):
                role = list(t.slots).index(robot) if t and robot in t.slots else -1
                hb = Heartbeat(robot=robot, role=role, epoch=t.epoch if t else 0, health=health)
                hb.header.stamp = rospy.Time.now()
                self.pub.publish(hb)
            time.sleep(0.05)

    def close(self):
        self.stop.set()
        self.thread.join(2)
        self.pub.unregister()
        self.sub.unregister()


@pytest.fixture
def manager(ros):
    assert not rospy.get_param('/use_sim_time', False)
    p = ros.start(['rosrun', 'formation_control', 'role_manager', '__ns:=/team',
                   '_scenario:=s4_nominal', '_failure_timeout:=1.0'], 'role_manager')
    yield p


def test_unknown_robot_gets_no_role_and_is_logged_once(manager):
    tables = Recorder('/team/roles', RoleTable)
    beats = Beats({r: Heartbeat.OK for r in ROSTER + ['intruder']})
    try:
        tables.wait_count(1, 30, 'a role table')
        time.sleep(2.0)            # ~40 heartbeats from the intruder
        for t in tables.snapshot():
            assert list(t.slots) == ROSTER and 'intruder' not in t.standby
        about = [line for line in manager.output().splitlines() if 'intruder' in line]
        assert len(about) == 1, about
        assert 'WARN' in about[0] and 'not in the roster' in about[0]
    finally:
        beats.close()
        tables.close()


def test_unhealthy_robot_loses_its_role(manager):
    tables = Recorder('/team/roles', RoleTable)
    beats = Beats({r: Heartbeat.OK for r in ROSTER})
    try:
        wait_until(lambda: tables.snapshot() and list(tables.snapshot()[-1].slots) == ROSTER, 30,
                   what='the full table')
        beats.health['robot1'] = Heartbeat.NO_POSE      # it keeps sending heartbeats
        wait_until(lambda: list(tables.snapshot()[-1].slots) == ['robot0', 'robot2', 'robot3', ''],
                   10, what='robot1 (NO_POSE) removed, the others moved up')
        beats.health['robot1'] = Heartbeat.OK           # recovered: joins as a new robot
        wait_until(lambda: list(tables.snapshot()[-1].slots) ==
                   ['robot0', 'robot2', 'robot3', 'robot1'], 10, what='robot1 back on role 3')
        epochs = [t.epoch for t in tables.snapshot()]
        assert epochs == sorted(set(epochs))
    finally:
        beats.close()
        tables.close()
