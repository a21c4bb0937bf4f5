"""The tick order (README "Tick order") through a real controller node: what a follower commands
at each tick does not depend on the order in which that tick's inputs reach it. The test feeds
robot1 of s4_nominal (a follower) the camera's poses (the leader's, then its own) and the
leader's state in an adversarial order (its pose of tick k before the leader's state of tick
k-1, which it must wait for, as the leader had its pose of k-1), and checks
every command against the ROS-free RobotController fed the same messages in the order of the
protocol. Wall-clock time (no simulator); the stamps are the instants of publication. The pose
topics (localization camera); the ticks of /team/poses bring every pose at once, and the same
wait covers the leader's state (and the role table, tests/unit/test_team_view.py). The second
test feeds ticks of /team/poses across a leader change: the new leader's first state is owed."""
import math
import sys
import time

import rospy
from geometry_msgs.msg import PoseStamped
from std_msgs.msg import Bool

from formation_control.msg import ControllerState, LeaderState, RoleTable, TeamPoses
from formation_control.paths import SCENARIO_DIR
from formation_control.posture import LeaderState as Leader
from formation_control.profiles import get_profile
from formation_control.robot_controller import RobotController
from formation_control.roles import RoleTable as CoreTable
from formation_control.scenario import load
from harness import Recorder, wait_until

ROBOT, LEADER = 'robot1', 'robot0'
SLOTS = ['robot0', 'robot1', 'robot2', 'robot3']
POSE = (3.3, -0.7, 1.6)              # near robot1's slot, behind the leader
LATE = 0.25                          # [s wall] the leader's state comes this much after the pose


def leader_at(k):
    """The leader's state at tick k: on the 4 m circle, moving."""
    a = 0.035 * 0.05 * k
    return Leader(4.0 * math.cos(a), 4.0 * math.sin(a), a + math.pi / 2, 0.14, 0.035)


def leader_pose(k):
    """The leader's pose at tick k, where its state puts it."""
    s = leader_at(k)
    return s.x, s.y, s.theta


