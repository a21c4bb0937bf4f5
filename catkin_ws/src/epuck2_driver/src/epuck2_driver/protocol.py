"""The e-puck2 Wi-Fi TCP protocol (no ROS): the 21-byte command packet, the robot's reply
packets (sensors, image, empty) and a reader that splits the reply stream into packets.

Facts: ../shared/reference/epuck2_wifi_protocol.md section 1 (GCtronic's ESP32 firmware
socket_e-puck2.c and the F407's Asercom2.c; GCtronic's driver epuck2_driver_cpp.cpp 311-471 and
1186-1206). Multi-byte fields are little-endian (the F407 comment saying big endian is wrong).

Command (PC -> robot, section 1.3): id 0x80, request (bit0 image, bit1 sensors), settings (bit0
calibrate IR, bit1 on-board obstacle avoidance, bit2 bytes 3-6 set the step counters), left and
right motor int16 [steps/s], LEDs (bits LED1, LED3, LED5, LED7, body, front), 4 x RGB (LED2, 4, 6,
8; 0-100 each), sound. Replies (robot -> PC, section 1.4): a header byte, then 0x01: a 160x120
RGB565 image (38400 bytes, high byte first), 0x02: 104 bytes of sensors (section 1.5), 0x03: none
(the answer to a command whose request byte is 0).
"""
import math
import struct
from dataclasses import dataclass, field, fields
from typing import List, Tuple

COMMAND_ID = 0x80
COMMAND_LEN = 21
IMAGE, SENSORS, EMPTY = 0x01, 0x02, 0x03          # reply headers
IMAGE_WIDTH, IMAGE_HEIGHT = 160, 120
IMAGE_LEN = IMAGE_WIDTH * IMAGE_HEIGHT * 2         # 38400 bytes of RGB565
SENSOR_LEN = 104
PAYLOAD_LEN = {IMAGE: IMAGE_LEN, SENSORS: SENSOR_LEN, EMPTY: 0}

REQUEST_IMAGE, REQUEST_SENSORS = 0x01, 0x02         # request byte bits
SETTING_CALIBRATE_IR, SETTING_OBSTACLE_AVOIDANCE, SETTING_SET_STEPS = 0x01, 0x02, 0x04
LED_BITS = 6                                       # LED1, LED3, LED5, LED7, body, front
RGB_LEN = 12                                       # R, G, B of LED2, LED4, LED6, LED8
RGB_MAX = 100                                      # percent; the ESP32 ignores larger values
SOUND_MARIO, SOUND_UNDERWORLD, SOUND_STARWARS = 0x01, 0x02, 0x04
SOUND_TONE_A, SOUND_TONE_B, SOUND_STOP = 0x08, 0x10, 0x20
INT16_MIN, INT16_MAX = -32768, 32767

_COMMAND = struct.Struct('<BBBhhB12BB')
# offsets 0-5 accel, 6-17 magnitude/orientation/inclination, 18-23 gyro, 24-35 magnetometer,
# 36 temperature, 37-52 proximity, 53-68 ambient, 69-70 ToF, 71-78 microphones, 79-82 step
# counters, 83-84 battery, 85 micro-SD, 86-88 RC5, 89 selector, 90-101 ground sensors,
# 102 button, 103 reserved (reference section 1.5)
_SENSORS = struct.Struct('<3h3f3h3fB8H8HH4HhhHBBBBB3H3HBB')
assert _COMMAND.size == COMMAND_LEN and _SENSORS.size == SENSOR_LEN


class ProtocolError(ValueError):
    """Bytes or values that do not make a valid packet (the message says which and why)."""


@dataclass
class Command:
    """One command packet's fields (reference section 1.3)."""
    request: int = REQUEST_SENSORS
    settings: int = 0
    left: int = 0            # [steps/s], or a step-counter value with SETTING_SET_STEPS
    right: int = 0
    leds: int = 0            # bit mask, LED_BITS bits
    rgb: Tuple[int, ...] = (0,) * RGB_LEN
    sound: int = 0


