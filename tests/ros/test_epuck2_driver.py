"""The e-puck2 driver node alone through ROS (wall-clock time), against the firmware emulator
(epuck2_driver.emulator.EmulatorServer, real TCP over loopback) or a hand-written TCP peer, both
in this process: what reaches the robot for each command, the watchdog, refused commands, the
stop packet on every kind of shutdown, reconnection, a corrupted stream, odometry and LEDs, and
the parameters it cannot start without.

What the emulator received is recorded in the order it happened (commands and link changes, from
the emulator's serving thread), so "the stop packet before the link closed" is a fact of the
record, not of timing. No assertion is on a wall-clock duration: the waits are generous bounds.
"""
import math
import os
import signal
import socket
import subprocess
import threading
import time

import pytest
import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from std_msgs.msg import UInt8MultiArray
from tf2_msgs.msg import TFMessage

from epuck2_driver import protocol
from epuck2_driver.emulator import EmulatorServer
from epuck2_driver.firmware import Firmware
from harness import Recorder, free_port, wait_until

NS = '/robot0'
NODE = NS + '/epuck2_driver'
RADIUS, AXLE = 0.0205, 0.053
M_PER_STEP = 2 * math.pi * RADIUS / 1000          # 1.288e-4 m
CLAMP = 1100
START = 60          # [s] generous: a node's start on a loaded machine
WAIT = 20           # [s] generous: anything the running driver does "at once"


# -- the robot's side -------------------------------------------------------------------------
class Emulator:
    """An EmulatorServer paced in wall time, with the record of what it received: ``events``
    holds ('cmd', Command, (left, right)) and ('link', up) in the order they happened."""

    def __init__(self, port=0):
        self.firmware = Firmware()
        self.events = []
        self._lock = threading.Lock()
        self.server = EmulatorServer(port, '127.0.0.1', firmware=self.firmware,
                                     on_command=self._on_command, on_link=self._on_link)
        self.port = self.server.port
        self.server.start_paced()

    def _on_command(self, left, right):
        # called from the serving thread right after firmware.receive applied the command:
        # firmware.command is that command (only this thread replaces it)
        with self._lock:
            self.events.append(('cmd', self.firmware.command, (left, right)))

    def _on_link(self, up):
        with self._lock:
            self.events.append(('link', up))

    def record(self):
        with self._lock:
            return list(self.events)

    def commands(self):
        """[(Command, (left, right) in force)] in the order received."""
        return [(e[1], e[2]) for e in self.record() if e[0] == 'cmd']

    def speeds(self):
        return self.firmware.left, self.firmware.right

    def links_down(self):
        return sum(1 for e in self.record() if e == ('link', False))

    def close(self):
        self.server.close()


@pytest.fixture
def emulators():
    made = []

    def make(port=0):
        e = Emulator(port)
        made.append(e)
        return e
    yield make
    for e in made:
        e.close()


@pytest.fixture
def emulator(emulators):
    return emulators()


# -- the driver -------------------------------------------------------------------------------
def forget_driver_params():
    # `_name:=value` arguments stay on the master after the node is gone: a later driver
    # started without ~epuck2_address would find the previous one's
    if rospy.has_param(NODE):
        rospy.delete_param(NODE)


@pytest.fixture
def driver(ros, emulators):
    """start(port, **params): the driver node for robot0 on 127.0.0.1:port. (It depends on
    ``emulators`` so that the drivers stop before the emulators close: a driver stopping on a
    live link sends its stop packet, instead of reconnecting in vain until it is stopped.)"""
    forget_driver_params()
    started = []

    def start(port, address='127.0.0.1', wheel_radius=RADIUS, **params):
        args = ['rosrun', 'epuck2_driver', 'epuck2_driver', '__ns:=' + NS]
        if address is not None:
            args.append('_epuck2_address:=' + address)
        if port is not None:
            args.append('_port:=%d' % port)
        if wheel_radius is not None:
            args.append('_wheel_radius:=%s' % wheel_radius)
        args.append('_axle:=%s' % AXLE)
        args += ['_%s:=%s' % kv for kv in params.items()]
        proc = ros.start(args, 'driver')
        started.append(proc)
        return proc
    yield start
    for proc in started:
        proc.stop()
    forget_driver_params()
    for proc in started:
        with open(proc.log_path, 'rb') as f:       # (proc.output() needs the log still open)
            out = f.read().decode('utf-8', 'replace')
        assert 'Traceback' not in out, out


