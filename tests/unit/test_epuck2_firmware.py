"""epuck2_driver.firmware and epuck2_driver.emulator against the e-puck2 reference
(epuck2_wifi_protocol.md 1.2-1.5, 2, 3.5): silent until one complete command with id 0x80, then
a reply every loop cycle (image before sensors, 0x03 when nothing is requested), the newest
command wins, speeds clamped at +-1100 steps/s and kept for ever, int16 counters, a TCP server
with backlog 1 serving one client at a time.

Commands are hand-built with struct at the section 1.3 offsets; replies are checked at the
section 1.4 / 1.5 offsets."""
import socket
import struct
import threading
import time

import pytest

from epuck2_driver.emulator import EmulatorServer
from epuck2_driver.firmware import Firmware

SENSOR_PACKET = 1 + 104
IMAGE_PACKET = 1 + 38400


def cmd(request=2, settings=0, left=0, right=0, leds=0, rgb=(0,) * 12, sound=0):
    """The 21-byte command of section 1.3, packed by hand."""
    return struct.pack('<BBBhhB12BB', 0x80, request, settings, left, right, leds, *rgb, sound)


def counters_in(packet):
    """Left/right step counters at payload offsets 79-82 (after the 0x02 header)."""
    assert packet[0] == 0x02 and len(packet) == SENSOR_PACKET
    return struct.unpack_from('<hh', packet, 1 + 79)


# ---------------------------------------------------------------------------------------------
# Firmware (no sockets)

def test_silent_until_a_full_valid_command():
    f = Firmware()
    assert f.replies() == b''
    f.advance(1.0)
    assert f.replies() == b''
    assert f.receive(cmd()[:10]) == []              # a partial command: still silent
    assert f.replies() == b''
    applied = f.receive(cmd()[10:])                 # ... then the rest
    assert len(applied) == 1
    assert f.streaming
    assert len(f.replies()) == SENSOR_PACKET


def test_partial_command_then_rest_applies_its_speeds():
    f = Firmware()
    raw = cmd(left=300, right=-250)
    f.receive(raw[:10])
    assert (f.left, f.right) == (0, 0)
    f.receive(raw[10:])
    assert (f.left, f.right) == (300, -250)


def test_a_packet_with_another_id_is_not_a_command():
    f = Firmware()
    f.receive(b'\x81' + cmd(left=500)[1:])
    assert f.replies() == b'' and (f.left, f.right) == (0, 0)


def test_garbage_before_a_command_is_dropped_and_counted():
    f = Firmware()
    f.receive(b'\x00\x11\x22\xff\x7f')
    f.receive(cmd(left=100, right=100))
    assert f.dropped == 5
    assert (f.left, f.right) == (100, 100)
    assert f.replies()[0] == 0x02


def test_several_commands_in_one_receive_the_newest_is_in_force():
    f = Firmware()
    applied = f.receive(cmd(left=100, right=1) + cmd(left=200, right=2) +
                        cmd(request=0, left=300, right=3))
    assert (f.left, f.right) == (300, 3)
    assert len(applied) == 1 and applied[0].left == 300
    assert f.replies() == b'\x03'                   # the newest command's request byte (0)


@pytest.mark.parametrize('left,right,expected', [(5000, -5000, (1100, -1100)),
                                                 (32767, -32768, (1100, -1100)),
                                                 (1100, -1100, (1100, -1100)),
                                                 (1101, -1101, (1100, -1100)),
                                                 (-7, 1099, (-7, 1099))])
def test_speeds_clamped_at_1100(left, right, expected):
    """MOTOR_SPEED_LIMIT, F407 motors.h: +-1100 steps/s."""
    f = Firmware()
    f.receive(cmd(left=left, right=right))
    assert (f.left, f.right) == expected
    f.advance(1.0)
    assert f.steps == pytest.approx([float(expected[0]), float(expected[1])])


def test_the_speed_is_kept_for_ever():
    """Section 3.5: no timeout in the ESP32 or the F407; the last speed persists."""
    f = Firmware()
    f.receive(cmd(left=500, right=-300))
    last = list(f.steps)
    for _ in range(600):                            # ten minutes, no new command
        f.advance(1.0)
        assert f.steps[0] > last[0] and f.steps[1] < last[1]
        last = list(f.steps)
        assert (f.left, f.right) == (500, -300)
    assert f.steps == pytest.approx([500.0 * 600, -300.0 * 600])
    assert counters_in(f.replies()) == ((500 * 600 + 32768) % 65536 - 32768,
                                        (-300 * 600 + 32768) % 65536 - 32768)


def test_set_steps_setting_sets_the_counters_not_the_speeds():
    """Settings bit 2: bytes 3-6 set the step counters instead of the speeds."""
    f = Firmware()
    f.receive(cmd(left=200, right=200))
    f.receive(cmd(settings=0x04, left=1234, right=-4321))
    assert (f.left, f.right) == (200, 200)
    assert f.counters() == (1234, -4321)
    assert counters_in(f.replies()) == (1234, -4321)


