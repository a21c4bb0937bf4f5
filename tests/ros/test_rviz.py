"""rviz monitoring of the team: ``team.launch rviz:=true`` under a virtual X server (Xvfb),
checked on screenshots of the root window.

What must be drawn, found by colour in the 3D view (rviz draws marker colours unshaded in the
top-down orthographic view of rviz/team.rviz):

* the robots (the controllers' /team/markers): the leader's colour and the role-1 and role-3
  colours (formation_control.colours.ROLE_COLOURS);
* the reference path (/team/monitor/markers);
* every display's status Ok (no Warn or Error text in the Displays panel);
* after the controller on role 3 is killed: a red X (the monitor's failed-robot marker) where
  its body stands, and no role-3 colour left (the dead controller's markers expire and nobody
  else is on role 3: three robots fill roles 0-2);
* and rviz's output (output="screen": in the launch output, told from the rospy nodes' lines
  by rosconsole's format) holds its start-up lines and no line containing "ERROR".

The screenshots are kept in the test's tmp_path (team.png, failed.png).
"""
import contextlib
import os
import re
import subprocess
import threading
import time
import warnings

import numpy as np
import pytest
import rospy
from nav_msgs.msg import Odometry
from PIL import Image
from rosgraph_msgs.msg import Clock

from formation_control.msg import RoleTable
from harness import wait_until

ROBOTS = ['robot0', 'robot1', 'robot2', 'robot3']   # s4_nominal, the default of team.launch
LEADER = (1.0, 0.8, 0.0)          # formation_control.colours.ROLE_COLOURS[0], [1], [3]
ROLE1 = (0.1, 0.6, 1.0)
ROLE3 = (0.8, 0.3, 0.9)
REFERENCE = (0.85, 0.85, 0.85)    # markers.REFERENCE_COLOUR
CROSS = (1.0, 0.15, 0.15)         # markers.CROSS_COLOUR
BACKGROUND = (48, 48, 48)         # rviz/team.rviz Background Color: the 3D view
# rviz's status colours (rviz/properties/status_property.cpp) in the Displays panel
WARN, ERROR = (192 / 255, 128 / 255, 0.0), (192 / 255, 32 / 255, 32 / 255)
SCALE = 62.0                      # rviz/team.rviz TopDownOrtho Scale [px/m], centred on (0, 0)
TOL = 0.04                        # per channel, of 1
# Pixel counts (measured: 225-275 leader, 115-175 role 1 and 3, 2300-2400 reference, 50-90 X,
# 4 Warn/Error-coloured in the panel when every display is Ok, some 250 with one "Warn" line,
# 0 role 3 after the failure, 44 when the dead controller's markers stay). A robot's disc (diameter 0.21 m) is ~130 px at 62 px/m (its desired-slot arrow and
# TF axes cover part of it), its label ~40, the leader's ring ~80; the reference circle
# (r = 4 m, 0.04 m wide) ~2400 px.
MIN_LEADER = 150                  # more than the monitor's ring alone
MIN_ROBOT = 80
MIN_REFERENCE = 1000
MIN_CROSS = 50                    # the X: two strokes of ~18 x 2.6 px, plus the label
MAX_GONE = 15                     # role-3 colour left once its robot failed
MAX_STATUS = 30                   # Warn/Error-coloured pixels in the Displays panel


# rviz's log lines (rosconsole, C++): colour code, level, time with nanoseconds, e.g.
# "\x1b[0m[ INFO] [1797095971.838659100, 12.340000000]: rviz version 1.14.19". The team's other
# nodes are rospy ("[INFO] [1797095971.838659, 12.340000]: ..."): their lines share the launch
# output (rviz runs with output="screen") but are not rviz's.
ROSCONSOLE_LINE = re.compile(r'\x1b\[[0-9;]*m\[ ?(DEBUG|INFO|WARN|ERROR|FATAL)\] \[\d+\.\d{9}[],]')


def rviz_lines(output):
    """rviz's own log lines in the launch output."""
    return [line for line in output.splitlines() if ROSCONSOLE_LINE.search(line)]


class RvizStartRetry(UserWarning):
    """rviz crashed while starting and the team was started again (start_team): shown and
    counted in pytest's warnings summary, so a retried pass is never a silent one."""


def free_display():
    for n in range(90, 200):
        if not os.path.exists('/tmp/.X11-unix/X%d' % n) and not os.path.exists('/tmp/.X%d-lock' % n):
            return n
    raise RuntimeError('no free X display number in 90..199')


@contextlib.contextmanager
def extra_env(ros, **values):
    """Processes started inside get these environment variables as well (ros.env is what the
    harness starts processes with)."""
    saved = dict(ros.env)
    ros.env.update(values)
    try:
        yield
    finally:
        ros.env.clear()
        ros.env.update(saved)


