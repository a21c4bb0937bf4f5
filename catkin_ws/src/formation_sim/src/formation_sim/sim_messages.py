"""The simulator's outputs as ROS messages (message packages only, no rospy; stamps are
genpy.Time, which rospy.Time extends). Frames (REP 105 names): poses in ``world``, bodies
``<robot>/base_link``; planar poses, so a quaternion (0, 0, sin(theta/2), cos(theta/2)).
"""
import math

import genpy
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped, TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage

from formation_control.msg import TeamPoses
from formation_sim.msg import Contact, SimStats, TruthBatch

GT_COVARIANCE = [1e-9 if i % 7 == 0 else 0.0 for i in range(36)]   # exact: ground truth
DRIVER_STATUS_MESSAGE = 'simulated: no driver'
TRUTH_BATCH_PERIOD = 1.0   # [s] of simulated time per /sim/truth message


def stamp(t):
    """A message stamp for simulated time ``t`` [s]."""
    return genpy.Time.from_sec(t)


def set_yaw(q, theta):
    """Set quaternion message ``q`` (x = y = 0) to the rotation by ``theta`` [rad] about z."""
    q.z, q.w = math.sin(0.5 * theta), math.cos(0.5 * theta)


def ground_truth_msgs(names):
    """One Odometry per robot (world -> <robot>/base_link, covariance ~0), filled in place by
    ``fill_ground_truth`` at every publication."""
    msgs = []
    for name in names:
        m = Odometry()
        m.header.frame_id, m.child_frame_id = 'world', name + '/base_link'
        m.pose.covariance = m.twist.covariance = GT_COVARIANCE
        msgs.append(m)
    return msgs


def fill_ground_truth(msgs, t, pose, applied):
    """``msgs`` (ground_truth_msgs) at simulated time ``t``: (N, 3) poses [x, y, theta], (N, 2)
    applied (v, w) as the body twist."""
    st = stamp(t)
    for i, m in enumerate(msgs):
        m.header.stamp = st
        m.pose.pose.position.x, m.pose.pose.position.y = pose[i, 0], pose[i, 1]
        set_yaw(m.pose.pose.orientation, pose[i, 2])
        m.twist.twist.linear.x, m.twist.twist.angular.z = applied[i, 0], applied[i, 1]
    return msgs


class TruthBatches:
    """The ground truth of ``names`` gathered into formation_sim/TruthBatch messages for
    /sim/truth: ``add`` every sample, ``pop`` a message once TRUTH_BATCH_PERIOD of simulated
    time is gathered (or, with ``flush``, whatever is gathered: time is held)."""

    def __init__(self, names, period=TRUTH_BATCH_PERIOD):
        self.names, self.period = list(names), float(period)
        self.rows = []

    def add(self, t, pose, applied):
        """A sample at simulated time ``t``: (N, 3) poses [x, y, theta], (N, 2) applied (v, w)."""
        self.rows.append((t, [tuple(p[:3]) + tuple(a[:2]) for p, a in zip(pose, applied)]))

    def pop(self, t, flush=False):
        """The message of the samples gathered, stamped ``t``, if one is due at ``t``, else
        None."""
        if not self.rows or not (flush or t - self.rows[0][0] >= self.period - 1e-9):
            return None
        m = TruthBatch(robots=self.names, stamps=[stamp(r[0]) for r in self.rows])
        cols = list(zip(*(s for _, robots in self.rows for s in robots)))
        m.x, m.y, m.theta, m.v, m.w = (list(c) for c in cols)
        m.header.stamp, m.header.frame_id = stamp(t), 'world'
        self.rows = []
        return m


def pose_msgs(samples):
    """Measured poses (pose_sensor.PoseSample) as [(robot index, PoseStamped)] and one
    TFMessage of world -> <robot>/base_link, stamped when measured."""
    poses, tf = [], TFMessage()
    for s in samples:
        m = PoseStamped()
        m.header.stamp, m.header.frame_id = stamp(s.stamp), 'world'
        m.pose.position.x, m.pose.position.y = s.x, s.y
        set_yaw(m.pose.orientation, s.theta)
        poses.append((s.index, m))
        tr = TransformStamped(header=m.header, child_frame_id=s.robot + '/base_link')
        tr.transform.translation.x, tr.transform.translation.y = s.x, s.y
        tr.transform.rotation = m.pose.orientation
        tf.transforms.append(tr)
    return poses, tf


def team_poses_msg(t, samples, epoch):
    """The tick at simulated time ``t`` [s] as one formation_control/TeamPoses: the measured
    poses released then (pose_sensor.PoseSample, each stamped when measured) and the role
    epoch the controllers act on (-1: the newest table)."""
    # the stamps as Times, as on the pose topics: a controller compares them with the stamps
    # of other messages of the same instant (a float through Time and back can move by 1 ns)
    m = TeamPoses(robots=[s.robot for s in samples], stamps=[stamp(s.stamp) for s in samples],
                  x=[s.x for s in samples], y=[s.y for s in samples],
                  theta=[s.theta for s in samples], epoch=int(epoch))
    m.header.stamp, m.header.frame_id = stamp(t), 'world'
    return m


def driver_status_msgs(names):
    """The status of each robot's absent driver: OK, named '<robot>/driver', hardware 'sim'."""
    return [DiagnosticStatus(level=DiagnosticStatus.OK, name=n + '/driver',
                             message=DRIVER_STATUS_MESSAGE, hardware_id='sim') for n in names]


def contact_msg(e):
    """A world.ContactEvent as a formation_sim/Contact."""
    return Contact(kind=e.kind, a=e.a, b=e.b, distance=e.distance)


def stats_msg(world, paused, real_time_factor, speedup, pause_at=None):
    """The formation_sim/SimStats of ``world`` (world.World) now; ``pause_at``: the instant
    time is to be held at, or None."""
    c = world.counts
    return SimStats(sim_time=world.t, steps=world.steps, paused=paused,
                    pause_at=math.nan if pause_at is None else pause_at,
                    real_time_factor=real_time_factor, speedup=speedup,
                    robot_contacts=c['robot'], obstacle_contacts=c['obstacle'],
                    bounds_exits=c['bounds'], min_robot_distance=world.min_robot_distance,
                    robots=world.names)


def camera_info_msg(width, height, K, frame_id):
    """The overhead camera's CameraInfo (no distortion: plumb_bob with D = 0, R = I, P = [K|0]);
    its stamp is set at each image."""
    m = CameraInfo()
    m.header.frame_id = frame_id
    m.width, m.height = int(width), int(height)
    m.distortion_model = 'plumb_bob'
    m.D = [0.0] * 5
    m.K = [float(v) for v in K.ravel()]
    m.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    m.P = [m.K[0], m.K[1], m.K[2], 0.0, m.K[3], m.K[4], m.K[5], 0.0, 0.0, 0.0, 1.0, 0.0]
    return m


def image_msg(img, t, frame_id):
    """A mono8 Image of the H x W uint8 array ``img`` taken at simulated time ``t`` [s]."""
    m = Image()
    m.header.stamp, m.header.frame_id = stamp(t), frame_id
    m.height, m.width = img.shape
    m.encoding, m.is_bigendian, m.step = 'mono8', 0, img.shape[1]
    m.data = img.tobytes()
    return m