class Robot0:
    """Publishers of the driver's inputs, with a 20 Hz cmd_vel thread (like a controller)."""

    def __init__(self):
        self.cmd = rospy.Publisher(NS + '/mobile_base/cmd_vel', Twist, queue_size=10)
        self.led = rospy.Publisher(NS + '/mobile_base/cmd_led', UInt8MultiArray, queue_size=10)
        self.rgb = rospy.Publisher(NS + '/mobile_base/rgb_leds', UInt8MultiArray, queue_size=10)
        self._stop = threading.Event()
        self._thread = None

    def connected(self, *pubs):
        pubs = pubs or (self.cmd,)
        wait_until(lambda: all(p.get_num_connections() > 0 for p in pubs), START,
                   what='the driver subscribed to %s' % [p.name for p in pubs])

    def send(self, v, w):
        self.cmd.publish(twist(v, w))

    def start_stream(self, v, w, rate=20.0):
        """Publish (v, w) at ``rate`` until stop_stream."""
        self.stop_stream()
        self._stop.clear()
        msg = twist(v, w)

        def run():
            while not self._stop.is_set():
                self.cmd.publish(msg)
                self._stop.wait(1.0 / rate)
        self._thread = threading.Thread(target=run, daemon=True)
        self._thread.start()

    def stop_stream(self):
        if self._thread is not None:
            self._stop.set()
            self._thread.join(5)
            self._thread = None

    def close(self):
        self.stop_stream()
        for p in (self.cmd, self.led, self.rgb):
            p.unregister()


@pytest.fixture
def robot0(ros):
    r = Robot0()
    yield r
    r.close()


@pytest.fixture
def status():
    rec = Recorder(NS + '/driver/status', DiagnosticStatus)
    yield rec
    rec.close()


@pytest.fixture
def odom():
    rec = Recorder(NS + '/odom', Odometry)
    yield rec
    rec.close()


def twist(v, w):
    m = Twist()
    m.linear.x, m.angular.z = v, w
    return m


def values(status_msg):
    return {kv.key: kv.value for kv in status_msg.values}


def warn_lines(proc, *texts):
    """The driver's WARN lines holding every one of ``texts``."""
    return [ln for ln in proc.output().splitlines()
            if '[WARN]' in ln and all(t in ln for t in texts)]


def latest(rec):
    msgs = rec.snapshot()
    return msgs[-1] if msgs else None


def level_is(rec, level, text=None):
    def check():
        s = latest(rec)
        return s is not None and s.level == level and (text is None or text in s.message)
    return check


def died(proc):
    """How a driver that should be running ended (an exit code -15: a SIGTERM from outside)."""
    return 'the driver exited with %s:\n%s' % (proc.popen.poll(), proc.output())


def start_linked(driver, emu, robot=None, **params):
    """The driver linked to ``emu`` (its first command arrived: the stream runs)."""
    proc = driver(emu.port, **params)
    wait_until(lambda: emu.commands() or not proc.alive(), START, what='the first command')
    assert proc.alive(), died(proc)
    if robot is not None:
        robot.connected()
    return proc


def wait_speeds(emu, predicate, what, timeout=WAIT):
    wait_until(lambda: predicate(*emu.speeds()), timeout,
               what='%s (speeds now %s)' % (what, emu.speeds()))
    return emu.speeds()