class Latest:
    """The newest message of a topic."""

    def __init__(self, topic, msg_type):
        self.msg, self.lock = None, threading.Lock()
        self.sub = rospy.Subscriber(topic, msg_type, self._cb, queue_size=1)

    def _cb(self, msg):
        with self.lock:
            self.msg = msg

    def get(self):
        with self.lock:
            return self.msg

    def close(self):
        self.sub.unregister()


def screenshot(display, path):
    subprocess.run(['import', '-display', ':%d' % display, '-window', 'root', path], check=True,
                   timeout=60, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return np.asarray(Image.open(path).convert('RGB')).astype(float) / 255.0


def view_of(img):
    """The 3D view: the bounding box of the background colour. Returns (top, bottom, left,
    right) and a function world (x, y) -> pixel (row, column); None before rviz shows it."""
    bg = np.all(np.abs(img * 255 - BACKGROUND) < 0.5, axis=2)
    # rows and columns mostly of background (the GUI has a few such pixels elsewhere)
    rows, cols = np.nonzero(bg.mean(axis=1) > 0.3)[0], np.nonzero(bg.mean(axis=0) > 0.3)[0]
    if rows.size < 300 or cols.size < 300:
        return None
    box = rows.min(), rows.max() + 1, cols.min(), cols.max() + 1
    r0, c0 = (box[0] + box[1]) / 2.0, (box[2] + box[3]) / 2.0
    return box, lambda x, y: (int(round(r0 - SCALE * y)), int(round(c0 + SCALE * x)))


def count(img, rgb, box=None):
    """Pixels within TOL of ``rgb`` in each channel, inside box (top, bottom, left, right)."""
    if box is not None:
        top, bottom, left, right = (max(0, int(v)) for v in box)
        img = img[top:bottom, left:right]
    return int(np.all(np.abs(img - np.array(rgb)) <= TOL, axis=2).sum())


def panel_status(img, box):
    """Warn- and Error-coloured pixels in the Displays panel (left of the 3D view)."""
    panel = (box[0], box[1], 0, box[2])
    return count(img, WARN, panel) + count(img, ERROR, panel)


def shoot_until(team, display, path, check, timeout, what):
    """Screenshots until ``check(img)`` returns a true value (counts); AssertionError with the
    last counts after ``timeout`` s."""
    deadline, last = time.monotonic() + timeout, None
    while True:
        died = rviz_died(team)
        assert not died, 'rviz died: %s' % died
        img = screenshot(display, path)
        ok, last = check(img)
        if ok:
            return last
        if time.monotonic() > deadline:
            raise AssertionError('%s: not drawn within %.0f s; last pixel counts %s (screenshot %s)'
                                 % (what, timeout, last, path))
        time.sleep(1.0)


def test_rviz_shows_the_team(ros, tmp_path):
    display = free_display()
    # Started through the harness: the ros fixture stops it (after the team) when the test ends.
    xvfb = ros.start(['Xvfb', ':%d' % display, '-screen', '0', '1280x1024x24', '-nolisten',
                      'tcp'], 'xvfb')
    wait_until(lambda: os.path.exists('/tmp/.X11-unix/X%d' % display) or not xvfb.alive(), 20,
               what='Xvfb on :%d' % display)
    assert xvfb.alive(), 'Xvfb died: %s' % xvfb.output()

    roles = Latest('/team/roles', RoleTable)
    clock = Latest('/clock', Clock)
    truth = {r: Latest('/%s/ground_truth' % r, Odometry) for r in ROBOTS}
    try:
        check_team(ros, display, tmp_path, roles, clock, truth)
    finally:
        for sub in [roles, clock] + list(truth.values()):
            sub.close()


def rviz_died(team):
    """The launch output's line saying that rviz died, or None."""
    m = re.search(r'.*\[rviz-\d+\] process has died.*', team.output())
    return m.group(0) if m else None


def start_team(ros, display, roles, clock):
    """``team.launch rviz:=true speedup:=2`` on the display; returns it once the four robots have
    roles and 10 s of simulated time have passed.

    rviz (1.14, OGRE 1.12, Mesa's software renderer) crashed once in about 30 starts on this
    machine ("free(): invalid next size"), before it had made its OpenGL context, i.e. before it
    read a message of ours. Such a start-up crash is retried once (logged); any other death of
    rviz, or a second start-up crash, fails the test. The retry is a warning in pytest's
    output (``RvizStartRetry``, counted in its summary) as well as in the ROS log."""
    for attempt in (1, 2):
        roles.msg = clock.msg = None
        with extra_env(ros, DISPLAY=':%d' % display, LIBGL_ALWAYS_SOFTWARE='1'):
            team = ros.launch('team.launch', rviz='true', speedup=2)

        def full_team():
            t, c = roles.get(), clock.get()
            return (t is not None and sorted(t.slots) == ROBOTS and c is not None
                    and c.clock.to_sec() >= 10.0)
        wait_until(lambda: full_team() or not team.alive() or rviz_died(team), 120,
                   interval=0.2, what='all four robots with a role and 10 s of simulated time')
        assert team.alive(), team.output()[-3000:]
        died = rviz_died(team)
        if died and attempt == 1 and 'OpenGl version:' not in team.output():
            text = 'test_rviz: rviz crashed while starting (%s); starting the team again' % died
            rospy.logwarn(text)
            warnings.warn(text, RvizStartRetry)
            team.stop()
            continue
        assert not died, 'rviz died: %s\n%s' % (died, team.output()[-3000:])
        return team


def check_team(ros, display, tmp_path, roles, clock, truth):
    team = start_team(ros, display, roles, clock)

    # -- the team: leader, role 1 and role 3 colours, the reference path ----------------
    def team_drawn(img):
        if view_of(img) is None:
            return False, 'no rviz 3D view'
        box, _ = view_of(img)
        c = {'leader': count(img, LEADER, box), 'role1': count(img, ROLE1, box),
             'role3': count(img, ROLE3, box), 'reference': count(img, REFERENCE, box),
             'status': panel_status(img, box)}
        return (c['leader'] >= MIN_LEADER and min(c['role1'], c['role3']) >= MIN_ROBOT
                and c['reference'] >= MIN_REFERENCE and c['status'] <= MAX_STATUS), c
    counts = shoot_until(team, display, str(tmp_path / 'team.png'), team_drawn, 90, 'the team')
    rospy.loginfo('test_rviz: team pixel counts %s', counts)

    # -- a failure: the controller on role 3 is killed -------------------------------------
    victim = wait_until(lambda: (roles.get().slots[3] or None), 30, what='a robot on role 3')
    subprocess.run(['rosnode', 'kill', '/%s/controller' % victim], env=ros.env, check=True,
                   timeout=30, stdout=subprocess.DEVNULL)

    def gone():
        t = roles.get()
        return victim not in t.slots and victim not in t.standby
    wait_until(gone, 30, interval=0.1, what='%s failed in /team/roles' % victim)

    def failure_drawn(img):
        if view_of(img) is None:
            return False, 'no rviz 3D view'
        box, to_px = view_of(img)
        pose = truth[victim].get().pose.pose.position   # the body stays where it stopped
        r, c = to_px(pose.x, pose.y)
        half = 0.3 * SCALE
        counts = {'cross': count(img, CROSS, (r - half, r + half, c - half, c + half)),
                  'role3': count(img, ROLE3, box), 'leader': count(img, LEADER, box),
                  'status': panel_status(img, box)}
        return (counts['cross'] >= MIN_CROSS and counts['role3'] <= MAX_GONE
                and counts['leader'] >= MIN_LEADER and counts['status'] <= MAX_STATUS), counts
    counts = shoot_until(team, display, str(tmp_path / 'failed.png'), failure_drawn, 30,
                         'the failed %s' % victim)
    rospy.loginfo('test_rviz: after %s failed: %s', victim, counts)

    # -- rviz's output ----------------------------------------------------------------------
    team.stop()             # then read all of it, shutdown included
    with open(team.log_path, 'rb') as f:
        out = f.read().decode('utf-8', 'replace')
    lines = rviz_lines(out)
    assert any('rviz version' in line for line in lines), \
        'no rviz output in the launch log:\n' + out[-3000:]
    errors = [line for line in lines if 'ERROR' in line]
    assert not errors, 'rviz reported errors:\n' + '\n'.join(errors)


class _FakeTeam:
    def __init__(self, output):
        self.text, self.stopped = output, False

    def alive(self):
        return True

    def output(self):
        return self.text

    def stop(self):
        self.stopped = True


class _FakeRos:
    env = {}

    def __init__(self, teams):
        self.teams, self.launched = list(teams), []

    def launch(self, name, **args):
        self.launched.append(name)
        return self.teams[len(self.launched) - 1]


class _Always:
    """A ``Latest`` that always has its message (start_team clears ``msg`` before a start)."""

    def __init__(self, msg):
        self.msg, self.value = msg, msg

    def get(self):
        return self.value


def test_a_start_up_crash_is_retried_with_a_warning_pytest_counts():
    """start_team's retry, without rviz: the first team's rviz dies before its OpenGL context,
    the second comes up; the retry is an RvizStartRetry warning (pytest's summary counts it)."""
    crashed = _FakeTeam('[rviz-3] process has died [pid 1, exit code -6, cmd rviz]')
    ros = _FakeRos([crashed, _FakeTeam('')])
    roles, clock = _Always(RoleTable(slots=ROBOTS)), _Always(Clock(clock=rospy.Time(12.0)))
    with pytest.warns(RvizStartRetry, match='rviz crashed while starting'):
        team = start_team(ros, 99, roles, clock)
    assert team is ros.teams[1] and crashed.stopped and ros.launched == ['team.launch'] * 2
