"""One controller node alone (wall-clock time), fed its pose, driver/status and role tables from
this process: the health it reports on /team/heartbeat and the role it acts on."""
import math
import threading
import time

import pytest
import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped, Twist

from formation_control.msg import Heartbeat, RoleTable
from harness import Recorder, wait_until

ROBOT = 'robot1'        # s4_nominal's; role 1 in the tables below


class Feeder:
    """Publishes the robot's pose (on the circle, standing) at 20 Hz while ``poses`` is set,
    and its driver/status at 20 Hz while ``level`` is not None."""

    def __init__(self):
        self.pose_pub = rospy.Publisher('/%s/pose' % ROBOT, PoseStamped, queue_size=10)
        self.status_pub = rospy.Publisher('/%s/driver/status' % ROBOT, DiagnosticStatus,
                                          queue_size=10)
        self.poses, self.level, self.message = True, None, ''
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self.stop.is_set():
            if self.poses:
                p = PoseStamped()
                p.header.frame_id, p.header.stamp = 'world', rospy.Time.now()
                p.pose.position.x, p.pose.position.y = 3.3, -0.7
                p.pose.orientation.z, p.pose.orientation.w = math.sin(0.8), math.cos(0.8)
                self.pose_pub.publish(p)
            if self.level is not None:
                self.status_pub.publish(DiagnosticStatus(level=self.level, name=ROBOT + '/driver',
                                                         message=self.message))
            time.sleep(0.05)

    def close(self):
        self.stop.set()
        self.thread.join(2)
        self.pose_pub.unregister()
        self.status_pub.unregister()


def latest(beats):
    mine = [b for b in beats.snapshot() if b.robot == ROBOT]
    return mine[-1] if mine else None


def health_is(beats, health, reason=None):
    def check():
        b = latest(beats)
        return b is not None and b.health == health and (reason is None or b.reason == reason)
    return check


@pytest.fixture
def controller(ros):
    assert not rospy.get_param('/use_sim_time', False)
    p = ros.start(['rosrun', 'formation_control', 'controller', '__ns:=/' + ROBOT,
                   '_scenario:=s4_nominal', '_robot:=' + ROBOT,
                   '_localization:=camera'], 'controller')   # (the pose topics)
    beats = Recorder('/team/heartbeat', Heartbeat)
    cmds = Recorder('/%s/mobile_base/cmd_vel' % ROBOT, Twist)
    feed = Feeder()
    roles = rospy.Publisher('/team/roles', RoleTable, queue_size=10, latch=True)
    yield p, beats, cmds, feed, roles
    feed.close()
    beats.close()
    cmds.close()
    roles.unregister()
    assert 'Traceback' not in p.output(), p.output()


def test_driver_status_error_stale_and_silence_stop_the_robot(controller):
    p, beats, cmds, feed, _ = controller
    wait_until(health_is(beats, Heartbeat.OK, ''), 30, what='OK with poses, no driver heard')
    feed.level, feed.message = DiagnosticStatus.OK, 'connected'
    time.sleep(0.5)
    assert latest(beats).health == Heartbeat.OK
    feed.level, feed.message = DiagnosticStatus.ERROR, 'no reply from the robot'
    wait_until(health_is(beats, Heartbeat.NO_DRIVER, 'driver ERROR: no reply from the robot'), 10,
               what='NO_DRIVER on ERROR')
    cmds.clear()
    cmds.wait_count(5, 10)
    assert all(c.linear.x == 0.0 and c.angular.z == 0.0 for c in cmds.snapshot()[-5:])
    feed.level = DiagnosticStatus.OK
    wait_until(health_is(beats, Heartbeat.OK), 10, what='OK again')
    feed.level, feed.message = DiagnosticStatus.STALE, 'stale'
    wait_until(health_is(beats, Heartbeat.NO_DRIVER, 'driver STALE: stale'), 10, what='STALE')
    feed.level = DiagnosticStatus.OK
    wait_until(health_is(beats, Heartbeat.OK), 10, what='OK again')
    feed.level = None                                  # the driver goes silent
    wait_until(health_is(beats, Heartbeat.NO_DRIVER,
                         'driver/status silent for more than 0.50 s'), 10, what='silence')
    feed.poses = False                                 # and no pose: NO_DRIVER is reported
    time.sleep(1.0)
    assert latest(beats).health == Heartbeat.NO_DRIVER
    assert p.alive()


def test_no_pose_and_an_older_role_table(controller):
    p, beats, _, feed, roles = controller
    roles.publish(RoleTable(epoch=5, slots=['robot0', ROBOT, 'robot2', 'robot3'], standby=[],
                            mode='failover'))
    wait_until(lambda: (latest(beats) or Heartbeat()).epoch == 5, 30, what='acting on epoch 5')
    assert latest(beats).role == 1
    roles.publish(RoleTable(epoch=4, slots=[ROBOT, 'robot0', 'robot2', 'robot3'], standby=[],
                            mode='failover'))           # a late, older table: ignored
    time.sleep(1.0)
    assert (latest(beats).role, latest(beats).epoch) == (1, 5)
    feed.poses = False
    wait_until(health_is(beats, Heartbeat.NO_POSE, 'pose older than 0.50 s'), 10, what='NO_POSE')
    feed.poses = True
    wait_until(health_is(beats, Heartbeat.OK, ''), 10, what='OK with poses again')
    assert p.alive()