# -- 1. Twist -> wheel steps ------------------------------------------------------------------
def test_twist_to_wheel_speeds_metric_rotation_and_saturation(driver, emulator, robot0):
    start_linked(driver, emulator, robot0, cmd_timeout=30.0)
    # Catches GCtronic's mixed units (83.333 v: 8 steps/s) or any wrong radius/steps per rev:
    # 0.1 m/s is 0.1 / (2 pi 0.0205 / 1000) = 776.4 steps/s on both wheels (dithered: 776, 777)
    robot0.start_stream(0.1, 0.0)
    wait_speeds(emulator, lambda l, r: l > 700 and r > 700, 'wheels at 0.1 m/s')
    n = len(emulator.commands())
    wait_until(lambda: len(emulator.commands()) >= n + 16, WAIT, what='16 more commands')
    robot0.stop_stream()
    speeds = [s for _, s in emulator.commands()[n:]]
    for left, right in speeds:
        assert abs(left - 776.4) <= 1.0 and abs(right - 776.4) <= 1.0, speeds
    # the dithering averages to the exact speed (within 1/16 plus a command the emulator may
    # have merged into a burst), not to a rounded 776 (0.36 off: catches plain rounding)
    mean = sum(l + r for l, r in speeds) / (2.0 * len(speeds))
    assert abs(mean - 776.36) < 0.2, (mean, speeds)

    # pure rotation, 1 rad/s: -+ (0.053 / 2) / 1.288e-4 = 205.7 steps/s (catches a swapped
    # sign convention, the axle taken as the half axle, or GCtronic's 220.8)
    robot0.send(0.0, 1.0)
    left, right = wait_speeds(emulator, lambda l, r: r > 0 > l, 'turning left in place')
    assert abs(left + 205.7) <= 1.0 and abs(right - 205.7) <= 1.0, (left, right)

    # too fast (1 m/s, 2 rad/s): both wheels scaled by one factor, the faster (right) one at
    # the clamp, the ratio (curvature) kept; the firmware's own per-wheel clamp would give
    # (1100, 1100): a straight line instead of the commanded arc
    robot0.send(1.0, 2.0)
    left, right = wait_speeds(emulator, lambda l, r: r == CLAMP, 'the right wheel at the clamp')
    ratio = (1.0 - AXLE) / (1.0 + AXLE)                  # vL / vR of the command
    assert abs(left - CLAMP * ratio) <= 1.0, (left, right, CLAMP * ratio)
    cmd, _ = emulator.commands()[-1]
    assert (cmd.left, cmd.right) == (left, right)        # sent so, not clamped by the firmware


# -- 2. the watchdog, and the firmware without one --------------------------------------------
def test_watchdog_stops_the_wheels_when_commands_stop(driver, emulator, robot0):
    proc = start_linked(driver, emulator, robot0)      # ~cmd_timeout 0.5 s (the default)
    robot0.start_stream(0.1, 0.0)
    wait_speeds(emulator, lambda l, r: l > 700 and r > 700, 'wheels at 0.1 m/s')
    time.sleep(1.0)
    # commands at 20 Hz keep the wheels turning (catches a watchdog that fires while fed)
    assert all(s[0] > 700 for _, s in emulator.commands()[-5:]), emulator.commands()[-5:]
    assert min(emulator.speeds()) > 700
    robot0.stop_stream()
    # catches a missing watchdog: the firmware would keep 776 steps/s for ever
    wait_speeds(emulator, lambda l, r: l == 0 and r == 0, 'the watchdog stopping the wheels')
    cmd, _ = emulator.commands()[-1]
    assert cmd.request == protocol.REQUEST_SENSORS      # a zero-speed command, the stream on
    assert emulator.links_down() == 0
    wait_until(lambda: 'wheels stopped' in proc.output(), WAIT, what='the watchdog log')


def test_firmware_keeps_the_last_speed_for_ever(emulator):
    """The contrast: without the driver's watchdog, a silent client leaves the wheels turning."""
    sock = socket.create_connection(('127.0.0.1', emulator.port), timeout=5)
    try:
        sock.sendall(protocol.encode_command(protocol.Command(left=500, right=-300)))
        wait_until(lambda: emulator.commands(), WAIT, what='the raw command')
        time.sleep(1.5)                                 # silent, the link up
        assert emulator.speeds() == (500, -300)
    finally:
        sock.close()
    wait_until(lambda: emulator.links_down() == 1, WAIT, what='the link closed')
    time.sleep(0.2)
    assert emulator.speeds() == (500, -300)              # gone, still turning


