"""The simulator node /sim through ROS: real master, real sim.launch, real topics."""
import math
import time

import numpy as np
import pytest
import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from rosgraph_msgs.msg import Log
from std_msgs.msg import Float64
from std_srvs.srv import Empty
from tf2_msgs.msg import TFMessage

from harness import Recorder, wait_until
from formation_control.angles import yaw_from_quaternion
from formation_sim.msg import Contact, SimStats
from formation_sim.srv import RobotFault


def start_sim(ros, **args):
    rec = Recorder('/sim/stats', SimStats)
    proc = ros.launch('sim.launch', **args)
    rec.wait_count(1, 30, 'the simulator to come up')
    rec.close()
    assert proc.alive(), proc.output()
    return proc


def twist(v, w):
    m = Twist()
    m.linear.x, m.angular.z = v, w
    return m


class Driver:
    """Publishes one command repeatedly from a wall-clock thread (like a teleop node)."""

    def __init__(self, robot, v, w, rate=20.0):
        self.pub = rospy.Publisher('/%s/mobile_base/cmd_vel' % robot, Twist, queue_size=1)
        self.cmd = twist(v, w)
        self.timer = rospy.Timer(rospy.Duration(1.0 / rate), lambda _: self.pub.publish(self.cmd))

    def stop(self):
        self.timer.shutdown()
        self.pub.unregister()


def test_driven_robot_traces_the_arc_of_its_applied_command(ros):
    start_sim(ros, robots=1, speedup=4, initial_poses='{robot0: {x: 1.0, y: 2.0, theta_deg: 0}}')
    gt = Recorder('/robot0/ground_truth', Odometry)
    drv = Driver('robot0', 0.1, 0.5)
    # 150 samples of the driven robot, however long the first command takes to arrive
    wait_until(lambda: sum(m.twist.twist.linear.x > 0 for m in gt.snapshot()) > 150, 60,
               what='150 ground-truth samples while driven')
    drv.stop()
    msgs = gt.snapshot()
    moving = [m for m in msgs if m.twist.twist.linear.x > 0]
    v, w = moving[-1].twist.twist.linear.x, moving[-1].twist.twist.angular.z
    assert v == pytest.approx(0.1) and w == pytest.approx(0.5)
    assert moving[0].child_frame_id == 'robot0/base_link' and moving[0].header.frame_id == 'world'
    assert moving[0].pose.covariance[0] > 0 and moving[0].twist.covariance[35] > 0
    # Centre of the arc from the start pose: left of (1, 2) heading +x, at radius v / w.
    r = v / w
    cx, cy = 1.0, 2.0 + r
    d = [math.hypot(m.pose.pose.position.x - cx, m.pose.pose.position.y - cy) for m in msgs]
    assert max(abs(di - r) for di in d) < 1e-3, 'ground truth left the arc of radius v/w'
    # and it went a good way round
    th = [yaw_from_quaternion(q.x, q.y, q.z, q.w)
          for q in (m.pose.pose.orientation for m in moving)]
    assert np.ptp(np.unwrap(th)) > 1.0


def test_saturation_keeps_curvature_and_respects_the_profile(ros):
    start_sim(ros, robots=1, speedup=2, profile='epuck2')
    gt = Recorder('/robot0/ground_truth', Odometry)
    drv = Driver('robot0', 0.5, 3.0)   # far beyond an e-puck2's 0.14 m/s
    wait_until(lambda: any(m.twist.twist.linear.x > 0 for m in gt.snapshot()), 20, what='motion')
    drv.stop()
    m = [m for m in gt.snapshot() if m.twist.twist.linear.x > 0][-1]
    v, w = m.twist.twist.linear.x, m.twist.twist.angular.z
    assert w / v == pytest.approx(3.0 / 0.5, rel=1e-9)
    right, left = v + 0.5 * 0.053 * w, v - 0.5 * 0.053 * w
    clamp = 1100 * 2 * math.pi * 0.0205 / 1000    # firmware clamp, steps/s -> m/s
    assert max(abs(right), abs(left)) == pytest.approx(clamp, rel=1e-9)


def test_watchdog_stops_a_robot_whose_commands_stop(ros):
    start_sim(ros, robots=1, speedup=2)
    gt = Recorder('/robot0/ground_truth', Odometry)
    drv = Driver('robot0', 0.2, 0.0)
    wait_until(lambda: any(m.twist.twist.linear.x > 0.19 for m in gt.snapshot()), 20, what='motion')
    drv.stop()
    t_stop = gt.snapshot()[-1].header.stamp.to_sec()
    wait_until(lambda: gt.snapshot()[-1].header.stamp.to_sec() > t_stop + 1.5, 20, what='1.5 s')
    after = [m for m in gt.snapshot() if m.header.stamp.to_sec() > t_stop + 0.8]
    assert after and all(m.twist.twist.linear.x == 0.0 for m in after)
    xs = [m.pose.pose.position.x for m in after]
    assert max(xs) - min(xs) == 0.0


