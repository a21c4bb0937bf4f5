"""epuck2_driver.protocol against the e-puck2 Wi-Fi protocol reference
(/work/shared/reference/epuck2_wifi_protocol.md, sections 1.3-1.5 and 2).

Expected bytes are built by hand with struct at the offsets the reference documents, never with
the module's own encoders."""
import random
import struct

import numpy as np
import pytest

from epuck2_driver.protocol import (Command, PacketReader, ProtocolError, decode_command,
                                    decode_image, decode_sensors, encode_command, encode_image,
                                    stop_command)

# ---------------------------------------------------------------------------------------------
# Reference section 1.5: the 104-byte sensor payload, offsets after the header, little-endian.
SENSOR_TABLE = {                      # name: (offset, struct format)
    'accel': (0, '<3h'),
    'acc_magnitude': (6, '<f'),
    'orientation': (10, '<f'),
    'inclination': (14, '<f'),
    'gyro': (18, '<3h'),
    'magnetometer': (24, '<3f'),
    'temperature': (36, '<B'),
    'proximity': (37, '<8H'),
    'ambient': (53, '<8H'),
    'tof': (69, '<H'),
    'microphone': (71, '<4H'),
    'steps_left': (79, '<h'),
    'steps_right': (81, '<h'),
    'battery': (83, '<H'),
    'sd': (85, '<B'),
    'rc5': (86, '<3B'),
    'selector': (89, '<B'),
    'ground_proximity': (90, '<3H'),
    'ground_ambient': (96, '<3H'),
    'button': (102, '<B'),
    'reserved': (103, '<B'),
}

# distinctive, plausible values (floats exactly representable in float32)
SENSOR_VALUES = {
    'accel': (-12, 34, 801),
    'acc_magnitude': (812.5,),
    'orientation': (123.25,),
    'inclination': (45.5,),
    'gyro': (-300, 7, 32000),
    'magnetometer': (20.5, -3.25, -40.0),
    'temperature': (27,),
    'proximity': (0, 10, 200, 4095, 5, 6, 70, 800),
    'ambient': (4095, 4000, 3900, 100, 0, 1234, 2345, 3456),
    'tof': (1987,),
    'microphone': (1, 2, 3, 4095),
    'steps_left': (-12345,),
    'steps_right': (-1,),
    'battery': (3195,),
    'sd': (1,),
    'rc5': (1, 5, 42),
    'selector': (15,),
    'ground_proximity': (1023, 500, 0),
    'ground_ambient': (0, 1, 1022),
    'button': (1,),
    'reserved': (0xAB,),
}


def sensor_payload(**overrides):
    """104 bytes packed field by field at the reference's offsets."""
    buf = bytearray(104)
    values = dict(SENSOR_VALUES, **overrides)
    for name, (offset, fmt) in SENSOR_TABLE.items():
        struct.pack_into(fmt, buf, offset, *values[name])
    return bytes(buf)


def zero_payload(**overrides):
    """104 bytes, all zero except the given fields (no byte looks like a reply header)."""
    buf = bytearray(104)
    for name, value in overrides.items():
        offset, fmt = SENSOR_TABLE[name]
        struct.pack_into(fmt, buf, offset, *value)
    return bytes(buf)


def test_the_reference_sensor_table_covers_104_bytes_without_overlap():
    """Self-check of the table above: the fields of section 1.5 tile bytes 0-103 exactly."""
    covered = []
    for offset, fmt in SENSOR_TABLE.values():
        covered.extend(range(offset, offset + struct.calcsize(fmt)))
    assert sorted(covered) == list(range(104))


# ---------------------------------------------------------------------------------------------
# Section 1.3: the 21-byte command packet.

def test_encode_command_byte_by_byte():
    """Byte 0 id 0x80, 1 request, 2 settings, 3-4 / 5-6 int16 LE motors, 7 LEDs, 8-19 RGB of
    LED2, 4, 6, 8, 20 sound."""
    rgb = (1, 2, 3, 10, 20, 30, 40, 50, 60, 97, 99, 100)
    data = encode_command(Command(request=3, settings=5, left=-1000, right=1100,
                                  leds=0b101001, rgb=rgb, sound=0x10))
    assert isinstance(data, bytes) and len(data) == 21
    assert data[0] == 0x80
    assert data[1] == 3
    assert data[2] == 5
    # -1000 = 0xFC18 two's complement, low byte first
    assert data[3:5] == b'\x18\xfc'
    assert data[5:7] == b'\x4c\x04'                     # 1100 = 0x044C
    assert data[7] == 0b101001                          # LED1, LED7, front LED
    assert tuple(data[8:20]) == rgb
    assert data[20] == 0x10