def test_a_followers_commands_do_not_depend_on_the_order_its_inputs_arrive_in(ros):
    node = ros.start(['rosrun', 'formation_control', 'controller', '__ns:=/' + ROBOT,
                      '_scenario:=s4_nominal', '_robot:=' + ROBOT, '_input_wait:=2.0',
                      '_localization:=camera'],
                     'controller_tick_order')
    pose_pub = rospy.Publisher('/%s/pose' % ROBOT, PoseStamped, queue_size=10)
    leader_pose_pub = rospy.Publisher('/%s/pose' % LEADER, PoseStamped, queue_size=10)
    ls_pub = rospy.Publisher('/team/leader_state', LeaderState, queue_size=10)
    roles = rospy.Publisher('/team/roles', RoleTable, queue_size=1, latch=True)
    # each tick's command, stamped with its pose (the heartbeat loop's stops are not ticks)
    states = Recorder('/%s/controller/state' % ROBOT, ControllerState)
    try:
        wait_until(lambda: pose_pub.get_num_connections() and ls_pub.get_num_connections()
                   and leader_pose_pub.get_num_connections(), 30,
                   what='the controller to subscribe')
        table = RoleTable(epoch=1, slots=SLOTS, standby=[])
        table.header.stamp = rospy.Time.now()
        roles.publish(table)
        time.sleep(0.5)                          # the table is in before the first tick

        def pose(stamp, k):
            """The camera's poses of tick k: the leader's (it leads on it), then ours."""
            for pub, (x, y, theta) in ((leader_pose_pub, leader_pose(k)), (pose_pub, POSE)):
                m = PoseStamped()
                m.header.frame_id, m.header.stamp = 'world', stamp
                m.pose.position.x, m.pose.position.y = x, y
                m.pose.orientation.z = math.sin(theta / 2)
                m.pose.orientation.w = math.cos(theta / 2)
                pub.publish(m)

        def state(stamp, s):
            m = LeaderState(robot=LEADER, epoch=1, x=s.x, y=s.y, theta=s.theta, v=s.v, w=s.w,
                            v_dot=s.v_dot, w_dot=s.w_dot)
            m.header.stamp = stamp
            ls_pub.publish(m)

        # Per tick, what reaches the follower, in this order. 'state', k: the leader's state of
        # tick k; 'late': after LATE s of wall time. Early ticks (1, 4): the leader's state of
        # the tick comes before the pose and must not count; late ticks (3, 6): the pose comes
        # before the leader's state of the previous tick, which the follower must wait for.
        ticks = [[('pose', 0), ('state', 0)],
                 [('state', 1), ('pose', 1)],
                 [('pose', 2)],
                 [('pose', 3), ('late', 2), ('state', 3)],
                 [('state', 4), ('pose', 4)],
                 [('pose', 5)],
                 [('pose', 6), ('late', 5), ('state', 6)]]
        stamps = []
        for k, steps in enumerate(ticks):
            n = len(states.snapshot())
            stamps.append(rospy.Time.now())
            for what, j in steps:
                if what == 'late':
                    time.sleep(LATE)
                if what == 'pose':
                    pose(stamps[j], j)
                else:
                    state(stamps[j], leader_at(j))
                time.sleep(0.02)
            states.wait_count(n + 1, 10, 'the command of tick %d' % k)
        by_stamp = {m.header.stamp: (m.v, m.w) for m in states.snapshot()}
        got = [by_stamp[t] for t in stamps]

        # the ROS-free controller, fed in the protocol's order: at tick k the states of the
        # ticks before k are in, the one of tick k comes after the pose
        core = RobotController(ROBOT, load('%s/s4_nominal.yaml' % SCENARIO_DIR),
                               get_profile('generic'))
        core.on_roles(CoreTable(epoch=1, slots=tuple(SLOTS), standby=()))
        want = []
        for k, t in enumerate(stamps):
            core.on_other_pose(LEADER, *leader_pose(k)[:2], t.to_sec())
            want.append(core.on_pose(t.to_sec(), POSE).cmd)
            core.on_leader_state(LEADER, t.to_sec(), leader_at(k))
        assert want[0] == (0.0, 0.0) and any(v != 0.0 for v, _ in want[1:]), want
        for k, (g, w) in enumerate(zip(got, want)):
            assert abs(g[0] - w[0]) < 1e-9 and abs(g[1] - w[1]) < 1e-9, (k, got, want)
    finally:
        for p in (pose_pub, leader_pose_pub, ls_pub, roles):
            p.unregister()
        states.close()
    assert 'Traceback' not in node.output(), node.output()


# the peer that stands for the new leader's controller: its node is /robot0/controller, as
# robot.launch names it, and it sends on /team/leader_state what the test gives it
PEER = '''
import rospy
from formation_control.msg import LeaderState
from std_msgs.msg import Bool
rospy.init_node('controller')
out = rospy.Publisher('/team/leader_state', LeaderState, queue_size=10, tcp_nodelay=True)
ready = rospy.Publisher('/tick_order_peer/ready', Bool, queue_size=1, latch=True)
rospy.Subscriber('/tick_order_peer/say', LeaderState, out.publish, queue_size=10)
while not rospy.is_shutdown() and out.get_num_connections() < 1:
    rospy.sleep(0.05)
ready.publish(True)
rospy.spin()
'''
NEW = 'robot0'                       # takes the lead from robot2 at tick 3
FAR = {'robot0': (20.0, 20.0), 'robot2': (25.0, 20.0), 'robot3': (30.0, 20.0)}


