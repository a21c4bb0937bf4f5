"""The driver's TCP link to the robot, without ROS: connect, send the first packet, read the
robot's stream into the driver core, reconnect with backoff for ever (a driver that gives up
leaves its robot driving: the firmware keeps the last speed, reference 3.5). GCtronic's driver
tries 3 times and exits (reference 4).

The caller gives the clocks and what to do with the results: ``now()`` ROS time [s],
``on_readings(list)`` for the readings of each chunk, ``on_change()`` when the link's state
changes (the node publishes ``driver/status``), ``log(level, text)`` with level 'info', 'warn'
or 'error'. ``lock`` guards the core and the socket: hold it around any use of the core and
``send``.
"""
import socket
import threading
import time

CONNECT_TIMEOUT = 1.0      # [s wall]
READ_POLL = 0.1            # [s wall] how often a silent link is checked for a stall
FIRST_BACKOFF = 0.05       # [s wall] the first wait after a failed attempt, doubled up to the max


class Link:
    """The link of ``core`` (driver_core.DriverCore) to ``target()`` -> (host, port), which may
    raise OSError or ValueError while the address is not known yet."""

    def __init__(self, core, target, now, on_readings, on_change, log, reconnect_max=0.5):
        self.core, self.target, self.now = core, target, now
        self.on_readings, self.on_change, self.log = on_readings, on_change, log
        self.reconnect_max = reconnect_max
        self.lock = threading.Lock()
        self.sock = None
        self.stopping = False
        self.reported = False      # the state has been reported once (the first attempt's)

    def send(self, packet):
        """Send ``packet`` with ``lock`` held; nothing without a connection. A failed send
        closes the connection (the loop reconnects)."""
        if self.sock is None or packet is None:
            return
        try:
            self.sock.sendall(packet)
        except OSError as e:
            try:
                self.sock.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            self.core.disconnected('send failed: %s' % e)

    def run(self):
        """The link loop (a thread's body) until ``close``."""
        backoff = FIRST_BACKOFF
        while not self.stopping:
            try:
                served = self._connect_and_read()
            except Exception as e:      # never die: log, and try again
                self.log('error', 'link loop: %r' % e)
                served = False
            if self.stopping:
                return
            backoff = FIRST_BACKOFF if served else min(2 * backoff, self.reconnect_max)
            time.sleep(backoff)

    def close(self, last_packet=None):
        """Stop the loop; ``last_packet`` (the stop packet) goes out first if connected.
        Returns whether it did."""
        self.stopping = True
        with self.lock:
            sent = self.sock is not None and last_packet is not None
            self.send(last_packet)
        return sent

    def _connect_and_read(self):
        """One connection: returns whether the robot answered on it."""
        try:
            target = self.target()
            sock = socket.create_connection(target, timeout=CONNECT_TIMEOUT)
        except (OSError, ValueError) as e:
            self._down(str(e))
            return False
        try:
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            sock.settimeout(READ_POLL)
            with self.lock:
                self.sock = sock
                self.send(self.core.connected(self.now(), time.monotonic()))
            reason = self._read(sock, '%s:%d' % target)
        finally:
            with self.lock:
                self.sock = None
                served = self.core.link
            sock.close()
        self._down(reason)
        if served and not self.stopping:
            self.log('warn', 'link lost (%s): reconnecting' % reason)
        return served

    def _down(self, reason):
        with self.lock:
            changed = self.core.link or self.core.link_error != reason or not self.reported
            self.core.disconnected(reason)
        if changed and not self.stopping:
            self.reported = True
            self.on_change()

    def _read(self, sock, where):
        """Read the robot's stream until the link fails; returns why it did."""
        while not self.stopping:
            try:
                data = sock.recv(65536)
            except socket.timeout:
                data = None
            except OSError as e:
                return 'receive failed: %s' % e
            if data == b'':
                return 'closed by the robot'
            now, wall = self.now(), time.monotonic()
            with self.lock:
                if not self.core.tcp:
                    return self.core.link_error     # a send failed
                if data is None:
                    if self.core.stalled(now, wall):
                        return 'nothing received for %.1f s' % self.core.link_timeout
                    continue
                was_up = self.core.link
                readings = self.core.feed(now, wall, data)
            if not was_up:
                self.log('info', 'link up to %s' % where)
                self.reported = True
                self.on_change()
            if readings:
                self.on_readings(readings)
        return 'stopping'
