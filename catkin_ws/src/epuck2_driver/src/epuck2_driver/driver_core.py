"""The e-puck2 driver without sockets or ROS (the nmea_navsat_driver shape): one object fed the
link's events, the received bytes and the commands, each with its time, that returns the packets
to send and the readings to publish. The node (nodes/epuck2_driver) only moves bytes and messages.

Times: ``now`` is ROS time [s] (simulated in hil, wall on real robots); ``wall`` is wall time [s].

Safety the GCtronic driver lacks (reference 3.5, 4):
* a command watchdog: no ``cmd_vel`` for longer than ``cmd_timeout`` -> wheels to zero (the
  firmware keeps the last speed for ever);
* a non-finite command is refused: wheels to zero and a warning;
* the stop packet (``stop_packet``) for shutdown;
* the link is declared lost when the robot has sent nothing for ``link_timeout`` in ROS time and
  in wall time alike (simulated time held by the simulator's pause stops the emulator's stream
  without the link being lost), and reconnection is link.Link's, with backoff, for ever.
"""
import dataclasses
from dataclasses import dataclass
from typing import List

from epuck2_driver import protocol as p
from epuck2_driver.wheels import Dither, Odometry

OK, WARN, ERROR, STALE = 0, 1, 2, 3       # diagnostic_msgs/DiagnosticStatus levels
LED_COUNT = 6                             # cmd_led: LED1, LED3, LED5, LED7, body, front


@dataclass
class Reading:
    """One sensor packet at ROS time ``t``, with the odometry it gives."""
    t: float
    sensors: p.Sensors
    odom: tuple              # (x, y, theta, v, w) [m, rad, m/s, rad/s] in the odometry frame


@dataclass
class ImageReading:
    t: float
    rgb565: bytes            # protocol.decode_image turns it into an RGB array


class RateMeter:
    """Events per second over a sliding window of ``window`` s."""

    def __init__(self, window=1.0):
        self.window, self.times = window, []

    def add(self, t):
        self.times.append(t)
        self._trim(t)

    def rate(self, t):
        self._trim(t)
        return len(self.times) / self.window

    def _trim(self, t):
        while self.times and (self.times[0] < t - self.window or self.times[0] > t):
            self.times.pop(0)