# -- 3. non-finite commands -------------------------------------------------------------------
@pytest.mark.parametrize('bad', [(float('nan'), 0.0), (0.0, float('inf')),
                                 (float('-inf'), float('nan'))])
def test_non_finite_command_stops_the_wheels_with_a_warning(driver, emulator, robot0, bad):
    # a 30 s ~cmd_timeout: the watchdog cannot be what stops the wheels here
    proc = start_linked(driver, emulator, robot0, cmd_timeout=30.0)
    robot0.send(0.1, 0.0)
    wait_speeds(emulator, lambda l, r: l > 700 and r > 700, 'wheels at 0.1 m/s')
    robot0.send(*bad)
    # catches a NaN passed on (int(nan) raises in the callback: the old speed stays) or
    # a non-finite value clamped to full speed
    wait_speeds(emulator, lambda l, r: l == 0 and r == 0, 'the wheels stopped on %r' % (bad,))
    wait_until(lambda: warn_lines(proc, 'refused'), WAIT, what="a warning with 'refused'")
    # the next finite command drives again (no dither carry poisoned by the NaN)
    robot0.send(0.1, 0.0)
    left, right = wait_speeds(emulator, lambda l, r: l > 0 and r > 0, 'driving again')
    assert abs(left - 776.4) <= 1.0 and abs(right - 776.4) <= 1.0, (left, right)
    assert proc.alive(), died(proc)


# -- 4. the stop packet -----------------------------------------------------------------------
@pytest.mark.parametrize('how', ['SIGINT', 'SIGTERM', 'rosnode kill'])
def test_stop_packet_before_the_link_closes(ros, driver, emulator, robot0, how):
    # a 30 s ~cmd_timeout: the watchdog cannot send a zero before the shutdown
    proc = start_linked(driver, emulator, robot0, cmd_timeout=30.0)
    robot0.send(0.1, 0.0)
    wait_speeds(emulator, lambda l, r: l > 700 and r > 700, 'wheels at 0.1 m/s')
    time.sleep(0.3)
    if how == 'rosnode kill':
        out = subprocess.run(['rosnode', 'kill', NODE], env=ros.env, capture_output=True,
                             timeout=60)
        assert out.returncode == 0, (out, died(proc) if not proc.alive() else proc.output())
    else:
        os.killpg(proc.popen.pid, getattr(signal, how))
    try:
        proc.popen.wait(30)
    except subprocess.TimeoutExpired:
        pytest.fail('the driver did not exit on %s:\n%s' % (how, proc.output()))
    wait_until(lambda: emulator.links_down() >= 1, WAIT, what='the link closed')
    record = emulator.record()
    closed = record.index(('link', False))
    cmds = [e[1] for e in record[:closed] if e[0] == 'cmd']
    last = cmds[-1]
    # catches a driver that exits without the stop packet (the robot drives on at 776 steps/s)
    # or sends it after closing the link (never arrives)
    assert (last.request, last.left, last.right, last.sound) == (0, 0, 0, protocol.SOUND_STOP), \
        (last, proc.output())
    assert emulator.speeds() == (0, 0)