def test_a_follower_waits_for_a_new_leaders_first_state(ros):
    """Ticks of /team/poses (ideal localization): robot2 leads up to tick 2, robot0 from tick 3
    (epoch 2). At tick 4 robot1 is owed robot0's first state, of tick 3, which comes 0.3 s of
    wall time after tick 4's poses, longer than ``~input_wait`` (0.1 s): the follower waits for
    it (robot0's controller is linked) and tracks at tick 4, as the ROS-free controller fed in
    the protocol's order does. Before, nothing was owed of a leader that had sent no state yet,
    and whether it was in decided (README "Tick order")."""
    node = ros.start(['rosrun', 'formation_control', 'controller', '__ns:=/' + ROBOT,
                      '_scenario:=s4_nominal', '_robot:=' + ROBOT, '_input_wait:=0.1',
                      '_localization:=ideal'],    # (the test above left camera on the master)
                     'controller_new_leader')
    ros.start([sys.executable, '-c', PEER, '__ns:=/' + NEW, '__name:=controller'], 'peer')
    poses_pub = rospy.Publisher('/team/poses', TeamPoses, queue_size=10, tcp_nodelay=True)
    ls_pub = rospy.Publisher('/team/leader_state', LeaderState, queue_size=10)
    say = rospy.Publisher('/tick_order_peer/say', LeaderState, queue_size=10)
    roles = rospy.Publisher('/team/roles', RoleTable, queue_size=10)
    ready = Recorder('/tick_order_peer/ready', Bool)
    states = Recorder('/%s/controller/state' % ROBOT, ControllerState)
    tables = [(1, ['robot2', 'robot1', 'robot0', 'robot3']), (2, SLOTS)]
    try:
        wait_until(lambda: all(p.get_num_connections() for p in (poses_pub, ls_pub, say,
                                                                 roles)), 30,
                   what='the controller and the peer to subscribe')
        ready.wait_count(1, 30, 'the peer linked to the controller')
        time.sleep(0.5)                          # (the controller's end of that link)
        for epoch, slots in tables:
            table = RoleTable(epoch=epoch, slots=slots, standby=[])
            table.header.stamp = rospy.Time.now()
            roles.publish(table)
        time.sleep(0.5)                          # both tables are in before the first tick

        def leader_of(k):
            return 'robot2' if k < 3 else NEW

        def epoch_of(k):
            return 1 if k < 3 else 2

        def others_at(k):
            """(robot, x, y, theta) of the others at tick k: the leader where its state puts
            it."""
            return [(r,) + (leader_pose(k) if r == leader_of(k) else FAR[r] + (0.0,))
                    for r in ('robot0', 'robot2', 'robot3')]

        def send_state(stamp, k):
            s = leader_at(k)
            m = LeaderState(robot=leader_of(k), epoch=epoch_of(k), x=s.x, y=s.y,
                            theta=s.theta, v=s.v, w=s.w, v_dot=s.v_dot, w_dot=s.w_dot)
            m.header.stamp = stamp
            (ls_pub if k < 3 else say).publish(m)

        stamps = []
        for k in range(6):
            n = len(states.snapshot())
            stamps.append(rospy.Time.now())
            robots, x, y, theta = zip(*others_at(k), (ROBOT,) + POSE)
            m = TeamPoses(robots=robots, stamps=[stamps[k]] * 4, x=x, y=y, theta=theta,
                          epoch=epoch_of(k))
            m.header.stamp, m.header.frame_id = stamps[k], 'world'
            poses_pub.publish(m)
            if k == 4:                           # robot0's first state, of tick 3: late
                time.sleep(LATE + 0.05)
                send_state(stamps[3], 3)
            if k != 3:
                time.sleep(0.02)
                send_state(stamps[k], k)
            states.wait_count(n + 1, 10, 'the command of tick %d' % k)
            if k == 0:      # a follower's second tick is owed nothing: the state must be in
                time.sleep(0.2)
        got = {m.header.stamp: (m.mode, m.v, m.w) for m in states.snapshot()}
        got = [got[t] for t in stamps]

        core = RobotController(ROBOT, load('%s/s4_nominal.yaml' % SCENARIO_DIR),
                               get_profile('generic'))
        for epoch, slots in tables:
            core.on_roles(CoreTable(epoch=epoch, slots=tuple(slots), standby=()))
        want = []
        for k, t in enumerate(stamps):
            tick = core.on_tick(t.to_sec(), POSE, [(r, x, y, t.to_sec()) for r, x, y, _ in
                                                   others_at(k)], epoch_of(k))
            want.append((tick.out.mode,) + tick.cmd)
            core.on_leader_state(leader_of(k), t.to_sec(), leader_at(k))
        assert want[3][0] == 'waiting' and want[4][0] != 'waiting', want
        for k, (g, w) in enumerate(zip(got, want)):
            assert g[0] == w[0] and abs(g[1] - w[1]) < 1e-9 and abs(g[2] - w[2]) < 1e-9, (
                k, got, want)
    finally:
        for p in (poses_pub, ls_pub, say, roles):
            p.unregister()
        for rec in (ready, states):
            rec.close()
    assert 'Traceback' not in node.output(), node.output()
