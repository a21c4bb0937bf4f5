"""A TCP server that behaves like an e-puck2's Wi-Fi firmware (``firmware.Firmware`` behind a
real socket), for users without robots, the tests and ``sim:=hil`` (no ROS).

Like the ESP32's server (reference 1.2): ``listen`` with a backlog of 1 and one client served at
a time; after a disconnect it goes back to ``accept`` with the motors still turning. The reply
stream (one cycle every ``period`` s, about 50 Hz on the firmware, reference 4) is driven by
whoever owns the clock: ``advance(now)`` with the host's time (the simulator's, in hil), or
``start_paced()`` for wall time (the standalone emulator).
"""
import socket
import threading
import time

from epuck2_driver.firmware import Firmware

FIRMWARE_PERIOD = 0.02     # [s] one reply cycle (reference 4: at most about 50 Hz)
SEND_TIMEOUT = 0.5         # [s wall] a client that takes nothing for this long is dropped


class EmulatorServer:
    """One emulated robot on ``host``:``port`` (0: any free port; ``port`` then says which).
    ``on_command(left, right)`` is called (from the server's thread) with the speeds in force
    [steps/s] after each valid command; ``on_link(up)`` when a client is served or gone."""

    def __init__(self, port=1000, host='0.0.0.0', firmware=None, on_command=None,
                 on_link=None, period=FIRMWARE_PERIOD):
        self.firmware = firmware or Firmware()
        self.on_command, self.on_link = on_command, on_link
        self.period = period
        self.lock = threading.Lock()
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind((host, port))
        self.sock.listen(1)
        self.port = self.sock.getsockname()[1]
        self.conn = None
        self.offline = False             # the link fault: no client is served
        self.clients = 0                 # clients served so far
        self.sent = 0                    # reply cycles sent
        self._now = None                 # the host time of the last advance [s]
        self._next = None                # when the next reply cycle is due [s]
        self._closed = threading.Event()
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    @property
    def connected(self):
        return self.conn is not None

    def _serve(self):
        while not self._closed.is_set():
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return                                  # closed
            if self.offline:                            # out of Wi-Fi range: refused
                conn.close()
                continue
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            conn.settimeout(SEND_TIMEOUT)
            with self.lock:
                self.firmware.reset_link()
                self.conn = conn
                self.clients += 1
            if self.on_link:
                self.on_link(True)
            try:
                self._read(conn)
            finally:
                with self.lock:
                    if self.conn is conn:
                        self.conn = None
                conn.close()
                if self.on_link:
                    self.on_link(False)

    def _read(self, conn):
        while not self._closed.is_set():
            try:
                data = conn.recv(4096)
            except socket.timeout:
                continue
            except OSError:
                return
            if not data:
                return                                  # the client closed
            with self.lock:
                silent = not self.firmware.streaming
                applied = self.firmware.receive(data)
                speeds = (self.firmware.left, self.firmware.right)
                # the firmware answers its first command within a loop cycle; here at once,
                # so that a client linking while the host's time is held hears the robot
                first = self.firmware.replies() if applied and silent else b''
            if first:
                self._send(conn, first)
            if applied and self.on_command:
                self.on_command(*speeds)

    def advance(self, now):
        """The host's clock reads ``now`` [s]: the motors turn since the last call, and a reply
        cycle goes out when one is due (at most one per call; a host that fell behind skips the
        cycles it missed, as a busy firmware would)."""
        with self.lock:
            if self._now is not None and now > self._now:
                self.firmware.advance(now - self._now)
            self._now = now
            if self._next is None or now < self._next - self.period:
                self._next = now                        # first call, or time went back
            if now + 1e-9 < self._next or self.conn is None:
                return
            self._next += self.period
            if self._next <= now:
                self._next = now + self.period

            data, conn = self.firmware.replies(), self.conn
        if data:
            self._send(conn, data)

    def _send(self, conn, data):
        try:
            conn.sendall(data)
            self.sent += 1
        except OSError:                                 # (socket.timeout too) drop the client
            try:
                conn.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass

    def start_paced(self, clock=time.monotonic):
        """Drive ``advance`` from ``clock`` (wall time) in a thread of its own."""
        def run():
            while not self._closed.is_set():
                self.advance(clock())
                self._closed.wait(self.period / 4)
        t = threading.Thread(target=run, daemon=True)
        t.start()
        return t

    def set_offline(self, offline):
        """The link fault (a robot out of Wi-Fi range): while ``offline`` the client is dropped
        and new ones are closed at once; the motors keep their speed, as the firmware's do."""
        self.offline = bool(offline)
        conn = self.conn
        if offline and conn is not None:
            try:
                conn.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass

    def close(self):
        self._closed.set()
        try:
            self.sock.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass
        self.sock.close()
        conn = self.conn
        if conn is not None:
            try:
                conn.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
        self._thread.join(2.0)