def test_watchdog_can_be_disabled_as_a_fault(ros):
    proc = ros.start(['rosrun', 'formation_sim', 'sim', '_robots:=1', '_watchdog:=false',
                      '_speedup:=2'], 'sim_nowatchdog')
    gt = Recorder('/robot0/ground_truth', Odometry)
    gt.wait_count(1, 30)
    drv = Driver('robot0', 0.2, 0.0)
    wait_until(lambda: any(m.twist.twist.linear.x > 0.19 for m in gt.snapshot()), 20, what='motion')
    drv.stop()
    t_stop = gt.snapshot()[-1].header.stamp.to_sec()
    wait_until(lambda: gt.snapshot()[-1].header.stamp.to_sec() > t_stop + 1.5, 20, what='1.5 s')
    assert gt.snapshot()[-1].twist.twist.linear.x == pytest.approx(0.2), proc.output()


def test_nan_command_is_refused_with_a_warning_and_the_robot_stops(ros):
    logs = Recorder('/rosout', Log)
    start_sim(ros, robots=1, speedup=2)
    gt = Recorder('/robot0/ground_truth', Odometry)
    drv = Driver('robot0', 0.2, 0.0)
    wait_until(lambda: any(m.twist.twist.linear.x > 0.19 for m in gt.snapshot()), 20, what='motion')
    drv.cmd = twist(float('nan'), 0.0)
    wait_until(lambda: any('non-finite' in l.msg and l.level == Log.WARN for l in logs.snapshot()),
               20, what='a warning about the NaN command')
    n = len(gt.snapshot())
    gt.wait_count(n + 5, 10)
    assert gt.snapshot()[-1].twist.twist.linear.x == 0.0
    drv.stop()


def test_ideal_localization_publishes_pose_and_tf(ros):
    start_sim(ros, robots=2, speedup=2)
    tf = Recorder('/tf', TFMessage)
    pose = Recorder('/robot1/pose', PoseStamped)
    pose.wait_count(3, 20)
    tf.wait_count(3, 20)
    frames = {(t.header.frame_id, t.child_frame_id) for m in tf.snapshot() for t in m.transforms}
    assert frames == {('world', 'robot0/base_link'), ('world', 'robot1/base_link')}
    assert pose.snapshot()[-1].header.frame_id == 'world'
    assert pose.snapshot()[-1].pose.position.x == pytest.approx(4 * 0.105)   # default row


def test_collisions_are_detected_and_counted(ros):
    start_sim(ros, robots=2, speedup=4,
              initial_poses='{robot0: {x: 0, y: 0, theta_deg: 0}, robot1: {x: 1, y: 0, theta_deg: 180}}')
    contacts = Recorder('/sim/contacts', Contact)
    stats = Recorder('/sim/stats', SimStats)
    d0, d1 = Driver('robot0', 0.2, 0.0), Driver('robot1', 0.2, 0.0)
    contacts.wait_count(1, 30, 'a contact')
    d0.stop()
    d1.stop()
    c = contacts.snapshot()[0]
    assert (c.kind, c.a, c.b) == ('robot', 'robot0', 'robot1')
    assert c.distance < 2 * 0.105
    wait_until(lambda: stats.snapshot() and stats.snapshot()[-1].robot_contacts >= 1, 10,
               what='the contact counted in /sim/stats')
    time.sleep(1.0)   # the robots stay in contact: it is still one contact
    assert len(contacts.snapshot()) == 1 and stats.snapshot()[-1].robot_contacts == 1


def test_pause_holds_simulated_time_and_resume_releases_it(ros):
    start_sim(ros, robots=1, speedup=4, start_paused='true')
    clock = Recorder('/clock', Clock)
    clock.wait_count(5, 10)
    time.sleep(0.5)
    assert {m.clock.to_sec() for m in clock.snapshot()} == {0.0}
    rospy.ServiceProxy('/sim/resume', Empty)()
    wait_until(lambda: clock.snapshot()[-1].clock.to_sec() > 0.5, 10, what='time to run')
    rospy.ServiceProxy('/sim/pause', Empty)()
    time.sleep(0.2)
    held = clock.snapshot()[-1].clock.to_sec()
    time.sleep(0.8)
    assert clock.snapshot()[-1].clock.to_sec() == held