def encode_command(cmd):
    """The 21 bytes of ``cmd``; ProtocolError when a field is out of its range."""
    for name, value, lo, hi in (('request', cmd.request, 0, 3), ('settings', cmd.settings, 0, 7),
                                ('left', cmd.left, INT16_MIN, INT16_MAX),
                                ('right', cmd.right, INT16_MIN, INT16_MAX),
                                ('leds', cmd.leds, 0, (1 << LED_BITS) - 1),
                                ('sound', cmd.sound, 0, 0x3F)):
        if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
            raise ProtocolError('command %s: %r not an integer in [%d, %d]' % (name, value, lo, hi))
    rgb = tuple(cmd.rgb)
    if len(rgb) != RGB_LEN or not all(isinstance(c, int) and 0 <= c <= RGB_MAX for c in rgb):
        raise ProtocolError('command rgb: %r is not %d integers in [0, %d]'
                            % (rgb, RGB_LEN, RGB_MAX))
    return _COMMAND.pack(COMMAND_ID, cmd.request, cmd.settings, cmd.left, cmd.right, cmd.leds,
                         *rgb, cmd.sound)


def decode_command(data):
    """The Command in 21 bytes (what the firmware reads); ProtocolError on a wrong length or
    id. RGB values above 100 are kept: the firmware ignores them, the decoder does not judge."""
    data = bytes(data)
    if len(data) != COMMAND_LEN:
        raise ProtocolError('command packet: %d bytes, expected %d' % (len(data), COMMAND_LEN))
    v = _COMMAND.unpack(data)
    if v[0] != COMMAND_ID:
        raise ProtocolError('command packet: id 0x%02x, expected 0x%02x' % (v[0], COMMAND_ID))
    return Command(request=v[1], settings=v[2], left=v[3], right=v[4], leds=v[5],
                   rgb=tuple(v[6:18]), sound=v[18])


def stop_command():
    """The stop packet sent on shutdown (as Webots' client, Wrapper.cpp stopActuators): no
    stream, wheels at zero, LEDs off, sound stopped. The firmware keeps the last speed for ever
    otherwise (reference section 3.5)."""
    return Command(request=0, sound=SOUND_STOP)


@dataclass
class Sensors:
    """The 104-byte sensor payload (reference section 1.5), raw firmware units."""
    accel: Tuple[int, int, int] = (0, 0, 0)         # raw, 1 g ~ 800
    acc_magnitude: float = 0.0
    orientation_deg: float = 0.0                    # 0-360
    inclination_deg: float = 0.0                    # 0-90
    gyro: Tuple[int, int, int] = (0, 0, 0)          # raw, +-32768 = +-250 deg/s
    magnetometer_ut: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    temperature_c: int = 0
    proximity: Tuple[int, ...] = (0,) * 8           # calibrated, 0-4095
    ambient: Tuple[int, ...] = (0,) * 8             # 0-4095, 4095 = dark
    tof_mm: int = 0
    microphone: Tuple[int, int, int, int] = (0, 0, 0, 0)
    steps_left: int = 0                             # int16, wraps at +-32768
    steps_right: int = 0
    battery_raw: int = 0                            # ADC; V = raw / 819.2
    sd_ok: int = 0
    rc5: Tuple[int, int, int] = (0, 0, 0)           # check/toggle, address, data
    selector: int = 0                               # 0-15
    ground_proximity: Tuple[int, int, int] = (0, 0, 0)
    ground_ambient: Tuple[int, int, int] = (0, 0, 0)
    button: int = 0
    reserved: int = 0

    @property
    def battery_volts(self):
        """[V] from the raw ADC value (ADC 4096, divider 330/(220+330), Vref 3.0 V; DRV 59-66)."""
        return self.battery_raw / 819.2


_GROUPS = [('accel', 3), ('acc_magnitude', 1), ('orientation_deg', 1), ('inclination_deg', 1),
           ('gyro', 3), ('magnetometer_ut', 3), ('temperature_c', 1), ('proximity', 8),
           ('ambient', 8), ('tof_mm', 1), ('microphone', 4), ('steps_left', 1),
           ('steps_right', 1), ('battery_raw', 1), ('sd_ok', 1), ('rc5', 3), ('selector', 1),
           ('ground_proximity', 3), ('ground_ambient', 3), ('button', 1), ('reserved', 1)]
assert [g for g, _ in _GROUPS] == [f.name for f in fields(Sensors)]


def encode_sensors(s):
    """The 104-byte payload of ``s`` (the emulator's side)."""
    flat = []
    for name, n in _GROUPS:
        v = getattr(s, name)
        flat.extend(v if n > 1 else [v])
    return _SENSORS.pack(*flat)


