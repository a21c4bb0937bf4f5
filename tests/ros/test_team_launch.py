"""team.launch as a user runs it: from a roster and a formations file, 16 robots, bad input."""
import math
import os
import subprocess

import pytest
import rosnode
import rospy
import yaml
from nav_msgs.msg import Odometry

from formation_control.angles import yaw_from_quaternion
from formation_control.msg import RoleTable
from formation_sim.msg import SimStats
from harness import ROOT, Recorder, wait_until

DATA = os.path.join(ROOT, 'tests', 'data')
SIX = ['alpha', 'bravo', 'charlie', 'delta', 'echo', 'foxtrot']


def latest(rec):
    msgs = rec.snapshot()
    return msgs[-1] if msgs else None


def test_roster_and_formations_file_bring_up_the_team(ros):
    """Six robots named by a roster (two of them on a roslaunch <machine>, this computer) in a
    column from a user's formations file: roles in roster order, followers on their slots."""
    stats = Recorder('/sim/stats', SimStats)
    roles = Recorder('/team/roles', RoleTable)
    gt = {r: Recorder('/%s/ground_truth' % r, Odometry) for r in SIX}
    try:
        ros.launch('team.launch', roster=os.path.join(DATA, 'roster_six.yaml'),
                   formations=os.path.join(DATA, 'formations_hex.yaml'), formation='column',
                   speedup=0)
        wait_until(lambda: latest(stats) and latest(stats).sim_time > 40.0, 180,
                   what='40 s of simulated time')
        assert list(latest(stats).robots) == SIX
        table = latest(roles)
        assert list(table.slots) == SIX and table.epoch == 1, table
        nodes = rosnode.get_node_names()
        assert all('/%s/controller' % r in nodes for r in SIX), nodes
        # the column: follower k sits 0.6 k m straight behind the leader (poses of one instant:
        # the simulator stamps every robot's ground truth with the same times)
        msgs = {r: gt[r].snapshot() for r in SIX}
        t_common = min(m[-1].header.stamp for m in msgs.values())
        pos = {}
        for r in SIX:
            m = next(m for m in reversed(msgs[r]) if m.header.stamp == t_common)
            q = m.pose.pose.orientation
            pos[r] = (m.pose.pose.position.x, m.pose.pose.position.y,
                      yaw_from_quaternion(q.x, q.y, q.z, q.w))
        x0, y0, th0 = pos['alpha']
        for k, r in enumerate(SIX[1:], start=1):
            x, y, _ = pos[r]
            sx, sy = x0 - 0.6 * k * math.cos(th0), y0 - 0.6 * k * math.sin(th0)
            assert math.hypot(x - sx, y - sy) < 0.1, (r, x, y, sx, sy)
        assert latest(stats).robot_contacts == 0
    finally:
        for rec in [stats, roles] + list(gt.values()):
            rec.close()


def test_sixteen_robots_without_editing_xml(ros):
    roles = Recorder('/team/roles', RoleTable)
    try:
        ros.launch('team.launch', robots=16, speedup=0)
        names = ['robot%d' % i for i in range(16)]
        wait_until(lambda: latest(roles) and len(latest(roles).standby) == 12, 240,
                   what='a role table with 4 roles and 12 robots in standby')
        table = latest(roles)
        assert list(table.slots) == names[:4] and list(table.standby) == names[4:]
        nodes = rosnode.get_node_names()
        assert all('/%s/controller' % r in nodes for r in names)
    finally:
        roles.close()


def test_bad_roster_stops_roslaunch_before_any_node(ros, tmp_path):
    bad = tmp_path / 'roster.yaml'
    bad.write_text('robots:\n  - {name: a, tag_id: 1, address: 10.0.0.1}\n'
                   '  - {name: a, tag_id: 2, address: 10.0.0.2}\ntag_size: 0.04\n'
                   'tag_height: 0.05\n')
    before = set(rosnode.get_node_names())
    res = subprocess.run(['roslaunch', os.path.join(ROOT, 'launch', 'team.launch'),
                          'roster:=%s' % bad], env=ros.env, capture_output=True, text=True,
                         timeout=120)
    assert res.returncode != 0
    out = res.stdout + res.stderr
    assert "%s: robots[1].name: duplicate robot 'a'. Fix: list each robot once" % bad in out
    assert set(rosnode.get_node_names()) == before          # nothing was started
    assert not rospy.has_param('/sim')


def roslaunch(ros, launch, *args, dump=False):
    cmd = ['roslaunch'] + (['--dump-params'] if dump else []) + [
        os.path.join(ROOT, 'launch', launch)] + list(args)
    return subprocess.run(cmd, env=ros.env, capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize('launch, args, line', [
    ('team.launch', ['sim:=hil'], "team.launch: sim:=hil runs e-puck2 drivers, but the robot "
     "profile is 'generic'. Fix: profile: epuck2 in the scenario, or sim:=true"),
    ('team.launch', ['sim:=false', 'scenario:=e4_leader_failure'], 'team.launch: sim:=false with '
     'localization ideal: without the simulator only the overhead camera gives poses'),
    ('team.launch', ['sim:=false', 'localization:=camera', 'scenario:=e4_leader_failure'],
     'team.launch: sim:=false drives the real robots, whose addresses come from a roster: none '
     'given'),
    ('team.launch', ['scenario:=%s' % os.path.join(DATA, 'camera_bad.yaml')],
     "camera_bad.yaml: camera.resolution: expected [width, height] in pixels, got [1920]"),
    ('team.launch', ['scenario:=%s' % os.path.join(DATA, 'bad_gains.yaml')],
     "bad_gains.yaml: controller.eps: expected a number, got 'fast'. Fix:"),
    # /sim's own options, read by its parser (check_sim) before any node starts
    ('team.launch', ['scenario:=%s' % os.path.join(DATA, 'bad_sim.yaml')],
     'bad_sim.yaml: sim.physics_rate: must be positive, got -100.0. Fix:'),
    ('team.launch', ['speedup:=fast'], "team.launch: speedup:=fast: expected a number, got "
     "'fast'. Fix: correct it, or leave it out for the scenario's value"),
    ('robot.launch', ['robot:=robot9'], 'team.launch: robot:=robot9: not in the team robot0 '
     'robot1 robot2 robot3. Fix: give one of them'),
])
def test_a_mode_not_available_or_an_unknown_robot_stops_before_any_node(ros, launch, args, line):
    """Sim, hil or real is a launch choice: what this workspace cannot run yet stops with one
    clear line, never silently falls back (a scenario saying camera never runs ideal)."""
    before = set(rosnode.get_node_names())
    res = roslaunch(ros, launch, *args)
    assert res.returncode != 0
    assert line in res.stdout + res.stderr, res.stdout + res.stderr
    assert set(rosnode.get_node_names()) == before


def test_simulated_time_only_when_the_simulator_runs_and_defaults_defer_to_the_scenario(ros):
    res = roslaunch(ros, 'team.launch', dump=True)
    assert res.returncode == 0, res.stderr
    params = yaml.safe_load(res.stdout)
    assert params['/use_sim_time'] is True
    # launch defaults left empty: the simulator takes the scenario's localization and speed-up
    assert params['/sim/localization'] == '' and params['/sim/speedup'] == ''
    assert params['/team/bringup/sim'] == 'true'
