"""Ctrl-C on ``roslaunch launch/team.launch robots:=6``, as a user does it: every node of the
team stops on SIGINT within roslaunch's first grace period (the bring-up stops the robots it
started, then exits), roslaunch exits 0 without an error line, and nothing is left running.

Ctrl-C in a terminal sends SIGINT to the foreground process group, which holds roslaunch alone
(roslaunch starts every node in a session of its own): here roslaunch leads its own group, and
SIGINT goes to that group. How long the stop takes is a benchmark row (benchmarks/run.py), not
an assertion here.
"""
import os
import signal
import subprocess
import time
import uuid

import rosnode

from formation_sim.msg import SimStats
from formation_sim.runner import registered
from harness import LAUNCH_DIR, Proc, Recorder, wait_until

ROBOTS = ['robot%d' % i for i in range(6)]
TEAM_NODES = {'/sim', '/team/bringup', '/team/role_manager'} | {
    '/%s/controller' % r for r in ROBOTS}
MARKER = 'FC_SHUTDOWN_RUN'


def processes_with(marker):
    """Live processes (pid, command line) whose environment holds ``marker`` (not zombies)."""
    found = []
    for pid in filter(str.isdigit, os.listdir('/proc')):
        try:
            with open('/proc/%s/environ' % pid, 'rb') as f:
                if marker.encode() not in f.read().split(b'\0'):
                    continue
            with open('/proc/%s/stat' % pid) as f:
                if f.read().split(') ')[-1].startswith('Z'):
                    continue
            with open('/proc/%s/cmdline' % pid, 'rb') as f:
                found.append((int(pid), f.read().replace(b'\0', b' ').decode(errors='replace')))
        except (FileNotFoundError, ProcessLookupError, PermissionError):
            continue
    return found


def test_sigint_stops_the_whole_team_cleanly(ros, tmp_path):
    run = uuid.uuid4().hex
    marker = '%s=%s' % (MARKER, run)
    env = dict(ros.env, **{MARKER: run})     # every process of this team carries the marker
    stats = Recorder('/sim/stats', SimStats)
    team = Proc(['roslaunch', os.path.join(LAUNCH_DIR, 'team.launch'), 'robots:=6'], env,
                str(tmp_path / 'team.log'))
    ros.procs.append(team)            # torn down by the fixture should the test fail early
    try:
        wait_until(lambda: TEAM_NODES <= set(rosnode.get_node_names()), 120,
                   what='the team nodes %s' % sorted(TEAM_NODES))
        # the team is running: simulated time has started (every robot heard) and advances
        wait_until(lambda: stats.snapshot() and stats.snapshot()[-1].sim_time > 2.0, 120,
                   what='2 s of simulated time')
        os.killpg(team.popen.pid, signal.SIGINT)              # Ctrl-C
        try:
            code = team.popen.wait(90)      # generous: roslaunch's own escalation ends by 17 s
        except subprocess.TimeoutExpired:
            code = None
        out = team.output()
        assert code == 0, out
        # no error line: no escalation (roslaunch's: "escalating to SIGTERM", "... SIGKILL",
        # "required SIGKILL. May still be running."), no node dying with an error, no traceback
        bad = [line for line in out.splitlines() if any(s in line for s in (
            'escalating', 'required SIGKILL', 'Shutdown errors', 'has died', 'Traceback',
            '[ERROR]', '[FATAL]'))]
        assert not bad, '\n'.join(bad)
        # Nothing of the team outlives roslaunch (the bring-up's controllers run in sessions
        # of their own, out of reach of a process-group kill), given a moment to be reaped.
        left = processes_with(marker)
        deadline = time.monotonic() + 3.0
        while left and time.monotonic() < deadline:
            time.sleep(0.1)
            left = processes_with(marker)
        assert not left, left
        # and each node left the master itself (a killed node stays registered), parameter
        # subscriptions included: a name the master still holds makes the master shut down
        # whatever node has its old address when a node of that name starts again
        still = {n for n in TEAM_NODES if registered(n)}
        assert not still, 'the master still holds %s' % sorted(still)
    finally:
        stats.close()
        for pid, _ in processes_with(marker):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