# -- 5. reconnection --------------------------------------------------------------------------
def test_link_lost_and_back_on_the_same_port(driver, emulators, status, odom):
    first = emulators()
    port = first.port
    proc = start_linked(driver, first)
    wait_until(level_is(status, DiagnosticStatus.OK), START, what='status OK')
    odom.wait_count(5, WAIT, 'odom from the stream')
    first.close()
    # catches a driver that keeps saying OK on a dead link (or exits)
    wait_until(level_is(status, DiagnosticStatus.ERROR, '127.0.0.1:%d' % port), WAIT,
               what='status ERROR naming the address')
    s = latest(status)
    assert values(s)['link'] == 'down' and s.hardware_id == '127.0.0.1:%d' % port, s
    time.sleep(1.5)                     # several failed attempts (connection refused)
    assert proc.alive(), died(proc)
    assert latest(status).level == DiagnosticStatus.ERROR
    second = emulators(port)            # SO_REUSEADDR: the same port again
    # catches a driver that gives up after some attempts (as GCtronic's exits after 3)
    wait_until(level_is(status, DiagnosticStatus.OK), WAIT, what='status OK again')
    assert values(latest(status))['link'] == 'up'
    odom.clear()
    odom.wait_count(5, WAIT, 'odom resuming from the new link')
    assert second.commands(), 'the new emulator got no first command'
    assert int(values(latest(status))['connects']) == 2


def test_driver_started_before_the_robot_links_when_it_appears(driver, emulators, status, odom):
    port = free_port()
    proc = driver(port)
    wait_until(level_is(status, DiagnosticStatus.ERROR, '127.0.0.1:%d' % port), START,
               what='status ERROR naming the address')
    time.sleep(2.0)                     # retrying all along
    assert proc.alive(), died(proc)
    assert odom.snapshot() == []
    emu = emulators(port)
    wait_until(level_is(status, DiagnosticStatus.OK), WAIT, what='status OK once it listens')
    odom.wait_count(5, WAIT, 'odom from the stream')
    assert emu.commands()


def test_status_goes_on_while_ros_time_is_held(driver, emulator, status):
    """hil: ROS time held (the runner's events, lockstep waiting for a stalled node) does not
    silence the status, which is due every STATUS_PERIOD of ROS time: its controller saw the
    driver silent for seconds of wall time and reported NO_DRIVER once time ran on."""
    rospy.set_param('/use_sim_time', True)
    clock = rospy.Publisher('/clock', Clock, queue_size=1, latch=True)
    try:
        clock.publish(Clock(rospy.Time(5.0)))     # held there for the whole test
        proc = start_linked(driver, emulator)
        wait_until(level_is(status, DiagnosticStatus.OK), START, what='status OK')
        status.clear()
        status.wait_count(5, WAIT, 'status while ROS time is held at 5 s')
        assert proc.alive(), died(proc)
        assert latest(status).level == DiagnosticStatus.OK
    finally:
        clock.unregister()
        rospy.delete_param('/use_sim_time')


# -- 6. a misbehaving peer --------------------------------------------------------------------
def sensors(steps):
    # non-zero gyro bytes: a window of the stream that straddles the truncated packet and the
    # next one, were it accepted as sensors, reads them as step counters (a jump in the odom).
    # The stream has no checksum: only the payload's plausibility rejects such a window (this
    # one reads the acceleration magnitude's bytes as an ambient value > 4095)
    return protocol.Sensors(accel=(0, 0, 800), acc_magnitude=800.0, gyro=(300, -300, 0),
                            magnetometer_ut=(20.0, 0.0, -40.0), temperature_c=25,
                            proximity=(50,) * 8, ambient=(3950,) * 8, tof_mm=2000,
                            steps_left=steps, steps_right=steps, battery_raw=3194, sd_ok=1,
                            selector=15)


def sensor_packet(steps):
    return bytes([protocol.SENSORS]) + protocol.encode_sensors(sensors(steps))


