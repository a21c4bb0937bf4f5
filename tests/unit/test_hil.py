"""formation_sim.hil: one e-puck2 firmware emulator per robot, real TCP servers on loopback, whose
received wheel speeds become (v, w) for the simulator and whose link faults run on simulated
time."""
import math
import socket
import threading
import time

import pytest

from epuck2_driver.protocol import SENSOR_LEN, SENSORS, Command, encode_command
from formation_control.profiles import get_profile
from formation_sim.hil import Emulators

PROFILE = get_profile('epuck2')
PER_STEP = 2 * math.pi * 0.0205 / 1000         # [m] rim travel per step
AXLE = 0.053
ROBOTS = ['robot0', 'robot1', 'robot2']
WAIT = 5.0                                      # [s wall] at most, for the server's thread


class Recorder:
    """on_command(robot, v, w) calls, thread-safe, with a wait for the next one."""

    def __init__(self):
        self.calls, self.cond = [], threading.Condition()

    def __call__(self, robot, v, w):
        with self.cond:
            self.calls.append((robot, v, w))
            self.cond.notify_all()

    def wait(self, n):
        with self.cond:
            assert self.cond.wait_for(lambda: len(self.calls) >= n, WAIT), self.calls
        return self.calls[n - 1]


@pytest.fixture
def hil():
    rec = Recorder()
    emus = Emulators(ROBOTS, PROFILE, rec)
    emus.recorder = rec
    try:
        yield emus
    finally:
        emus.close()


def until(condition, timeout=WAIT):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.01)
    return condition()


def connect(emus, robot):
    s = socket.create_connection(('127.0.0.1', emus.ports[robot]), timeout=WAIT)
    s.settimeout(WAIT)
    return s


def closed_by_peer(s):
    """Whether the server closes ``s`` (reading away what it sent before)."""
    try:
        while True:
            if s.recv(65536) == b'':
                return True
    except ConnectionError:
        return True
    except socket.timeout:
        return False


def command(s, left, right):
    s.sendall(encode_command(Command(left=left, right=right)))


def first_reply(s):
    """The firmware's answer to the first command: one sensor packet."""
    data = b''
    while len(data) < 1 + SENSOR_LEN:
        chunk = s.recv(65536)
        assert chunk, 'closed before the first reply'
        data += chunk
    return data


# -- the conversion -------------------------------------------------------------------------
def test_twist_of_wheel_speeds_is_eq_3_2():
    emus = Emulators([], PROFILE, lambda *a: None)
    try:
        v, w = emus.twist(1000, 1000)          # one wheel turn per second
        assert v == pytest.approx(2 * math.pi * 0.0205, abs=1e-12) and w == pytest.approx(0.0)
        v, w = emus.twist(-500, 500)           # a turn on the spot, counter-clockwise
        assert v == pytest.approx(0.0, abs=1e-12)
        assert w == pytest.approx(2 * 0.5 * 2 * math.pi * 0.0205 / AXLE, abs=1e-12)
        assert w == pytest.approx(2.4302, abs=1e-4)
        v, w = emus.twist(300, 100)            # v = (vR + vL) / 2, w = (vR - vL) / L
        assert v == pytest.approx(0.5 * (100 + 300) * PER_STEP, abs=1e-12)
        assert w == pytest.approx((100 - 300) * PER_STEP / AXLE, abs=1e-12)
    finally:
        emus.close()


def test_each_robot_has_its_own_port_and_the_firmware_clamp(hil):
    ports = hil.ports
    assert sorted(ports) == sorted(ROBOTS)
    assert len(set(ports.values())) == len(ROBOTS) and all(p > 0 for p in ports.values())
    assert [hil.servers[r].firmware.speed_clamp for r in ROBOTS] == [1100] * 3
    assert not any(hil.connected(r) for r in ROBOTS)
    assert not hil.connected('robot9')


# -- a real client --------------------------------------------------------------------------
def test_a_command_over_tcp_reaches_on_command_as_v_w(hil):
    s = connect(hil, 'robot1')
    try:
        command(s, 500, 500)
        robot, v, w = hil.recorder.wait(1)
        assert robot == 'robot1'
        assert v == pytest.approx(500 * PER_STEP, abs=1e-12) and w == pytest.approx(0.0)
        reply = first_reply(s)
        assert reply[0] == SENSORS and len(reply) == 1 + SENSOR_LEN
        assert hil.connected('robot1') and not hil.connected('robot0')
        command(s, -200, 400)
        robot, v, w = hil.recorder.wait(2)
        assert robot == 'robot1'
        assert v == pytest.approx(100 * PER_STEP, abs=1e-12)
        assert w == pytest.approx(600 * PER_STEP / AXLE, abs=1e-12)
        command(s, 5000, 5000)                 # beyond the firmware's clamp
        _, v, w = hil.recorder.wait(3)
        assert v == pytest.approx(1100 * PER_STEP, abs=1e-12) and w == pytest.approx(0.0)
    finally:
        s.close()
    assert until(lambda: not hil.connected('robot1'))