def decode_sensors(payload):
    """The Sensors in a 104-byte payload; ProtocolError on a wrong length or a value the
    firmware cannot send (selector > 15, button or micro-SD flag not 0/1, proximity or ambient
    over 4095, a non-finite float): how a misaligned or corrupted stream is caught."""
    payload = bytes(payload)
    if len(payload) != SENSOR_LEN:
        raise ProtocolError('sensor packet: %d bytes, expected %d' % (len(payload), SENSOR_LEN))
    values, kw, i = _SENSORS.unpack(payload), {}, 0
    for name, n in _GROUPS:
        kw[name] = tuple(values[i:i + n]) if n > 1 else values[i]
        i += n
    s = Sensors(**kw)
    problems = []
    if s.selector > 15:
        problems.append('selector %d > 15' % s.selector)
    if s.button > 1 or s.sd_ok > 1:
        problems.append('button/micro-SD flags %d/%d not 0 or 1' % (s.button, s.sd_ok))
    if max(s.proximity + s.ambient) > 4095:
        problems.append('proximity or ambient over 4095')
    if not all(math.isfinite(f) for f in (s.acc_magnitude, s.orientation_deg, s.inclination_deg)
               + s.magnetometer_ut):
        problems.append('a non-finite float')
    if problems:
        raise ProtocolError('sensor packet: implausible: %s' % '; '.join(problems))
    return s


def decode_image(payload):
    """The 160x120 RGB565 image (high byte first, DRV 494-506) as a (120, 160, 3) uint8 RGB
    array, the way GCtronic's driver expands it (R = b0 & 0xF8, G = (b0 & 7) << 5 | (b1 &
    0xE0) >> 3, B = (b1 & 0x1F) << 3)."""
    import numpy as np
    payload = bytes(payload)
    if len(payload) != IMAGE_LEN:
        raise ProtocolError('image packet: %d bytes, expected %d' % (len(payload), IMAGE_LEN))
    b = np.frombuffer(payload, np.uint8).reshape(IMAGE_HEIGHT, IMAGE_WIDTH, 2)
    b0, b1 = b[..., 0], b[..., 1]
    return np.stack([b0 & 0xF8, ((b0 & 0x07) << 5) | ((b1 & 0xE0) >> 3), (b1 & 0x1F) << 3],
                    axis=-1).astype(np.uint8)


def encode_image(rgb):
    """RGB565 bytes (high byte first) of a (120, 160, 3) uint8 image (the emulator's side)."""
    import numpy as np
    rgb = np.asarray(rgb, np.uint16)
    if rgb.shape != (IMAGE_HEIGHT, IMAGE_WIDTH, 3):
        raise ProtocolError('image: shape %s, expected (%d, %d, 3)'
                            % (rgb.shape, IMAGE_HEIGHT, IMAGE_WIDTH))
    word = ((rgb[..., 0] & 0xF8) << 8) | ((rgb[..., 1] & 0xFC) << 3) | (rgb[..., 2] >> 3)
    return word.astype('>u2').tobytes()


@dataclass
class Packet:
    """One reply: ``kind`` IMAGE, SENSORS or EMPTY; ``value`` the decoded payload (Sensors, the
    raw image bytes (decode_image when wanted), or None)."""
    kind: int
    value: object = None


@dataclass
class PacketReader:
    """Splits the robot's reply stream into packets. Fed any chunks of bytes (TCP), returns the
    complete packets. A byte that is no header, an image header when no image was requested
    (``images`` False) or a sensor payload that cannot be real are counted in ``errors`` and
    skipped one byte at a time, so that the reader finds the next packet again."""
    images: bool = False
    errors: int = 0
    packets: int = 0
    last_error: str = ''
    _buf: bytearray = field(default_factory=bytearray, repr=False)

    def feed(self, data):
        self._buf.extend(data)
        out: List[Packet] = []
        buf, i = self._buf, 0
        while i < len(buf):
            kind = buf[i]
            n = PAYLOAD_LEN.get(kind)
            if n is None or (kind == IMAGE and not self.images):
                self._error('unexpected header byte 0x%02x' % kind)
                i += 1
                continue
            if len(buf) - i - 1 < n:
                break                                   # wait for the rest
            payload = bytes(buf[i + 1:i + 1 + n])
            if kind == SENSORS:
                try:
                    value = decode_sensors(payload)
                except ProtocolError as e:
                    self._error(str(e))
                    i += 1
                    continue
            else:
                value = payload if kind == IMAGE else None
            out.append(Packet(kind, value))
            self.packets += 1
            i += 1 + n
        del buf[:i]
        return out

    def pending(self):
        """Bytes held waiting for the rest of a packet."""
        return len(self._buf)

    def _error(self, text):
        self.errors += 1
        self.last_error = text