def test_set_steps_holds_the_counters_while_it_is_the_newest_command():
    """Section 1.3: the ESP32 passes the newest command to the F407 on every UART cycle, and the
    F407 sets the counters each time bit 2 is set, so they stay put until a speed command."""
    f = Firmware()
    f.receive(cmd(left=200, right=200))
    f.receive(cmd(settings=0x04, left=1234, right=-4321))
    f.advance(0.5)
    assert counters_in(f.replies()) == (1234, -4321)
    assert (f.left, f.right) == (200, 200)
    f.receive(cmd(left=200, right=200))             # a speed command: counting resumes
    f.advance(0.5)
    assert counters_in(f.replies()) == (1334, -4221)


def test_request_2_is_one_sensor_packet():
    f = Firmware()
    f.receive(cmd(request=2))
    out = f.replies()
    assert len(out) == SENSOR_PACKET and out[0] == 0x02
    selector, = struct.unpack_from('<B', out, 1 + 89)
    battery, = struct.unpack_from('<H', out, 1 + 83)
    button, = struct.unpack_from('<B', out, 1 + 102)
    assert selector == 15                           # the Wi-Fi mode's selector position
    assert 3.4 <= battery / 819.2 <= 4.2
    assert button in (0, 1)
    assert f.replies()[0] == 0x02                   # and again on the next cycle


def test_request_3_is_the_image_then_the_sensors():
    f = Firmware()
    f.receive(cmd(request=3))
    out = f.replies()
    assert len(out) == IMAGE_PACKET + SENSOR_PACKET
    assert out[0] == 0x01
    assert out[IMAGE_PACKET] == 0x02


def test_request_1_is_the_image_only():
    f = Firmware()
    f.receive(cmd(request=1))
    out = f.replies()
    assert len(out) == IMAGE_PACKET and out[0] == 0x01


def test_request_0_is_the_empty_packet():
    f = Firmware()
    f.receive(cmd(request=0))
    assert f.replies() == b'\x03'


def test_counters_wrap_as_int16_in_the_packet():
    f = Firmware()
    f.receive(cmd(settings=0x04, left=32767, right=-32768))
    assert counters_in(f.replies()) == (32767, -32768)
    f.receive(cmd(left=1000, right=-1000))
    f.advance(0.01)                                 # +10 / -10 steps
    assert counters_in(f.replies()) == (-32759, 32758)


def test_reset_link_makes_it_silent_with_the_motors_still_turning():
    f = Firmware()
    f.receive(cmd(left=300, right=400))
    assert f.replies()
    f.receive(cmd(left=1)[:7])                      # half a command in the buffer
    f.reset_link()
    assert f.replies() == b''
    assert (f.left, f.right) == (300, 400)
    f.advance(1.0)
    assert f.steps == pytest.approx([300.0, 400.0])
    f.receive(cmd(left=1)[7:])                      # the rest of the old half: no command
    assert f.replies() == b'' and (f.left, f.right) == (300, 400)
    f.receive(cmd(request=0, left=300, right=400))
    assert f.replies() == b'\x03'


# ---------------------------------------------------------------------------------------------
# EmulatorServer over loopback TCP