@pytest.mark.parametrize('left,right', [(0, 0), (1, -1), (-32768, 32767), (256, -256),
                                        (-1100, -1100)])
def test_encode_command_motors_int16_little_endian(left, right):
    """Bytes 3-4 and 5-6: int16, two's complement, little-endian."""
    data = encode_command(Command(left=left, right=right))
    assert data[3:5] == bytes([left & 0xFF, (left >> 8) & 0xFF])
    assert data[5:7] == bytes([right & 0xFF, (right >> 8) & 0xFF])
    assert struct.unpack_from('<hh', data, 3) == (left, right)


@pytest.mark.parametrize('bit', range(6))
def test_encode_command_each_led_bit(bit):
    """Byte 7: bit0 LED1, bit1 LED3, bit2 LED5, bit3 LED7, bit4 body, bit5 front."""
    data = encode_command(Command(leds=1 << bit))
    assert data[7] == 1 << bit
    assert data[:7] == bytes([0x80, 2, 0, 0, 0, 0, 0])
    assert data[8:] == bytes(13)


def test_encode_command_rgb_positions():
    """Bytes 8-10 LED2 R, G, B; 11-13 LED4; 14-16 LED6; 17-19 LED8."""
    for i in range(12):
        rgb = [0] * 12
        rgb[i] = 100
        data = encode_command(Command(rgb=tuple(rgb)))
        assert data[8 + i] == 100
        assert sum(data[8:20]) == 100


def test_encode_command_default_is_sensors_only_no_motion():
    """The GCtronic default request is 2 (sensors only)."""
    expected = struct.pack('<BBBhhB12BB', 0x80, 2, 0, 0, 0, 0, *([0] * 12), 0)
    assert encode_command(Command()) == expected


@pytest.mark.parametrize('kwargs', [
    dict(request=4), dict(request=-1), dict(settings=8), dict(settings=-1),
    dict(left=32768), dict(left=-32769), dict(right=40000), dict(right=-40000),
    dict(leds=64), dict(leds=-1), dict(sound=0x40), dict(sound=-1),
    dict(rgb=(101,) + (0,) * 11), dict(rgb=(0,) * 11 + (-1,)), dict(rgb=(0,) * 11),
    dict(rgb=(0,) * 13), dict(left=1.5), dict(right='10'), dict(request=None),
])
def test_encode_command_out_of_range_raises(kwargs):
    """Fields outside their byte/int16 range (and RGB outside 0-100) are not a valid packet."""
    with pytest.raises(ProtocolError):
        encode_command(Command(**kwargs))


def test_protocol_error_is_a_value_error():
    assert issubclass(ProtocolError, ValueError)


def test_decode_command_of_hand_built_bytes():
    rgb = tuple(range(0, 100, 9))[:12]
    raw = struct.pack('<BBBhhB12BB', 0x80, 1, 4, -5, 300, 0x3F, *rgb, 0x21)
    cmd = decode_command(raw)
    assert (cmd.request, cmd.settings, cmd.left, cmd.right, cmd.leds, tuple(cmd.rgb),
            cmd.sound) == (1, 4, -5, 300, 0x3F, rgb, 0x21)


def test_decode_command_round_trip():
    rng = random.Random(1)
    for _ in range(200):
        cmd = Command(request=rng.randint(0, 3), settings=rng.randint(0, 7),
                      left=rng.randint(-32768, 32767), right=rng.randint(-32768, 32767),
                      leds=rng.randint(0, 63), rgb=tuple(rng.randint(0, 100) for _ in range(12)),
                      sound=rng.randint(0, 0x3F))
        back = decode_command(encode_command(cmd))
        assert back == cmd


@pytest.mark.parametrize('raw', [b'', bytes([0x80]) + bytes(19), bytes([0x80]) + bytes(21),
                                 bytes([0x81]) + bytes(20), bytes(21), bytes([0x02]) + bytes(20)])