class DriverCore:
    """One robot's driver. ``geometry``: wheels.WheelGeometry; ``images``: request the camera
    stream too; ``where``: 'host:port' for messages."""

    def __init__(self, geometry, cmd_timeout=0.5, images=False, link_timeout=1.0, where='',
                 calibrate_ir=False):
        self.geometry = geometry
        self.cmd_timeout, self.link_timeout, self.where = cmd_timeout, link_timeout, where
        request = p.REQUEST_SENSORS | (p.REQUEST_IMAGE if images else 0)
        self.cmd = p.Command(request=request)
        self.calibrate_ir = calibrate_ir
        self.reader = p.PacketReader(images=images)
        self.odom = Odometry(geometry)
        self.dither = Dither(geometry.clamp)
        self.link = False             # the robot answers on a connection
        self.tcp = False              # a TCP connection is made
        self.link_error = 'not connected yet'
        self.last_cmd = None          # ROS time of the newest cmd_vel
        self.moving = False           # wheels commanded to non-zero since the last stop
        self.last_rx = None           # (ROS, wall) time the robot last sent something
        self.sensor_rate, self.cmd_rate = RateMeter(), RateMeter()
        self.counts = dict(connects=0, commands=0, refused=0, watchdog_stops=0, sensors=0,
                           images=0, empty=0)

    # -- link -----------------------------------------------------------------------------
    def connected(self, now, wall):
        """A TCP connection is made: returns the first packet, which starts the robot's stream
        (the firmware is silent until it gets one; its speeds are those in force, zero after
        the watchdog). The link counts as up from the robot's first reply on (``feed``): a
        connection the robot does not serve (another client's, a robot leaving the Wi-Fi) is
        not a link."""
        self.link, self.link_error = False, 'connected, waiting for the robot\'s first reply'
        self.tcp = True
        self.last_rx = (now, wall)
        self.reader = p.PacketReader(images=self.reader.images, errors=self.reader.errors)
        self.counts['connects'] += 1
        first = dataclasses.replace(self.cmd)
        if self.calibrate_ir:
            first.settings |= p.SETTING_CALIBRATE_IR
        return p.encode_command(first)

    def disconnected(self, reason):
        self.link, self.tcp, self.link_error = False, False, reason

    def stalled(self, now, wall):
        """Whether a connection has been silent for ``link_timeout`` in ROS and wall time."""
        if not self.tcp or self.last_rx is None:
            return False
        t0, w0 = self.last_rx
        return now - t0 > self.link_timeout and wall - w0 > self.link_timeout

    # -- commands -------------------------------------------------------------------------
    def command(self, now, v, w):
        """A cmd_vel (v [m/s], w [rad/s]) at ``now``: (packet, warning or None). A non-finite
        command stops the wheels and is refused with a warning."""
        self.last_cmd = now
        self.cmd_rate.add(now)
        try:
            left, right = self.dither(*self.geometry.wheel_speeds(v, w))
            warning = None
            self.counts['commands'] += 1
        except ValueError as e:
            left = right = 0
            self.dither.reset()
            warning = 'refused %s: wheels stopped' % e
            self.counts['refused'] += 1
        self.cmd.left, self.cmd.right = left, right
        self.moving = bool(left or right)
        return p.encode_command(self.cmd), warning

    def leds(self, data):
        """cmd_led: exactly LED_COUNT values, non-zero = on (LED1, LED3, LED5, LED7, body,
        front). (packet, None) or (None, error)."""
        data = list(data)
        if len(data) != LED_COUNT:
            return None, ('cmd_led: %d values, expected %d (LED1, LED3, LED5, LED7, body, front):'
                          ' ignored' % (len(data), LED_COUNT))
        self.cmd.leds = sum(1 << i for i, on in enumerate(data) if on)
        return p.encode_command(self.cmd), None

    def rgb_leds(self, data):
        """rgb_leds: exactly 12 values 0-100 (R, G, B of LED2, LED4, LED6, LED8)."""
        data = [int(x) for x in data]
        if len(data) != p.RGB_LEN or not all(0 <= x <= p.RGB_MAX for x in data):
            return None, ('rgb_leds: %r: expected %d values in [0, %d] (R, G, B of LED2, 4, 6, 8):'
                          ' ignored' % (data, p.RGB_LEN, p.RGB_MAX))
        self.cmd.rgb = tuple(data)
        return p.encode_command(self.cmd), None

    def check(self, now):
        """The watchdog at ``now``: the zero-speed packet when commands stopped for longer than
        ``cmd_timeout`` while the wheels turn, else None."""
        if not self.moving or self.last_cmd is None or now - self.last_cmd <= self.cmd_timeout:
            return None
        self.cmd.left = self.cmd.right = 0
        self.moving = False
        self.dither.reset()
        self.counts['watchdog_stops'] += 1
        return p.encode_command(self.cmd)

    def stop_packet(self):
        """The shutdown packet: streams off, wheels at zero, sound stopped (reference 3.5)."""
        self.cmd.left = self.cmd.right = 0
        self.moving = False
        return p.encode_command(p.stop_command())

    # -- the robot's stream ---------------------------------------------------------------
    def feed(self, now, wall, data):
        """Bytes from the robot at ``now``: the readings they complete (Reading, ImageReading).
        The first bytes on a connection bring the link up."""
        if data:
            self.last_rx = (now, wall)
            if self.tcp and not self.link:
                self.link, self.link_error = True, ''
        out: List[object] = []
        for packet in self.reader.feed(data):
            if packet.kind == p.SENSORS:
                s = packet.value
                self.counts['sensors'] += 1
                self.sensor_rate.add(now)
                out.append(Reading(now, s, self.odom.update(now, s.steps_left, s.steps_right)))
            elif packet.kind == p.IMAGE:
                self.counts['images'] += 1
                out.append(ImageReading(now, packet.value))
            else:
                self.counts['empty'] += 1
        return out

    # -- status ---------------------------------------------------------------------------
    def status(self, now):
        """(level, message, [(key, value)]) for ``driver/status``: OK while the link is up,
        ERROR with the reason while it is down."""
        values = [('link', 'up' if self.link else 'down'), ('address', self.where),
                  ('sensor_rate_hz', '%.1f' % self.sensor_rate.rate(now)),
                  ('cmd_rate_hz', '%.1f' % self.cmd_rate.rate(now)),
                  ('stream_errors', str(self.reader.errors)),
                  ('last_stream_error', self.reader.last_error)]
        values += [(k, str(v)) for k, v in self.counts.items()]
        if self.link:
            return OK, 'link up to %s' % self.where, values
        return ERROR, 'no link to %s: %s' % (self.where, self.link_error), values