def wait_until(cond, timeout=2.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if cond():
            return True
        time.sleep(0.002)
    return cond()


def recv_exact(sock, n, timeout=2.0):
    sock.settimeout(timeout)
    buf = bytearray()
    while len(buf) < n:
        chunk = sock.recv(n - len(buf))
        if not chunk:
            raise ConnectionError('closed after %d of %d bytes' % (len(buf), n))
        buf.extend(chunk)
    return bytes(buf)


def nothing_arrives(sock, wait=0.05):
    sock.settimeout(wait)
    try:
        data = sock.recv(65536)
    except socket.timeout:
        return True
    return False if data else True


@pytest.fixture
def servers():
    made = []

    def make(**kw):
        s = EmulatorServer(port=0, host='127.0.0.1', **kw)
        made.append(s)
        return s
    yield make
    for s in made:
        s.close()


@pytest.fixture
def clients():
    made = []

    def make(server):
        c = socket.create_connection(('127.0.0.1', server.port), timeout=2.0)
        made.append(c)
        return c
    yield make
    for c in made:
        c.close()


def connect(server, clients):
    """A client, once the server has accepted it."""
    c = clients(server)
    n = server.clients
    assert wait_until(lambda: server.connected and server.clients >= max(n, 1))
    return c


def start_streaming(server, client, raw):
    """Send the first command; the emulator answers it at once (the firmware does within one
    loop cycle; at once, so that a client linking while the host's time is held hears it).
    Returns that first reply."""
    client.sendall(raw)
    assert wait_until(lambda: server.firmware.streaming)
    request = raw[1]
    n = (1 + 38400 if request & 1 else 0) + (SENSOR_PACKET if request & 2 else 0) \
        + (1 if not request & 3 else 0)
    return recv_exact(client, n)


def test_server_silent_until_the_first_valid_command(servers, clients):
    server = servers()
    c = connect(server, clients)
    for k in range(5):
        server.advance(k * 0.02)
        assert nothing_arrives(c, 0.03)
    c.sendall(cmd()[:10])                           # a partial command
    time.sleep(0.03)
    server.advance(0.2)
    assert nothing_arrives(c, 0.03)
    c.sendall(cmd()[10:])
    assert wait_until(lambda: server.firmware.streaming)
    packet = recv_exact(c, SENSOR_PACKET)           # the answer to the first command, at once
    assert packet[0] == 0x02
    server.advance(0.3)
    assert recv_exact(c, SENSOR_PACKET)[0] == 0x02  # then the stream


def test_server_one_reply_per_advance_whose_period_passed(servers, clients):
    server = servers(period=0.02)
    c = connect(server, clients)
    start_streaming(server, c, cmd(left=500, right=500))
    server.advance(1.0)
    assert recv_exact(c, SENSOR_PACKET)[0] == 0x02
    server.advance(1.01)                            # period not yet passed
    assert nothing_arrives(c)
    server.advance(1.02)
    assert recv_exact(c, SENSOR_PACKET)[0] == 0x02
    server.advance(1.5)                             # far behind: still one cycle only
    assert recv_exact(c, SENSOR_PACKET)[0] == 0x02
    assert nothing_arrives(c)
    assert server.sent == 4                         # with the answer to the first command
    # the motors turned with the host's clock: 0.5 s x 500 steps/s since the first advance
    assert server.firmware.steps[0] == pytest.approx(250.0)


def test_server_counters_follow_the_host_clock(servers, clients):
    server = servers()
    c = connect(server, clients)
    start_streaming(server, c, cmd(left=1000, right=-1000))
    server.advance(0.0)
    first = counters_in(recv_exact(c, SENSOR_PACKET))
    server.advance(0.1)
    second = counters_in(recv_exact(c, SENSOR_PACKET))
    assert (second[0] - first[0], second[1] - first[1]) == (100, -100)


def test_on_command_gets_the_clamped_speeds(servers, clients):
    got, event = [], threading.Event()

    def on_command(left, right):
        got.append((left, right))
        event.set()
    server = servers(on_command=on_command)
    c = connect(server, clients)
    c.sendall(cmd(left=5000, right=-2000))
    assert event.wait(2.0)
    assert got == [(1100, -1100)]
    event.clear()
    c.sendall(cmd(left=-100, right=200))
    assert event.wait(2.0)
    assert got[-1] == (-100, 200)


def test_second_client_waits_until_the_first_disconnects(servers, clients):
    """Backlog 1, one client at a time (reference 1.2)."""
    links = []
    server = servers(on_link=links.append)
    c1 = connect(server, clients)
    start_streaming(server, c1, cmd(left=100, right=100))
    c2 = clients(server)                            # queued by the kernel, not served
    c2.sendall(cmd(request=0, left=-200, right=-200))
    server.advance(0.0)
    assert recv_exact(c1, SENSOR_PACKET)[0] == 0x02
    assert nothing_arrives(c2)
    time.sleep(0.05)
    assert (server.firmware.left, server.firmware.right) == (100, 100)
    assert server.clients == 1
    c1.close()
    assert wait_until(lambda: server.clients == 2 and server.firmware.streaming)
    assert (server.firmware.left, server.firmware.right) == (-200, -200)
    server.advance(1.0)
    assert recv_exact(c2, 1) == b'\x03'
    assert wait_until(lambda: links == [True, False, True])


def test_firmware_keeps_its_speeds_after_the_client_disconnects(servers, clients):
    server = servers()
    c = connect(server, clients)
    start_streaming(server, c, cmd(left=300, right=-200))
    server.advance(0.0)
    recv_exact(c, SENSOR_PACKET)
    c.close()
    assert wait_until(lambda: not server.connected)
    assert (server.firmware.left, server.firmware.right) == (300, -200)
    before = list(server.firmware.steps)
    server.advance(2.0)                             # no client: nothing sent, motors turn
    assert server.firmware.steps[0] - before[0] == pytest.approx(600.0)
    assert server.firmware.steps[1] - before[1] == pytest.approx(-400.0)
    # the next client finds it silent until it sends a command
    c2 = connect(server, clients)
    server.advance(3.0)
    assert nothing_arrives(c2)
    assert (server.firmware.left, server.firmware.right) == (300, -200)


def test_start_paced_streams_at_about_50_hz(servers, clients):
    server = servers()
    c = connect(server, clients)
    start_streaming(server, c, cmd())
    thread = server.start_paced()
    try:
        recv_exact(c, SENSOR_PACKET)                # the stream is running
        t0 = time.monotonic()
        n = 0
        while time.monotonic() - t0 < 0.5:
            recv_exact(c, SENSOR_PACKET)
            n += 1
        assert 15 <= n <= 30, n
    finally:
        server.close()
    thread.join(2.0)
    assert not thread.is_alive()


def test_close_stops_the_threads(servers, clients):
    server = servers()
    c = connect(server, clients)
    paced = server.start_paced()
    server.close()
    paced.join(2.0)
    assert not paced.is_alive()
    assert not server._thread.is_alive()
    c.settimeout(2.0)
    assert c.recv(100) == b''                       # the server dropped the client
    with pytest.raises(OSError):
        socket.create_connection(('127.0.0.1', server.port), timeout=0.5).close()
