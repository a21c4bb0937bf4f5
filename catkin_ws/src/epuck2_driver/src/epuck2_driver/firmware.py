"""The e-puck2 firmware as its TCP client sees it (no ROS, no sockets): the model behind the
emulator (``epuck2_driver.emulator``).

What it does, as the reference documents the firmware (epuck2_wifi_protocol.md 1.3-1.5, 3.5):
* silent until one complete 21-byte command whose byte 0 is 0x80 has arrived; then a reply on
  every cycle of its loop, whether or not new commands come (``replies``): the image (request
  bit 0) before the sensors (bit 1), or the empty packet 0x03 when neither is requested;
* of several commands waiting, the newest counts; bytes that do not start a command are
  dropped (and counted) until one does;
* the wheel speeds clamped at +-1100 steps/s and kept for ever (no timeout anywhere in the
  firmware); settings bit 2 sets the step counters from bytes 3-6 instead of the speeds;
* step counters integrated from the clamped speeds (32-bit inside, sent as int16);
* plausible sensors: 1 g on the accelerometer, a charged battery, the selector at 15 (the
  position the Wi-Fi mode needs), a quiet room, free proximity sensors, the ToF at 2 m.
"""
import random

from epuck2_driver import protocol as p
from epuck2_driver.wheels import FIRMWARE_CLAMP

BATTERY_RAW = int(3.9 * 819.2)      # 3.9 V
ONE_G = 800                         # accelerometer raw (reference section 1.5)


def clamp(speed, limit=FIRMWARE_CLAMP):
    return max(-limit, min(limit, speed))


class Firmware:
    """One robot's firmware state. ``receive(bytes)`` takes what the client sent, ``advance(dt)``
    moves the motors, ``replies()`` is what one loop cycle sends."""

    def __init__(self, seed=0, speed_clamp=FIRMWARE_CLAMP):
        self.speed_clamp = speed_clamp
        self.command = None             # the newest valid Command (None: still silent)
        self.left = self.right = 0      # [steps/s] clamped, in force
        self.steps = [0.0, 0.0]         # left, right step counters (32-bit in the firmware)
        self.commands = 0               # valid commands received
        self.dropped = 0                # bytes dropped while looking for a command
        self._held_steps = None         # counters re-set every cycle while the newest command
        #                                 has settings bit 2 (the ESP32 re-sends it each cycle)
        self._buf = bytearray()
        self._rng = random.Random(seed)

    @property
    def streaming(self):
        return self.command is not None

    def reset_link(self):
        """A new client: silent again until its first valid command (the receive buffer is
        cleared); the motors keep their speed (reference 3.5)."""
        self.command = None
        self._buf.clear()

    def receive(self, data):
        """Bytes from the client; returns the valid commands among them that were applied (the
        newest of a burst only, as the firmware flushes older ones)."""
        self._buf.extend(data)
        buf, found = self._buf, []
        while len(buf) >= p.COMMAND_LEN:
            if buf[0] != p.COMMAND_ID:
                start = buf.find(p.COMMAND_ID)
                n = len(buf) if start < 0 else start
                self.dropped += n
                del buf[:n]
                continue
            found.append(p.decode_command(bytes(buf[:p.COMMAND_LEN])))
            del buf[:p.COMMAND_LEN]
        if found:
            self._apply(found[-1])
        return found[-1:]

    def _apply(self, cmd):
        self.command = cmd
        self.commands += 1
        if cmd.settings & p.SETTING_SET_STEPS:
            self._held_steps = (float(cmd.left), float(cmd.right))
            self.steps = list(self._held_steps)
        else:
            self._held_steps = None
            self.left = clamp(cmd.left, self.speed_clamp)
            self.right = clamp(cmd.right, self.speed_clamp)

    def advance(self, dt):
        """The motors turn for ``dt`` [s] at the speeds in force. While the newest command sets
        the steps (settings bit 2), the counters stay at its values: the ESP32 passes the last
        command to the F407 on every UART cycle (reference 1.3) and the F407 sets the counters
        each time (Asercom2.c); the wheels keep the speed they had."""
        if self._held_steps is not None:
            self.steps = list(self._held_steps)
            return
        self.steps[0] += self.left * dt
        self.steps[1] += self.right * dt

    def counters(self):
        """The step counters as the packet carries them (int16, wrapped)."""
        return tuple(((int(s) + 32768) % 65536) - 32768 for s in self.steps)

    def sensors(self):
        r = self._rng
        left, right = self.counters()
        return p.Sensors(
            accel=(r.randint(-4, 4), r.randint(-4, 4), ONE_G + r.randint(-4, 4)),
            acc_magnitude=float(ONE_G), orientation_deg=0.0, inclination_deg=0.0,
            gyro=tuple(r.randint(-20, 20) for _ in range(3)),
            magnetometer_ut=(20.0, 0.0, -40.0), temperature_c=25,
            proximity=tuple(r.randint(0, 30) for _ in range(8)),
            ambient=tuple(r.randint(3900, 4000) for _ in range(8)),
            tof_mm=2000, microphone=tuple(r.randint(0, 20) for _ in range(4)),
            steps_left=left, steps_right=right, battery_raw=BATTERY_RAW, sd_ok=1,
            selector=15)

    def image(self):
        """A plausible 160x120 frame: a grey floor with a gradient (RGB565 bytes)."""
        import numpy as np
        row = np.linspace(60, 200, p.IMAGE_WIDTH, dtype=np.uint8)
        rgb = np.repeat(np.repeat(row[None, :, None], p.IMAGE_HEIGHT, 0), 3, 2)
        return p.encode_image(rgb)

    def replies(self):
        """The bytes one loop cycle sends: nothing while silent, else per the request bits."""
        if self.command is None:
            return b''
        req, out = self.command.request, []
        if req & p.REQUEST_IMAGE:
            out.append(bytes([p.IMAGE]) + self.image())
        if req & p.REQUEST_SENSORS:
            out.append(bytes([p.SENSORS]) + p.encode_sensors(self.sensors()))
        if not req & (p.REQUEST_IMAGE | p.REQUEST_SENSORS):
            out.append(bytes([p.EMPTY]))
        return b''.join(out)