class BadPeer:
    """A TCP server that, after the driver's first command, sends garbage, a wrong header, an
    image header (no image requested), a truncated sensor packet, then ``valid`` sensor packets
    at 50 Hz with the step counters up by 10 each, then the last one again and again."""

    STEP, VALID = 10, 100

    def __init__(self):
        self.sock = socket.socket()
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind(('127.0.0.1', 0))
        self.sock.listen(1)
        self.port = self.sock.getsockname()[1]
        self.stop = threading.Event()
        self.received = bytearray()
        self.valid_sent = 0
        self.conn = None
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        try:
            conn, _ = self.sock.accept()
        except OSError:
            return
        self.conn = conn
        conn.settimeout(0.02)
        try:
            while len(self.received) < protocol.COMMAND_LEN and not self.stop.is_set():
                self._drain(conn)
            conn.sendall(b'\xff\xfe\x00\x7f\x55\xaa' * 5)           # garbage
            conn.sendall(b'\x42' + b'\x10' * 20)                     # a wrong header
            conn.sendall(b'\x01' + b'\x00' * 10)                     # image, not requested
            conn.sendall(sensor_packet(0)[:60])            # truncated: 59 of 104 bytes
            k = 0
            while not self.stop.is_set():
                conn.sendall(sensor_packet(self.STEP * min(k, self.VALID)))
                k += 1
                self.valid_sent = min(k, self.VALID + 1)
                self._drain(conn)
        except OSError:
            pass

    def _drain(self, conn):
        try:
            data = conn.recv(4096)
            if data:
                self.received.extend(data)
        except socket.timeout:
            pass

    def close(self):
        self.stop.set()
        for s in (self.conn, self.sock):
            if s is not None:
                try:
                    s.shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass
                s.close()
        self.thread.join(5)


@pytest.fixture
def bad_peer():
    p = BadPeer()
    yield p
    p.close()


def test_corrupted_stream_is_skipped_and_counted(bad_peer, driver, status, odom):
    proc = driver(bad_peer.port)
    wait_until(lambda: bad_peer.valid_sent > BadPeer.VALID, START, what='all valid packets sent')
    end = BadPeer.STEP * BadPeer.VALID * M_PER_STEP          # 1000 steps: 0.129 m
    # odometry from the valid packets only: a corrupted window accepted as sensors would
    # put its garbage step counters into the pose (catches a reader that does not resync)
    wait_until(lambda: latest(odom) is not None
               and abs(latest(odom).pose.pose.position.x - end) < 1e-6, WAIT,
               what='odom x at %.4f m (now %s)' % (end, latest(odom) and
                                                    latest(odom).pose.pose.position.x))
    xs = [m.pose.pose.position.x for m in odom.snapshot()]
    assert all(b >= a for a, b in zip(xs, xs[1:])), 'odom went backwards'
    assert all(abs(m.pose.pose.position.y) < 1e-9 and abs(m.pose.pose.orientation.z) < 1e-9
               for m in odom.snapshot()), 'odom turned: a corrupted window was read as sensors'

    def counted():
        s = latest(status)
        return s is not None and int(values(s)['stream_errors']) > 0 and s
    s = wait_until(counted, WAIT, what='stream_errors > 0 in driver/status')
    v = values(s)
    assert s.level == DiagnosticStatus.OK, s              # the link stayed up
    assert v['last_stream_error'], v
    assert int(v['connects']) == 1, v                     # no reconnection for bad bytes
    assert proc.alive(), died(proc)
    cmd = protocol.decode_command(bytes(bad_peer.received[:protocol.COMMAND_LEN]))
    assert cmd.request == protocol.REQUEST_SENSORS


# -- 7. odometry and its TF -------------------------------------------------------------------
def tf_seen(rec):
    return [t for m in rec.snapshot() for t in m.transforms
            if t.header.frame_id == 'robot0/odom' and t.child_frame_id == 'robot0/base_link']


