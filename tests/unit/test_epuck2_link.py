"""epuck2_driver.link.Link over real loopback TCP, against the emulator, without ROS: the link
comes up on the robot's first reply, readings flow, a vanished robot is reported and retried
for ever, a returning one is linked again, and close() sends the last packet first."""
import threading
import time

import pytest

from epuck2_driver import protocol as p
from epuck2_driver.driver_core import DriverCore
from epuck2_driver.emulator import EmulatorServer
from epuck2_driver.link import Link
from epuck2_driver.wheels import WheelGeometry


def wait_until(predicate, timeout=5.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.005)
    return False


class Harness:
    def __init__(self, port):
        self.port = port
        self.core = DriverCore(WheelGeometry(0.0205, 0.053), where='127.0.0.1:%d' % port)
        self.readings, self.changes, self.logs = [], [], []
        self.link = Link(self.core, lambda: ('127.0.0.1', self.port), time.monotonic,
                         self.readings.extend, lambda: self.changes.append(self.core.link),
                         lambda level, text: self.logs.append((level, text)), reconnect_max=0.1)
        self.thread = threading.Thread(target=self.link.run, daemon=True)
        self.thread.start()

    def stop(self):
        self.link.close()
        self.thread.join(3.0)


@pytest.fixture
def server():
    s = EmulatorServer(0, '127.0.0.1')
    s.start_paced()
    yield s
    s.close()


def test_the_link_comes_up_on_the_first_reply_and_readings_flow(server):
    h = Harness(server.port)
    try:
        assert wait_until(lambda: h.core.link)
        assert h.changes[-1] is True and ('info', 'link up to 127.0.0.1:%d' % server.port) in h.logs
        assert wait_until(lambda: len(h.readings) >= 5)
        assert all(isinstance(r.sensors, p.Sensors) for r in h.readings[:5])
    finally:
        h.stop()


def test_a_vanished_robot_is_reported_retried_and_linked_again(server):
    port = server.port
    h = Harness(port)
    try:
        assert wait_until(lambda: h.core.link)
        server.close()
        assert wait_until(lambda: not h.core.link)
        assert h.changes[-1] is False
        level, message, _ = h.core.status(0.0)
        assert level == 2 and '127.0.0.1:%d' % port in message
        # an attempt has failed while nothing listened: the link must go on trying after it
        assert wait_until(lambda: 'refused' in h.core.link_error.lower())
        again = EmulatorServer(port, '127.0.0.1')
        again.start_paced()
        try:
            assert wait_until(lambda: h.core.link)          # retried, never gave up
            assert h.core.counts['connects'] >= 2
        finally:
            again.close()
    finally:
        h.stop()


def test_an_unreachable_robot_is_reported_once_per_reason():
    h = Harness(1)                  # nothing listens on port 1: connection refused
    try:
        assert wait_until(lambda: len(h.changes) >= 1)
        time.sleep(0.5)             # several attempts (backoff 0.05 .. 0.1 s)
        assert h.changes == [False]
        assert 'refused' in h.core.status(0.0)[1].lower()
    finally:
        h.stop()


def test_close_sends_the_last_packet_before_the_link_closes(server):
    h = Harness(server.port)
    try:
        assert wait_until(lambda: h.core.link)
        with h.link.lock:
            packet = h.core.stop_packet()
        assert h.link.close(packet)
        assert wait_until(lambda: server.firmware.command is not None and
                          server.firmware.command.request == 0 and
                          server.firmware.command.sound == p.SOUND_STOP)
    finally:
        h.stop()
