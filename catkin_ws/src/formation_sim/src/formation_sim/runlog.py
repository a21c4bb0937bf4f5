"""A recorded run (``run.bag``) as arrays, for metrics and plots.

``load_run`` reads the bag with the rosbag API (no master needed).
"""
from dataclasses import dataclass, field
from typing import Dict, List

import numpy as np
import rosbag

from formation_control.angles import yaw_from_quaternion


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


def load_run(bag_path, robots):
    gt = {r: [] for r in robots}
    st = {r: [] for r in robots}
    run = Run()
    with rosbag.Bag(bag_path) as bag:
        for topic, msg, stamp in bag.read_messages():
            parts = topic.strip('/').split('/')
            if len(parts) == 2 and parts[1] == 'ground_truth' and parts[0] in gt:
                p, tw = msg.pose.pose, msg.twist.twist
                q = p.orientation
                gt[parts[0]].append((msg.header.stamp.to_sec(), p.position.x, p.position.y,
                                     yaw_from_quaternion(q.x, q.y, q.z, q.w), tw.linear.x,
                                     tw.angular.z))
            elif len(parts) == 3 and parts[1:] == ['controller', 'state'] and parts[0] in st:
                st[parts[0]].append(msg)
            elif topic == '/team/roles':
                run.roles.append((msg.header.stamp.to_sec(), msg.epoch, tuple(msg.slots),
                                  tuple(msg.standby)))
            elif topic == '/sim/contacts':
                run.contacts.append((stamp.to_sec(), msg.kind, msg.a, msg.b, msg.distance))
            elif topic == '/sim/stats':
                run.sim_stats.append((msg.sim_time, msg.robot_contacts, msg.obstacle_contacts,
                                      msg.bounds_exits, msg.min_robot_distance))
            elif topic == '/team/heartbeat':
                run.heartbeats.append((msg.header.stamp.to_sec(), msg.robot, msg.role, msg.epoch,
                                       msg.health))
    for r in robots:
        a = np.array(sorted(gt[r]), dtype=float).reshape(-1, 6)
        run.ground_truth[r] = Track(*a.T)
        m = sorted(st[r], key=lambda s: s.header.stamp.to_sec())
        run.states[r] = States(
            t=np.array([s.header.stamp.to_sec() for s in m]), role=np.array([s.role for s in m]),
            epoch=np.array([s.epoch for s in m]), mode=[s.mode for s in m],
            obstacle=[s.obstacle for s in m], ex=np.array([s.ex for s in m]),
            ey=np.array([s.ey for s in m]), eth=np.array([s.eth for s in m]),
            v=np.array([s.v for s in m]), w=np.array([s.w for s in m]))
    return run
