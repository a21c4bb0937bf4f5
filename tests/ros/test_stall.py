"""A slow computer slows simulated time and never removes a robot (lockstep, team.launch
sync:=true): a controller stopped with SIGSTOP for 2 s of wall time and resumed keeps its role,
while a controller killed meanwhile is detected as before."""
import os
import signal
import time
import xmlrpc.client

import rosgraph
import rosnode

from diagnostic_msgs.msg import DiagnosticStatus

from formation_control.msg import Heartbeat, RoleTable
from harness import Recorder, wait_until


def node_pid(node):
    uri = rosgraph.Master('/pytest_probe').lookupNode(node)
    return xmlrpc.client.ServerProxy(uri).getPid('/pytest_probe')[2]


def sim_time(beats, robot='robot0'):
    """Simulated time as ``robot`` last reported it: the newest stamp of its heartbeats (one on
    every pose), 0 before any. Robot by robot, never from the last few messages: each
    publisher's heartbeats come on a connection of their own, in bursts when this process
    lags on a loaded machine (18 of one robot in a row with this process niced under three CPU
    burners): the last 50 received can all be another robot's (a suite run with three workers
    failed on a "stall" of 15.87 s, about the simulated time of the stall itself)."""
    return max((b.header.stamp.to_sec() for b in beats.snapshot() if b.robot == robot),
               default=0.0)


def test_a_stalled_controller_keeps_its_role_and_a_killed_one_is_detected(ros):
    roles = Recorder('/team/roles', RoleTable)
    beats = Recorder('/team/heartbeat', Heartbeat)
    try:
        ros.launch('team.launch', speedup=0)
        wait_until(lambda: sim_time(beats) > 10.0, 120, what='10 s of simulated time')
        assert [list(t.slots) for t in roles.snapshot()][-1] == [
            'robot0', 'robot1', 'robot2', 'robot3']
        epoch = roles.snapshot()[-1].epoch
        pid = node_pid('/robot2/controller')
        status = Recorder('/robot0/driver/status', DiagnosticStatus)
        status.wait_count(1, 10)
        os.kill(pid, signal.SIGSTOP)
        try:
            time.sleep(0.5)
            status.clear()
            time.sleep(1.5)            # the stall itself: 2 s of wall time
            # how far time ran past the stalled robot's last heartbeat, from what the robots
            # published (robot0 against robot2), not from when this process sent the signal
            t_stalled, t_now = sim_time(beats, 'robot2'), sim_time(beats)
            during = len(status.snapshot())
        finally:
            os.kill(pid, signal.SIGCONT)
            status.close()
        # simulated time waited for the stalled robot (a tick is 1/30 s)
        assert t_now - t_stalled < 0.2, (t_stalled, t_now)
        # and the others' driver status went on (every 0.2 s of wall time, as while paused):
        # without it a 2 s stall looked like a silent driver to them, and robot0 reported
        # NO_DRIVER as time ran on (a false failure, seen in a fresh-clone CI run)
        assert during >= 5, during
        t_resume = sim_time(beats)
        wait_until(lambda: sim_time(beats) > t_resume + 10.0, 120,
                   what='10 s of simulated time after the stall')
        assert roles.snapshot()[-1].epoch == epoch, [list(t.slots) for t in roles.snapshot()]
        bad = [(b.robot, b.health, b.reason) for b in beats.snapshot() if b.health != Heartbeat.OK]
        assert not bad, bad[:5]

        rosnode.kill_nodes(['/robot3/controller'])
        wait_until(lambda: list(roles.snapshot()[-1].slots) == ['robot0', 'robot1', 'robot2', ''],
                   60, what='the role table without robot3')
        table = roles.snapshot()[-1]
        last = max(b.header.stamp.to_sec() for b in beats.snapshot() if b.robot == 'robot3')
        assert 0.0 < table.header.stamp.to_sec() - last <= 0.3
    finally:
        for rec in (roles, beats):
            rec.close()
