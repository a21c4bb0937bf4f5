"""formation_sim.sim_messages: the simulator's outputs as ROS messages (no master needed)."""
import math

import numpy as np
import pytest

pytest.importorskip('formation_sim.msg')   # generated messages: the devel space
from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from formation_control.angles import yaw_from_quaternion  # noqa: E402
from formation_sim import sim_messages as sm  # noqa: E402
from formation_sim.pose_sensor import PoseSample  # noqa: E402
from formation_sim.sim_config import SimConfig  # noqa: E402


def yaw(q):
    return yaw_from_quaternion(q.x, q.y, q.z, q.w)


def test_ground_truth_in_world_with_the_applied_twist():
    msgs = sm.ground_truth_msgs(['a', 'b'])
    pose = np.array([[1.0, 2.0, 3.0], [-1.0, 0.5, -2.5]])
    applied = np.array([[0.1, 0.2], [0.0, -0.3]])
    out = sm.fill_ground_truth(msgs, 1.5, pose, applied)
    assert out is msgs                        # filled in place: no allocation per publication
    for i, m in enumerate(out):
        assert (m.header.frame_id, m.child_frame_id) == ('world', 'ab'[i] + '/base_link')
        assert m.header.stamp.to_sec() == 1.5
        p = m.pose.pose
        assert (p.position.x, p.position.y) == tuple(pose[i, :2])
        assert yaw(p.orientation) == pytest.approx(pose[i, 2])
        assert (m.twist.twist.linear.x, m.twist.twist.angular.z) == tuple(applied[i])
        assert m.pose.covariance[0] > 0 and m.twist.covariance[35] > 0
        assert m.pose.covariance[1] == 0.0


def test_poses_and_tf_stamped_when_measured():
    samples = [PoseSample(0.25, 1, 'b', 1.0, 2.0, math.pi / 2),
               PoseSample(0.25, 0, 'a', 0.0, 0.0, 4.0)]   # theta not wrapped by the sensor
    poses, tf = sm.pose_msgs(samples)
    assert [i for i, _ in poses] == [1, 0]
    m = poses[0][1]
    assert m.header.frame_id == 'world' and m.header.stamp.to_sec() == 0.25
    assert (m.pose.position.x, m.pose.position.y) == (1.0, 2.0)
    assert yaw(m.pose.orientation) == pytest.approx(math.pi / 2)
    assert yaw(poses[1][1].pose.orientation) == pytest.approx(4.0 - 2 * math.pi)
    assert [(t.header.frame_id, t.child_frame_id) for t in tf.transforms] == \
        [('world', 'b/base_link'), ('world', 'a/base_link')]
    assert tf.transforms[0].transform.translation.x == 1.0


def test_driver_status_says_ok_and_simulated():
    a, b = sm.driver_status_msgs(['a', 'b'])
    assert (a.level, a.name, a.message, a.hardware_id) == \
        (DiagnosticStatus.OK, 'a/driver', 'simulated: no driver', 'sim')
    assert b.name == 'b/driver'


def test_stats_of_a_world():
    world = SimConfig.from_params(lambda n, d=None: {'~robots': 2}.get(n, d)).make_world()
    world.step()
    m = sm.stats_msg(world, True, 3.0, 0.0)
    assert (m.steps, m.paused, m.real_time_factor, m.robots) == (1, True, 3.0, ['robot0', 'robot1'])
    assert m.sim_time == pytest.approx(0.01)


def test_team_poses_carry_each_stamp_as_the_pose_topic_does():
    """/team/poses: the tick, the robots released then, the epoch; each stamp the Time its
    <robot>/pose carries, so stamps of one instant compare equal across messages (floats
    through Time and back moved by a nanosecond: a leader state of the same tick then counted
    as one before it)."""
    t = 0.1 * 41
    m = sm.team_poses_msg(t, [PoseSample(t, 1, 'robot1', 1.0, 2.0, 0.5)], 3)
    poses, _ = sm.pose_msgs([PoseSample(t, 1, 'robot1', 1.0, 2.0, 0.5)])
    assert m.robots == ['robot1'] and m.epoch == 3
    assert m.stamps == [poses[0][1].header.stamp] == [m.header.stamp]
    assert (m.x, m.y, m.theta) == ([1.0], [2.0], [0.5])
    assert m.header.frame_id == 'world'


def test_truth_batches_gather_a_second_and_flush_when_time_is_held():
    """/sim/truth: one message per simulated second of ground truth, the rest when time is
    held; formation_sim.runlog reads the same samples back as the per-robot topics give."""
    from formation_sim.runlog import run_from_messages
    b = sm.TruthBatches(['a', 'b'])
    sent = []
    for k in range(76):                      # 30 Hz from 0 to 2.5 s
        t = k / 30.0
        pose = np.array([[t, 2 * t, 0.1], [-t, 0.0, -0.2]])
        b.add(t, pose, np.array([[0.1, 0.0], [0.2, -0.3]]))
        m = b.pop(t, flush=(k == 75))
        if m is not None:
            sent.append(m)
    assert [m.header.stamp.to_sec() for m in sent] == pytest.approx([1.0, 2.0 + 1 / 30.0, 2.5])
    assert sum(len(m.stamps) for m in sent) == 76 and b.pop(3.0, flush=True) is None
    m = sent[0]
    assert m.robots == ['a', 'b'] and len(m.x) == 2 * len(m.stamps)
    assert (m.x[2], m.y[2], m.x[3], m.v[3], m.w[3]) == pytest.approx((1 / 30.0, 2 / 30.0,
                                                                       -1 / 30.0, 0.2, -0.3))
    run = run_from_messages([('/sim/truth', m, 0.0) for m in reversed(sent)], ['a', 'b'])
    g = run.ground_truth['b']
    assert len(g.t) == 76 and np.all(np.diff(g.t) > 0)
    assert g.x == pytest.approx(-g.t) and g.theta == pytest.approx(-0.2)