def test_odometry_follows_the_wheels_and_no_tf_by_default(driver, emulator, robot0, odom):
    tf = Recorder('/tf', TFMessage)
    try:
        start_linked(driver, emulator, robot0)
        odom.wait_count(5, WAIT, 'odom from the stream')
        m = latest(odom)
        assert (m.header.frame_id, m.child_frame_id) == ('robot0/odom', 'robot0/base_link')
        robot0.start_stream(0.05, 0.0)
        wait_speeds(emulator, lambda l, r: l > 300 and r > 300, 'wheels at 0.05 m/s')
        time.sleep(0.5)
        odom.clear()
        time.sleep(2.0)
        msgs = odom.snapshot()
        robot0.stop_stream()
        assert len(msgs) > 10, len(msgs)
        a, b = msgs[0], msgs[-1]
        dt = (b.header.stamp - a.header.stamp).to_sec()
        speed = (b.pose.pose.position.x - a.pose.pose.position.x) / dt
        # loose: the emulator's steps and the driver's stamps are both wall time, jittered
        assert 0.03 < speed < 0.07, speed
        assert abs(b.pose.pose.position.y) < 0.005 and abs(b.pose.pose.orientation.z) < 0.05, b
        mean_v = sum(m.twist.twist.linear.x for m in msgs) / len(msgs)
        assert 0.03 < mean_v < 0.07, mean_v
        # no odom -> base_link TF by default (the overhead camera owns world -> base_link)
        assert tf_seen(tf) == []
    finally:
        tf.close()


def test_publish_tf_gives_the_odom_transform(driver, emulator):
    tf = Recorder('/tf', TFMessage)
    try:
        start_linked(driver, emulator, publish_tf='true')
        wait_until(lambda: tf_seen(tf), WAIT, what='robot0/odom -> robot0/base_link on /tf')
    finally:
        tf.close()


# -- 8. LEDs ----------------------------------------------------------------------------------
def leds(*data):
    return UInt8MultiArray(data=bytes(data))


def test_leds_and_rgb_leds(driver, emulator, robot0):
    proc = start_linked(driver, emulator)
    robot0.connected(robot0.led, robot0.rgb)
    # LED1, LED3, LED5, LED7, body, front -> bits 0..5 (catches a wrong bit order)
    robot0.led.publish(leds(1, 0, 1, 0, 1, 255))
    wait_until(lambda: emulator.firmware.command.leds == 0b110101, WAIT,
               what='LEDs 0b110101 (now %s)' % bin(emulator.firmware.command.leds))
    n = len(emulator.commands())
    robot0.led.publish(leds(1, 1, 1, 1, 1))              # 5 values: ignored, with a warning
    wait_until(lambda: warn_lines(proc, 'cmd_led: 5 values'), WAIT, what='the cmd_led warning')
    assert emulator.firmware.command.leds == 0b110101
    assert len(emulator.commands()) == n                  # nothing sent for it
    rgb = (0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 5)
    robot0.rgb.publish(leds(*rgb))
    wait_until(lambda: emulator.firmware.command.rgb == rgb, WAIT,
               what='rgb %s (now %s)' % (rgb, emulator.firmware.command.rgb))
    assert emulator.firmware.command.leds == 0b110101    # the LEDs kept
    n = len(emulator.commands())
    # over 100: refused with a warning (catches a range check that lets 101 through to the
    # encoder, which raises in the callback, or to the robot, which ignores it)
    robot0.rgb.publish(leds(*(rgb[:-1] + (101,))))
    wait_until(lambda: warn_lines(proc, 'rgb_leds:', '101'), WAIT, what='the rgb_leds warning')
    robot0.rgb.publish(leds(*rgb[:11]))                  # 11 values: refused as well
    wait_until(lambda: len(warn_lines(proc, 'rgb_leds:')) >= 2, WAIT, what='the second warning')
    assert emulator.firmware.command.rgb == rgb
    assert len(emulator.commands()) == n                  # nothing sent for either
    assert 'Traceback' not in proc.output(), proc.output()
    assert proc.alive(), died(proc)


# -- 9. required parameters -------------------------------------------------------------------
@pytest.mark.parametrize('missing', ['epuck2_address', 'wheel_radius'])
def test_missing_required_parameter_exits_with_a_fix(driver, missing):
    proc = driver(1000, **{('address' if missing == 'epuck2_address' else missing): None})
    try:
        code = proc.popen.wait(START)
    except subprocess.TimeoutExpired:
        pytest.fail('the driver runs without ~%s:\n%s' % (missing, proc.output()))
    out = proc.output()
    assert code != 0, out
    line = [ln for ln in out.splitlines() if '~' + missing in ln]
    assert line and 'Fix' in line[0], out