def test_decode_command_wrong_length_or_id_raises(raw):
    with pytest.raises(ProtocolError):
        decode_command(raw)


def test_stop_command():
    """Webots' stop packet (section 3.5): request 0, speeds 0, sound byte 0x20 (stop sound)."""
    cmd = stop_command()
    data = encode_command(cmd)
    assert data == struct.pack('<BBBhhB12BB', 0x80, 0, 0, 0, 0, 0, *([0] * 12), 0x20)
    assert (cmd.request, cmd.left, cmd.right, cmd.sound) == (0, 0, 0, 0x20)


# ---------------------------------------------------------------------------------------------
# Section 1.5: the sensor payload.

def test_decode_sensors_every_field_at_its_offset():
    s = decode_sensors(sensor_payload())
    v = SENSOR_VALUES
    assert tuple(s.accel) == v['accel']
    assert s.acc_magnitude == 812.5
    assert s.orientation_deg == 123.25
    assert s.inclination_deg == 45.5
    assert tuple(s.gyro) == v['gyro']
    assert tuple(s.magnetometer_ut) == v['magnetometer']
    assert s.temperature_c == 27
    assert tuple(s.proximity) == v['proximity']
    assert tuple(s.ambient) == v['ambient']
    assert s.tof_mm == 1987
    assert tuple(s.microphone) == v['microphone']
    assert s.steps_left == -12345
    assert s.steps_right == -1
    assert s.battery_raw == 3195
    assert s.sd_ok == 1
    assert tuple(s.rc5) == v['rc5']
    assert s.selector == 15
    assert tuple(s.ground_proximity) == v['ground_proximity']
    assert tuple(s.ground_ambient) == v['ground_ambient']
    assert s.button == 1
    assert s.reserved == 0xAB


# table names that differ from the Sensors attribute names
ATTR = {'orientation': 'orientation_deg', 'inclination': 'inclination_deg',
        'magnetometer': 'magnetometer_ut', 'temperature': 'temperature_c', 'tof': 'tof_mm',
        'battery': 'battery_raw', 'sd': 'sd_ok'}


@pytest.mark.parametrize('name', sorted(SENSOR_TABLE))
def test_decode_sensors_each_field_alone(name):
    """One field set, all others zero: the value shows up in that field only (offset check)."""
    s = decode_sensors(zero_payload(**{name: SENSOR_VALUES[name]}))
    attr = ATTR.get(name, name)
    got = getattr(s, attr)
    got = tuple(got) if isinstance(got, (tuple, list)) else (got,)
    assert got == SENSOR_VALUES[name]
    zero = decode_sensors(bytes(104))
    for other in SENSOR_TABLE:
        a = ATTR.get(other, other)
        if a != attr:
            assert getattr(s, a) == getattr(zero, a), other


def test_step_counters_are_signed_int16():
    """Offsets 79-80 and 81-82: int16, they wrap at +-32768."""
    s = decode_sensors(sensor_payload(steps_left=(-32768,), steps_right=(32767,)))
    assert (s.steps_left, s.steps_right) == (-32768, 32767)
    raw = bytearray(sensor_payload())
    raw[79:83] = b'\xff\xff\x00\x80'
    s = decode_sensors(bytes(raw))
    assert (s.steps_left, s.steps_right) == (-1, -32768)


@pytest.mark.parametrize('raw', [0, 819, 3195, 3440, 4095])
def test_battery_volts(raw):
    """Section 2: V = raw / 819.2."""
    s = decode_sensors(sensor_payload(battery=(raw,)))
    assert s.battery_volts == pytest.approx(raw / 819.2)


def test_battery_volts_of_a_full_battery():
    """4.2 V (100 %) is raw 3440.6."""
    s = decode_sensors(sensor_payload(battery=(3441,)))
    assert s.battery_volts == pytest.approx(4.2, abs=1e-3)