def test_each_robot_reports_under_its_own_name(hil):
    socks = [connect(hil, r) for r in ('robot2', 'robot0')]
    try:
        command(socks[0], 100, 100)
        assert hil.recorder.wait(1)[0] == 'robot2'
        command(socks[1], 100, 100)
        assert hil.recorder.wait(2)[0] == 'robot0'
    finally:
        for s in socks:
            s.close()


def test_the_reply_stream_runs_on_simulated_time(hil):
    s = connect(hil, 'robot0')
    try:
        command(s, 100, 100)
        first_reply(s)
        server = hil.servers['robot0']
        assert until(lambda: hil.connected('robot0') and server.sent == 1)  # the first reply
        hil.advance(1.0)
        hil.advance(1.0)                       # time held: no second cycle
        assert server.sent == 2
        hil.advance(1.01)                      # half a firmware period: none due
        assert server.sent == 2
        hil.advance(1.02)
        assert server.sent == 3
        data = b''
        while len(data) < 2 * (1 + SENSOR_LEN):    # the two cycles after the first reply
            data += s.recv(65536)
        assert len(data) == 2 * (1 + SENSOR_LEN) and data[0] == data[1 + SENSOR_LEN] == SENSORS
    finally:
        s.close()


# -- link faults ----------------------------------------------------------------------------
def test_cut_link_drops_the_client_and_refuses_new_ones_until_it_ends(hil):
    s = connect(hil, 'robot2')
    try:
        command(s, 300, 300)
        hil.recorder.wait(1)
        assert until(lambda: hil.connected('robot2'))
        assert hil.cut_link('robot2', 60.0, 3.0) == 63.0
        assert closed_by_peer(s)
        assert until(lambda: not hil.connected('robot2'))
    finally:
        s.close()
    s = connect(hil, 'robot2')                 # the kernel accepts; the emulator closes it
    try:
        assert closed_by_peer(s)
    finally:
        s.close()
    hil.advance(62.99)
    assert hil.cut_until == {'robot2': 63.0}
    s = connect(hil, 'robot2')
    try:
        assert closed_by_peer(s)               # still cut
    finally:
        s.close()
    hil.advance(63.0)                          # the fault ends
    assert hil.cut_until == {}
    s = connect(hil, 'robot2')
    try:
        command(s, 200, 200)
        _, v, _ = hil.recorder.wait(2)
        assert v == pytest.approx(200 * PER_STEP, abs=1e-12)
        assert first_reply(s)[0] == SENSORS
        assert until(lambda: hil.connected('robot2'))
    finally:
        s.close()


def test_a_cut_link_leaves_the_other_robots_served(hil):
    hil.cut_link('robot2', 10.0, 5.0)
    s = connect(hil, 'robot1')
    try:
        command(s, 100, 100)
        assert hil.recorder.wait(1)[0] == 'robot1'
        assert until(lambda: hil.connected('robot1'))
    finally:
        s.close()


def test_a_cut_without_a_duration_lasts_until_restore_link(hil):
    assert hil.cut_link('robot0', 5.0, 0) == float('inf')
    hil.advance(1e9)
    s = connect(hil, 'robot0')
    try:
        assert closed_by_peer(s)
    finally:
        s.close()
    hil.restore_link('robot0')
    assert hil.cut_until == {}
    s = connect(hil, 'robot0')
    try:
        command(s, 100, -100)
        robot, v, w = hil.recorder.wait(1)
        assert robot == 'robot0' and v == pytest.approx(0.0, abs=1e-12)
        assert w == pytest.approx(-200 * PER_STEP / AXLE, abs=1e-12)
    finally:
        s.close()


def test_close_closes_the_servers_and_their_clients():
    emus = Emulators(ROBOTS[:2], PROFILE, lambda *a: None)
    try:
        ports = emus.ports
        s = connect(emus, 'robot0')
        command(s, 100, 100)
        first_reply(s)
    finally:
        emus.close()
    try:
        assert closed_by_peer(s)
    finally:
        s.close()
    for port in ports.values():
        with pytest.raises(OSError):
            socket.create_connection(('127.0.0.1', port), timeout=WAIT).close()
