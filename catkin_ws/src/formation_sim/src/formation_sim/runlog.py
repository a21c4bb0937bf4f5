"""A recorded run (``run.bag``) as arrays, for metrics and plots.

``load_run`` reads the bag through ``bagio`` (the rosbags library: no ROS, no master);
``run_from_messages`` builds the same ``Run`` from any (topic, message, bag time [s]) stream,
rosbag's or rosbags' messages alike (stamps through ``bagio.stamp``).
"""
from dataclasses import dataclass, field
from typing import Dict, List

import numpy as np

from formation_control.angles import yaw_from_quaternion
from formation_sim.bagio import Bag, stamp
from formation_sim.recording import SCENARIO_TOPIC, TRUTH_TOPIC


@dataclass
class Track:
    t: np.ndarray            # [s] simulated time
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    v: np.ndarray            # applied [m/s]
    w: np.ndarray            # applied [rad/s]


@dataclass
class States:
    """One controller's ControllerState messages as columns."""
    t: np.ndarray
    role: np.ndarray
    epoch: np.ndarray
    mode: List[str]
    obstacle: List[str]
    ex: np.ndarray
    ey: np.ndarray
    eth: np.ndarray
    v: np.ndarray
    w: np.ndarray


@dataclass
class Run:
    ground_truth: Dict[str, Track] = field(default_factory=dict)
    states: Dict[str, States] = field(default_factory=dict)
    roles: List[tuple] = field(default_factory=list)        # (t, epoch, slots, standby)
    contacts: List[tuple] = field(default_factory=list)     # (t, kind, a, b, distance)
    heartbeats: List[tuple] = field(default_factory=list)   # (t, robot, role, epoch, health)
    # /sim/stats: (sim_time, robot_contacts, obstacle_contacts, bounds_exits, min_robot_distance)
    sim_stats: List[tuple] = field(default_factory=list)
    # each robot's localization (``pose``), v and w NaN: what check_bag measures without
    # ground truth
    poses: Dict[str, Track] = field(default_factory=dict)
    scenario_text: str = ''     # the runner's /run/scenario (the scenario file), if recorded


def _track(rows):
    """A Track of rows (t, x, y, theta, v, w) in any order (a list or an (n, 6) array)."""
    a = np.array(rows, dtype=float).reshape(-1, 6)
    return Track(*a[np.argsort(a[:, 0], kind='stable')].T)


TEAM_TOPICS = ('/team/roles', '/sim/contacts', '/sim/stats', '/team/heartbeat', SCENARIO_TOPIC,
               TRUTH_TOPIC)
ROBOT_TOPICS = ('ground_truth', 'pose', 'controller/state')


def _add_truth(rows, msg):
    """The samples of a formation_sim/TruthBatch added to ``rows`` {robot: [(n, 6) arrays of
    t, x, y, theta, v, w]} (robots not in ``rows`` skipped)."""
    t = np.array([stamp(s) for s in msg.stamps], dtype=float)
    cols = [np.asarray(c, dtype=float).reshape(len(t), len(msg.robots))
            for c in (msg.x, msg.y, msg.theta, msg.v, msg.w)]
    for j, r in enumerate(msg.robots):
        if r in rows:
            rows[r].append(np.column_stack([t] + [c[:, j] for c in cols]))


def run_topic(topic, truth=False, poses=True):
    """Whether ``run_from_messages`` reads ``topic``: the bag's other topics (/tf, /rosout,
    cmd_vel, ...) are not deserialised, which was half of the report's time; with ``truth``
    (the bag has /sim/truth, which ``run_from_messages`` then takes) neither is the per-robot
    ground_truth, and without ``poses`` neither are the per-robot poses."""
    name = topic.strip('/').split('/', 1)[-1]
    return topic in TEAM_TOPICS or (name in ROBOT_TOPICS
                                    and not (truth and name == 'ground_truth')
                                    and (poses or name != 'pose'))


def load_run(bag_path, robots, poses=True):
    """``run_of`` the bag at ``bag_path``, opened for it."""
    with Bag(bag_path) as bag:
        return run_of(bag, robots, poses)


def run_of(bag, robots, poses=True):
    """The ``Run`` of the open ``bag`` (``bagio.Bag``) for ``robots``; ``poses``: also each
    robot's localization (``Run.poses``, which check_bag measures; the report reads ground
    truth only)."""
    truth = TRUTH_TOPIC in bag.topics()
    return run_from_messages(bag.messages(lambda t: run_topic(t, truth, poses)), robots)


def run_from_messages(messages, robots):
    """The ``Run`` of ``robots`` from (topic, message, bag time [s]) tuples. Ground truth comes
    from ``/sim/truth`` where the bag has it (lossless), else from ``<robot>/ground_truth``
    (bags recorded before it)."""
    gt = {r: [] for r in robots}
    truth = {r: [] for r in robots}
    poses = {r: [] for r in robots}
    st = {r: [] for r in robots}
    run = Run()
    for topic, msg, t_bag in messages:
        parts = topic.strip('/').split('/')
        if len(parts) == 2 and parts[1] == 'ground_truth' and parts[0] in gt:
            p, tw = msg.pose.pose, msg.twist.twist
            q = p.orientation
            gt[parts[0]].append((stamp(msg.header.stamp), p.position.x, p.position.y,
                                 yaw_from_quaternion(q.x, q.y, q.z, q.w), tw.linear.x,
                                 tw.angular.z))
        elif len(parts) == 2 and parts[1] == 'pose' and parts[0] in poses:
            p, q = msg.pose.position, msg.pose.orientation
            poses[parts[0]].append((stamp(msg.header.stamp), p.x, p.y,
                                    yaw_from_quaternion(q.x, q.y, q.z, q.w), np.nan, np.nan))
        elif len(parts) == 3 and parts[1:] == ['controller', 'state'] and parts[0] in st:
            st[parts[0]].append(msg)
        elif topic == TRUTH_TOPIC:
            _add_truth(truth, msg)
        elif topic == '/team/roles':
            run.roles.append((stamp(msg.header.stamp), msg.epoch, tuple(msg.slots),
                              tuple(msg.standby)))
        elif topic == '/sim/contacts':
            run.contacts.append((t_bag, msg.kind, msg.a, msg.b, msg.distance))
        elif topic == '/sim/stats':
            run.sim_stats.append((msg.sim_time, msg.robot_contacts, msg.obstacle_contacts,
                                  msg.bounds_exits, msg.min_robot_distance))
        elif topic == '/team/heartbeat':
            run.heartbeats.append((stamp(msg.header.stamp), msg.robot, msg.role, msg.epoch,
                                   msg.health))
        elif topic == SCENARIO_TOPIC:
            run.scenario_text = msg.data
    if any(truth.values()):
        gt = {r: np.vstack(truth[r]) if truth[r] else [] for r in robots}
    for r in robots:
        run.ground_truth[r] = _track(gt[r])
        run.poses[r] = _track(poses[r])
        m = sorted(st[r], key=lambda s: stamp(s.header.stamp))
        run.states[r] = States(
            t=np.array([stamp(s.header.stamp) for s in m]), role=np.array([s.role for s in m]),
            epoch=np.array([s.epoch for s in m]), mode=[s.mode for s in m],
            obstacle=[s.obstacle for s in m], ex=np.array([s.ex for s in m]),
            ey=np.array([s.ey for s in m]), eth=np.array([s.eth for s in m]),
            v=np.array([s.v for s in m]), w=np.array([s.w for s in m]))
    return run