@pytest.mark.parametrize('overrides', [
    dict(selector=(16,)), dict(selector=(255,)), dict(button=(2,)), dict(sd=(2,)),
    dict(acc_magnitude=(float('nan'),)), dict(orientation=(float('inf'),)),
    dict(inclination=(float('-inf'),)), dict(magnetometer=(0.0, float('nan'), 0.0)),
    dict(proximity=(0, 0, 0, 0, 0, 0, 0, 5000)), dict(proximity=(4096,) + (0,) * 7),
    dict(ambient=(0,) * 3 + (5000,) + (0,) * 4),
])
def test_decode_sensors_implausible_payload_raises(overrides):
    """Values the firmware cannot send: selector 0-15, button and SD flags 0/1, proximity and
    ambient 0-4095, finite IEEE-754 floats."""
    with pytest.raises(ProtocolError):
        decode_sensors(sensor_payload(**overrides))


@pytest.mark.parametrize('n', [0, 103, 105, 38400])
def test_decode_sensors_wrong_length_raises(n):
    with pytest.raises(ProtocolError):
        decode_sensors(bytes(n))


# ---------------------------------------------------------------------------------------------
# Section 1.4: the image packet, 160x120 RGB565, high byte first.

def _pixel_offset(row, col):
    return 2 * (row * 160 + col)


def test_decode_image_hand_made_pixels():
    """R = b0 & 0xF8; G = (b0 & 0x07) << 5 | (b1 & 0xE0) >> 3; B = (b1 & 0x1F) << 3."""
    buf = bytearray(38400)
    pixels = {(0, 0): (0xF8, 0x00, (248, 0, 0)),         # pure red
              (0, 1): (0x07, 0xE0, (0, 252, 0)),         # pure green
              (0, 2): (0x00, 0x1F, (0, 0, 248)),         # pure blue
              (5, 7): (0x12, 0x34, (0x10, 68, 160)),     # mixed
              (119, 159): (0xFF, 0xFF, (248, 252, 248))}  # white, last pixel
    for (row, col), (b0, b1, _) in pixels.items():
        buf[_pixel_offset(row, col)] = b0
        buf[_pixel_offset(row, col) + 1] = b1
    img = decode_image(bytes(buf))
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    for (row, col), (_, _, rgb) in pixels.items():
        assert tuple(int(c) for c in img[row, col]) == rgb
    assert int(img[1, 0].sum()) == 0 and int(img[0, 3].sum()) == 0


def test_encode_image_is_high_byte_first():
    rgb = np.zeros((120, 160, 3), np.uint8)
    rgb[0, 0] = (248, 0, 0)
    rgb[0, 1] = (0, 0, 248)
    rgb[2, 3] = (0x10, 68, 160)
    data = encode_image(rgb)
    assert len(data) == 38400
    assert data[0:2] == b'\xf8\x00'
    assert data[2:4] == b'\x00\x1f'
    assert data[_pixel_offset(2, 3):_pixel_offset(2, 3) + 2] == b'\x12\x34'


def test_image_round_trip_on_565_quantised_values():
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, (120, 160, 3), dtype=np.uint8)
    rgb[..., 0] &= 0xF8
    rgb[..., 1] &= 0xFC
    rgb[..., 2] &= 0xF8
    back = decode_image(encode_image(rgb))
    assert np.array_equal(back, rgb)


def test_image_wrong_size_raises():
    with pytest.raises(ProtocolError):
        decode_image(bytes(38399))
    with pytest.raises(ProtocolError):
        encode_image(np.zeros((160, 120, 3), np.uint8))


# ---------------------------------------------------------------------------------------------
# PacketReader: the robot -> PC stream (section 1.4: header 0x01 image, 0x02 sensors, 0x03 empty).

S1 = b'\x02' + sensor_payload(selector=(15,), steps_left=(100,))
S2 = b'\x02' + sensor_payload(selector=(14,), steps_left=(-200,))
S3 = b'\x02' + sensor_payload(selector=(0,), steps_left=(32767,))
EMPTY = b'\x03'


def _summary(packets):
    """(kind, selector, steps_left) per packet, for comparison."""
    return [(pk.kind, None) if pk.kind != 2 else (pk.kind, (pk.value.selector,
                                                            pk.value.steps_left))
            for pk in packets]


STREAM = S1 + EMPTY + S2 + EMPTY + EMPTY + S3
EXPECTED = [(2, (15, 100)), (3, None), (2, (14, -200)), (3, None), (3, None), (2, (0, 32767))]