def test_stats_say_the_instant_time_will_be_held_at_until_it_is_held_there(ros):
    """/sim/pause_at is taken on the subscriber's thread, /sim/resume on a service's: the
    runner resumes only once /sim/stats carries the instant (a handshake, not a race)."""
    start_sim(ros, robots=1, speedup=0, start_paused='true')
    stats = Recorder('/sim/stats', SimStats)
    stats.wait_count(1, 10)
    assert math.isnan(stats.snapshot()[-1].pause_at)
    pub = rospy.Publisher('/sim/pause_at', Float64, queue_size=1, latch=True)
    try:
        pub.publish(Float64(0.5))
        wait_until(lambda: stats.snapshot()[-1].pause_at == 0.5, 10,
                   what='the instant in the stats')
        assert stats.snapshot()[-1].paused and stats.snapshot()[-1].sim_time == 0.0
        rospy.ServiceProxy('/sim/resume', Empty)()
        wait_until(lambda: stats.snapshot()[-1].paused and stats.snapshot()[-1].sim_time > 0,
                   20, what='time held at 0.5 s')
        last = stats.snapshot()[-1]
        assert last.sim_time == pytest.approx(0.5) and math.isnan(last.pause_at)
    finally:
        pub.unregister()       # latched: the next test's simulator would take it up
        stats.close()


def test_freeze_and_drop_localization_faults(ros):
    start_sim(ros, robots=2, speedup=2)
    gt = Recorder('/robot0/ground_truth', Odometry)
    pose = Recorder('/robot1/pose', PoseStamped)
    freeze = rospy.ServiceProxy('/sim/freeze', RobotFault)
    drop = rospy.ServiceProxy('/sim/drop_localization', RobotFault)
    assert not freeze('robot9', True, 0).ok           # unknown robot: refused, with the names
    assert 'robot0' in freeze('robot9', True, 0).message
    assert freeze('robot0', True, 0).ok
    drv = Driver('robot0', 0.2, 0.0)
    pose.wait_count(3, 10)
    assert drop('robot1', True, 1.0).ok
    t0 = pose.snapshot()[-1].header.stamp.to_sec()
    gt.wait_count(len(gt.snapshot()) + 60, 20)        # 2 s of simulated time at 30 Hz
    drv.stop()
    assert all(m.twist.twist.linear.x == 0.0 for m in gt.snapshot())
    stamps = [m.header.stamp.to_sec() for m in pose.snapshot()]
    gaps = np.diff(stamps)
    assert gaps.max() == pytest.approx(1.0, abs=0.1), 'a 1 s gap in robot1/pose'
    assert stamps[-1] > t0 + 1.0, 'localization came back'


def test_driver_status_is_ok_for_each_robot_while_held_and_running(ros):
    """No driver in simulation: the simulator says so, OK, for every robot, also while time is
    held (controllers that heard a driver status once treat its silence as NO_DRIVER)."""
    start_sim(ros, robots=2, speedup=2, start_paused='true')
    status = {r: Recorder('/%s/driver/status' % r, DiagnosticStatus) for r in ('robot0', 'robot1')}
    for robot, rec in status.items():
        rec.wait_count(3, 10, 'the driver status of %s while time is held' % robot)
        m = rec.snapshot()[-1]
        assert (m.level, m.name, m.message, m.hardware_id) == \
            (DiagnosticStatus.OK, robot + '/driver', 'simulated: no driver', 'sim')
    clock = Recorder('/clock', Clock)
    held = len(status['robot0'].snapshot())
    rospy.ServiceProxy('/sim/resume', Empty)()
    wait_until(lambda: clock.snapshot() and clock.snapshot()[-1].clock.to_sec() > 2.0, 20,
               what='2 s of simulated time')
    assert len(status['robot0'].snapshot()) - held >= 15, '10 Hz of simulated time'
    assert {m.level for rec in status.values() for m in rec.snapshot()} == {DiagnosticStatus.OK}


def test_lockstep_a_controller_whose_pose_links_late_still_gets_the_pose_it_owes(ros):
    """Lockstep waits for a robot's answer from its first pose on as soon as its commands reach
    the simulator; its pose subscription may link a moment later (a team starting on a busy
    machine). The pose it missed must still reach it, else time is held for ever."""
    ros.start(['rosrun', 'formation_sim', 'sim', '_robots:=1', '_sync:=true',
               '_start_paused:=true', '_speedup:=0'], 'sim_sync')
    clock = Recorder('/clock', Clock)
    clock.wait_count(1, 30, 'the simulator to come up')
    cmd = rospy.Publisher('/robot0/mobile_base/cmd_vel', Twist, queue_size=1)
    wait_until(lambda: cmd.get_num_connections() > 0, 10, what='the command link')
    rospy.ServiceProxy('/sim/resume', Empty)()
    # the first pose goes out now, to nobody: time is held, waiting for robot0's answer
    wait_until(lambda: clock.snapshot()[-1].clock.to_sec() > 0, 10, what='time to start')
    time.sleep(0.5)
    held = clock.snapshot()[-1].clock.to_sec()
    assert held < 0.1, 'time ran on without an answer from robot0 (t = %.2f s)' % held
    poses = Recorder('/robot0/pose', PoseStamped)      # the pose link, late
    poses.wait_count(1, 10, 'the pose robot0 owes an answer to')
    cmd.publish(twist(0.0, 0.0))                        # the answer: time moves on
    wait_until(lambda: clock.snapshot()[-1].clock.to_sec() > held, 10, what='time to move on')
    poses.close()
    clock.close()
    cmd.unregister()