def test_reader_whole_stream():
    r = PacketReader()
    packets = r.feed(STREAM)
    assert _summary(packets) == EXPECTED
    assert all(pk.value is None for pk in packets if pk.kind == 3)
    assert r.errors == 0 and r.pending() == 0 and r.packets == 6


def test_reader_split_at_every_byte_boundary():
    for k in range(len(STREAM) + 1):
        r = PacketReader()
        packets = r.feed(STREAM[:k]) + r.feed(STREAM[k:])
        assert _summary(packets) == EXPECTED, k
        assert r.errors == 0 and r.pending() == 0


def test_reader_three_way_splits_and_byte_by_byte():
    rng = random.Random(3)
    for _ in range(100):
        a, b = sorted(rng.randrange(len(STREAM) + 1) for _ in range(2))
        r = PacketReader()
        packets = r.feed(STREAM[:a]) + r.feed(STREAM[a:b]) + r.feed(STREAM[b:])
        assert _summary(packets) == EXPECTED
    r = PacketReader()
    packets = []
    for i in range(len(STREAM)):
        packets += r.feed(STREAM[i:i + 1])
    assert _summary(packets) == EXPECTED and r.errors == 0


def test_reader_garbage_prefix_is_counted_and_skipped():
    garbage = b'\x00\xff\x7f\x80\x10\x04'
    r = PacketReader()
    packets = r.feed(garbage + S1 + EMPTY)
    assert _summary(packets) == [(2, (15, 100)), (3, None)]
    assert r.errors == len(garbage)
    assert r.last_error
    assert _summary(r.feed(S2)) == [(2, (14, -200))]
    assert r.errors == len(garbage)


def test_reader_image_header_when_no_image_requested_is_an_error():
    r = PacketReader(images=False)
    packets = r.feed(b'\x01' + S1)
    assert _summary(packets) == [(2, (15, 100))]
    assert r.errors == 1


def test_reader_image_when_requested():
    """Request bit 0: the image (0x01 + 38400 bytes) comes before the sensors."""
    img = bytes(range(256)) * 150
    r = PacketReader(images=True)
    packets = r.feed(b'\x01' + img[:1000]) + r.feed(img[1000:] + S1)
    assert [pk.kind for pk in packets] == [1, 2]
    assert packets[0].value == img
    assert r.errors == 0


def test_reader_truncated_packet_is_held_until_the_rest_arrives():
    r = PacketReader()
    assert r.feed(EMPTY + S1[:50]) and r.pending() == 50
    assert r.errors == 0
    assert r.feed(S1[50:104]) == [] and r.pending() == 104
    packets = r.feed(S1[104:] + S2[:1])
    assert _summary(packets) == [(2, (15, 100))]
    assert r.pending() == 1
    assert _summary(r.feed(S2[1:])) == [(2, (14, -200))]
    assert r.pending() == 0 and r.errors == 0


@pytest.mark.parametrize('bad', [dict(selector=(16,)), dict(button=(7,)),
                                 dict(acc_magnitude=(float('nan'),)),
                                 dict(proximity=(5000,) + (0,) * 7)])
def test_reader_corrupted_sensor_payload_is_counted_and_reader_recovers(bad):
    # payload zero except the corrupt field: no byte inside it looks like a header, so the
    # only packet to come out is the valid one that follows
    corrupt = b'\x02' + zero_payload(**bad)
    assert not set(corrupt[1:]) & {1, 2, 3}
    r = PacketReader()
    packets = r.feed(corrupt + S2)
    assert r.errors >= 1
    assert _summary(packets) == [(2, (14, -200))]
    assert r.pending() == 0
    assert _summary(r.feed(EMPTY + S3)) == [(3, None), (2, (0, 32767))]


def test_reader_huge_random_garbage_never_raises():
    rng = random.Random(7)
    data = bytes(rng.getrandbits(8) for _ in range(200_000))
    for images in (False, True):
        r = PacketReader(images=images)
        i = 0
        while i < len(data):
            n = rng.randint(1, 5000)
            for pk in r.feed(data[i:i + n]):
                assert pk.kind in (1, 2, 3)
            i += n
        assert r.errors > 0
        assert r.pending() <= 1 + 38400
