"""epuck2_driver.driver_core: the e-puck2 driver without sockets or ROS (link state, commands,
watchdog, stop packet, stream, status). Packets are read back with protocol.decode_command."""
import math

import pytest

from epuck2_driver import protocol as p
from epuck2_driver.driver_core import ERROR, OK, DriverCore, ImageReading, RateMeter, Reading
from epuck2_driver.protocol import decode_command
from epuck2_driver.wheels import WheelGeometry

GEOMETRY = WheelGeometry(0.0205, 0.053)
PER_STEP = 2 * math.pi * 0.0205 / 1000         # [m] rim travel per motor step
WHERE = '192.168.1.12:1000'
EMPTY = bytes([p.EMPTY])                        # the reply to a request of nothing


def core(**kw):
    kw.setdefault('where', WHERE)
    return DriverCore(GEOMETRY, **kw)


def linked(**kw):
    """A core whose robot has answered on a connection made at t = 10 (wall 1000)."""
    c = core(**kw)
    c.connected(10.0, 1000.0)
    c.feed(10.0, 1000.0, EMPTY)
    return c


def sensor_bytes(left=0, right=0):
    return bytes([p.SENSORS]) + p.encode_sensors(p.Sensors(steps_left=left, steps_right=right))


def values(c, now=10.0):
    return dict(c.status(now)[2])


# -- RateMeter ------------------------------------------------------------------------------
def test_rate_meter_counts_the_events_of_the_last_window():
    r = RateMeter(1.0)
    assert r.rate(0.0) == 0.0
    for k in range(8):
        r.add(0.125 * k)                       # 0 .. 0.875
    assert r.rate(0.875) == 8.0
    assert r.rate(1.0) == 8.0                  # 0.0 is exactly one window old: kept
    assert r.rate(1.25) == 6.0                 # 0.25 .. 0.875
    assert r.rate(5.0) == 0.0


def test_rate_meter_forgets_events_after_time_went_back():
    r = RateMeter(1.0)
    for k in range(4):
        r.add(10.0 + 0.25 * k)
    assert r.rate(1.0) == 0.0                  # a new simulation: the old events are future


# -- the first packet ----------------------------------------------------------------------
def test_connected_returns_a_command_that_requests_the_sensors():
    data = core().connected(10.0, 1000.0)
    assert len(data) == p.COMMAND_LEN == 21 and data[0] == 0x80
    cmd = decode_command(data)
    assert (cmd.request, cmd.settings, cmd.left, cmd.right, cmd.leds, cmd.sound) == \
        (p.REQUEST_SENSORS, 0, 0, 0, 0, 0)
    assert cmd.rgb == (0,) * 12


def test_connected_with_images_requests_the_camera_too():
    cmd = decode_command(core(images=True).connected(10.0, 1000.0))
    assert cmd.request == p.REQUEST_SENSORS | p.REQUEST_IMAGE == 3


def test_calibrate_ir_is_set_on_the_first_packet_only():
    c = core(calibrate_ir=True)
    assert decode_command(c.connected(10.0, 1000.0)).settings == p.SETTING_CALIBRATE_IR == 1
    packet, _ = c.command(10.1, 0.02, 0.0)
    assert decode_command(packet).settings == 0
    assert decode_command(c.leds([1, 0, 0, 0, 0, 0])[0]).settings == 0
    assert decode_command(c.check(20.0)).settings == 0     # the watchdog's packet


def test_without_calibrate_ir_no_setting_is_sent():
    assert decode_command(core().connected(10.0, 1000.0)).settings == 0


def test_the_first_packet_carries_the_speeds_in_force():
    c = core()
    c.command(5.0, 0.0, 0.0)
    c.leds([1, 1, 0, 0, 0, 0])
    cmd = decode_command(c.connected(5.1, 1000.0))
    assert (cmd.request, cmd.left, cmd.right, cmd.leds) == (p.REQUEST_SENSORS, 0, 0, 0b11)


# -- link and status ------------------------------------------------------------------------
def test_not_connected_yet_is_an_error():
    level, message, _ = core().status(10.0)
    assert (level, message) == (ERROR, 'no link to %s: not connected yet' % WHERE)


def test_the_link_is_up_only_once_the_robot_answered():
    c = core()
    c.connected(10.0, 1000.0)
    level, message, vals = c.status(10.0)
    assert level == ERROR == 2 and dict(vals)['link'] == 'down'
    assert message == "no link to %s: connected, waiting for the robot's first reply" % WHERE
    assert c.feed(10.1, 1000.1, b'') == []
    assert c.status(10.1)[0] == ERROR          # no bytes: still down
    c.feed(10.2, 1000.2, EMPTY)
    level, message, vals = c.status(10.2)
    assert (level, message, dict(vals)['link']) == (OK, 'link up to %s' % WHERE, 'up')
    assert OK == 0


def test_bytes_without_a_connection_bring_no_link():
    c = core()
    c.feed(10.0, 1000.0, EMPTY)
    assert c.status(10.0)[0] == ERROR and not c.link


def test_disconnected_takes_the_link_down_with_the_reason():
    c = linked()
    c.disconnected('connection reset by peer')
    level, message, vals = c.status(11.0)
    assert (level, message) == (ERROR, 'no link to %s: connection reset by peer' % WHERE)
    assert dict(vals)['link'] == 'down'


def test_a_reconnection_waits_for_the_first_reply_again():
    c = linked()
    c.disconnected('timeout')
    c.connected(12.0, 1002.0)
    assert c.status(12.0)[0] == ERROR
    c.feed(12.1, 1002.1, EMPTY)
    assert c.status(12.1)[0] == OK
    assert values(c, 12.1)['connects'] == '2'


def test_status_values_have_every_key_in_order():
    keys = [k for k, _ in core().status(10.0)[2]]
    assert keys == ['link', 'address', 'sensor_rate_hz', 'cmd_rate_hz', 'stream_errors',
                    'last_stream_error', 'connects', 'commands', 'refused', 'watchdog_stops',
                    'sensors', 'images', 'empty']
    v = values(core())
    assert (v['link'], v['address'], v['sensor_rate_hz'], v['cmd_rate_hz'],
            v['stream_errors'], v['last_stream_error']) == ('down', WHERE, '0.0', '0.0', '0', '')
    assert all(v[k] == '0' for k in ('connects', 'commands', 'refused', 'watchdog_stops',
                                     'sensors', 'images', 'empty'))


def test_status_counts_and_rates():
    c = linked()
    for k in range(5):
        c.command(10.0 + 0.125 * k, 0.01, 0.0)
        c.feed(10.0 + 0.125 * k, 1000.0, sensor_bytes(10 * k, 10 * k))
    v = values(c, 10.5)
    assert (v['connects'], v['commands'], v['sensors'], v['empty']) == ('1', '5', '5', '1')
    assert (v['sensor_rate_hz'], v['cmd_rate_hz']) == ('5.0', '5.0')
    assert values(c, 20.0)['sensor_rate_hz'] == '0.0'


# -- commands ---------------------------------------------------------------------------------
@pytest.mark.parametrize('v, w', [(0.014, 0.0), (0.02, 0.3), (-0.03, -0.5), (0.0, 0.07)])
def test_commands_are_dithered_integers_whose_mean_is_exact(v, w):
    c = linked()
    n = 200
    exact = GEOMETRY.wheel_speeds(v, w)
    sums = [0, 0]
    for k in range(n):
        packet, warning = c.command(10.0 + 0.01 * k, v, w)
        cmd = decode_command(packet)
        assert warning is None and cmd.request == p.REQUEST_SENSORS
        for i, s in enumerate((cmd.left, cmd.right)):
            assert isinstance(s, int) and abs(s - exact[i]) < 1.0
            sums[i] += s
    assert sums[0] / n == pytest.approx(exact[0], abs=0.02)
    assert sums[1] / n == pytest.approx(exact[1], abs=0.02)
    assert values(c)['commands'] == str(n)


def test_the_lab_speed_is_not_a_plain_rounding():
    """0.014 m/s is 108.69 steps/s: plain rounding would send 109 every time."""
    c = linked()
    sent = [decode_command(c.command(10.0 + 0.01 * k, 0.014, 0.0)[0]).left for k in range(100)]
    assert set(sent) == {108, 109} and sent.count(108) == pytest.approx(31, abs=1)


def test_the_wheel_speeds_are_physically_correct():
    c = linked()
    cmd = decode_command(c.command(10.0, 1000 * PER_STEP, 0.0)[0])  # one turn per second
    assert (cmd.left, cmd.right) == (1000, 1000)
    cmd = decode_command(linked().command(10.0, 0.0, 1000 * PER_STEP / 0.053)[0])
    assert (cmd.left, cmd.right) == (-500, 500)


def test_saturation_keeps_the_curvature():
    c = linked()
    v, w = 1.0, 2.0                             # far beyond the 1100 steps/s clamp
    n, left = 200, 0
    for k in range(n):
        cmd = decode_command(c.command(10.0 + 0.01 * k, v, w)[0])
        assert cmd.right == 1100                # the faster wheel at the clamp
        left += cmd.left
    mean_left = left / n
    assert mean_left == pytest.approx(1100 * (v - 0.5 * w * 0.053) / (v + 0.5 * w * 0.053),
                                      abs=0.02)
    vs, ws = GEOMETRY.twist_from_steps(mean_left, 1100)
    assert ws / vs == pytest.approx(w / v, rel=1e-4)


def test_saturation_backwards_and_on_the_spot():
    c = linked()
    cmd = decode_command(c.command(10.0, -5.0, 0.0)[0])
    assert (cmd.left, cmd.right) == (-1100, -1100)
    cmd = decode_command(c.command(10.1, 0.0, -50.0)[0])
    assert (cmd.left, cmd.right) == (1100, -1100)


@pytest.mark.parametrize('v, w', [(math.nan, 0.0), (0.0, math.nan), (math.inf, 0.0),
                                  (0.0, -math.inf), (1e308, 1e308)])
def test_a_non_finite_command_stops_the_wheels_and_is_refused(v, w):
    c = linked()
    moving = decode_command(c.command(10.0, 0.05, 0.1)[0])
    assert moving.left != 0 and moving.right != 0
    packet, warning = c.command(10.1, v, w)
    cmd = decode_command(packet)
    assert (cmd.left, cmd.right, cmd.request) == (0, 0, p.REQUEST_SENSORS)
    assert 'refused' in warning and 'wheels stopped' in warning
    vals = values(c)
    assert (vals['refused'], vals['commands']) == ('1', '1')
    assert c.check(20.0) is None                # already stopped: no watchdog stop either


def test_after_a_refused_command_the_dither_starts_afresh():
    c = linked()
    c.command(10.0, 0.014, 0.0)                 # leaves a carry of -0.31 steps/s
    c.command(10.1, math.nan, 0.0)
    assert c.dither.carry == [0.0, 0.0]
    cmd = decode_command(c.command(10.2, 0.014, 0.0)[0])
    assert cmd.left == round(GEOMETRY.wheel_speeds(0.014, 0.0)[0]) == 109


# -- the watchdog -----------------------------------------------------------------------------
def test_no_watchdog_stop_while_commands_are_fresh():
    c = linked()
    for k in range(50):
        t = 10.0 + 0.1 * k
        c.command(t, 0.05, 0.0)
        assert c.check(t + 0.45) is None
    assert values(c)['watchdog_stops'] == '0'


def test_the_watchdog_stops_the_wheels_once_after_cmd_timeout():
    c = linked(cmd_timeout=0.5)
    c.command(10.0, 0.05, 0.2)
    assert c.check(10.25) is None
    assert c.check(10.5) is None                # exactly the timeout: still fresh
    packet = c.check(10.5001)
    cmd = decode_command(packet)
    assert (cmd.left, cmd.right, cmd.request) == (0, 0, p.REQUEST_SENSORS)
    assert c.check(10.6) is None and c.check(100.0) is None      # once
    assert values(c)['watchdog_stops'] == '1'
    c.command(101.0, 0.05, 0.0)                 # a new command moves the wheels again
    assert c.check(101.4) is None
    assert decode_command(c.check(101.6)).left == 0
    assert values(c)['watchdog_stops'] == '2'


def test_the_watchdog_is_silent_when_the_wheels_are_already_at_zero():
    c = linked()
    c.command(10.0, 0.0, 0.0)
    assert c.check(11.0) is None and c.check(1000.0) is None
    assert core().check(1000.0) is None         # never commanded
    assert values(c)['watchdog_stops'] == '0'


def test_the_watchdog_uses_its_own_timeout():
    c = linked(cmd_timeout=2.0)
    c.command(10.0, 0.05, 0.0)
    assert c.check(11.9) is None
    assert c.check(12.1) is not None


def test_time_going_backwards_does_not_fire_the_watchdog():
    c = linked()
    c.command(100.0, 0.05, 0.0)
    assert c.check(1.0) is None                 # a new simulation: t went back
    assert c.check(99.0) is None
    assert c.check(100.4) is None
    assert c.check(100.6) is not None


def test_the_watchdog_resets_the_dither():
    c = linked()
    c.command(10.0, 0.014, 0.0)
    c.check(11.0)
    assert c.dither.carry == [0.0, 0.0]


# -- LEDs -----------------------------------------------------------------------------------
def test_leds_take_exactly_six_values_as_bits():
    c = linked()
    packet, error = c.leds([1, 0, 1, 0, 0, 1])
    assert error is None and decode_command(packet).leds == 0b100101
    packet, error = c.leds([0, 0, 0, 0, 1.0, 0])        # non-zero = on
    assert decode_command(packet).leds == 0b010000
    assert decode_command(c.command(10.0, 0.0, 0.0)[0]).leds == 0b010000   # kept


@pytest.mark.parametrize('data', [[1] * 5, [1] * 7, []])
def test_leds_of_the_wrong_length_are_refused_naming_six(data):
    c = linked()
    c.leds([1, 1, 0, 0, 0, 0])
    packet, error = c.leds(data)
    assert packet is None
    assert error.startswith('cmd_led: %d values, expected 6 ' % len(data))
    assert decode_command(c.command(10.0, 0.0, 0.0)[0]).leds == 0b11       # unchanged


def test_rgb_leds_take_twelve_values_0_to_100():
    c = linked()
    rgb = [0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 5]
    packet, error = c.rgb_leds(rgb)
    assert error is None and decode_command(packet).rgb == tuple(rgb)
    assert decode_command(c.command(10.0, 0.0, 0.0)[0]).rgb == tuple(rgb)  # kept


@pytest.mark.parametrize('data', [[101] + [0] * 11, [0] * 11, [0] * 13, [-1] + [0] * 11])
def test_rgb_leds_out_of_range_or_of_the_wrong_length_are_refused(data):
    c = linked()
    packet, error = c.rgb_leds(data)
    assert packet is None
    assert error.startswith('rgb_leds: ') and 'expected 12 values in [0, 100]' in error
    assert c.cmd.rgb == (0,) * 12


# -- the stop packet ------------------------------------------------------------------------
def test_the_stop_packet_ends_the_stream_the_wheels_and_the_sound():
    c = linked()
    c.command(10.0, 0.05, 0.3)
    c.leds([1] * 6)
    cmd = decode_command(c.stop_packet())
    assert (cmd.request, cmd.settings, cmd.left, cmd.right, cmd.leds, cmd.sound) == \
        (0, 0, 0, 0, 0, 0x20)
    assert cmd.rgb == (0,) * 12
    assert c.check(10.6) is None and c.check(100.0) is None
    assert values(c)['watchdog_stops'] == '0'


# -- stalled --------------------------------------------------------------------------------
def test_never_stalled_without_a_connection():
    c = core()
    assert not c.stalled(100.0, 5000.0)
    c.feed(10.0, 1000.0, EMPTY)                 # bytes without a connection
    assert not c.stalled(100.0, 5000.0)
    c = linked()
    c.disconnected('closed')
    assert not c.stalled(100.0, 5000.0)


def test_stalled_when_ros_and_wall_time_both_pass_link_timeout():
    c = core(link_timeout=1.0)
    c.connected(10.0, 1000.0)                   # silence counts from the connection on
    assert not c.stalled(11.0, 1001.0)          # exactly the timeout: not yet
    assert c.stalled(11.01, 1001.01)


def test_not_stalled_while_simulated_time_is_held():
    c = linked(link_timeout=1.0)
    assert not c.stalled(10.5, 1100.0)          # wall passes, ROS time does not
    assert not c.stalled(20.0, 1000.5)          # ROS time passes, wall does not
    assert c.stalled(20.0, 1100.0)


def test_bytes_restart_the_stall_count():
    c = linked(link_timeout=1.0)
    c.feed(15.0, 1005.0, sensor_bytes())
    assert not c.stalled(15.9, 1005.9)
    assert c.stalled(16.1, 1006.1)
    c.feed(16.2, 1006.2, b'')                   # nothing received is no sign of life
    assert c.stalled(16.2, 1006.2)


# -- the robot's stream ---------------------------------------------------------------------
def test_a_sensor_packet_gives_a_reading():
    c = linked()
    out = c.feed(10.5, 1000.5, sensor_bytes(7, -3))
    assert len(out) == 1 and isinstance(out[0], Reading)
    r = out[0]
    assert r.t == 10.5 and (r.sensors.steps_left, r.sensors.steps_right) == (7, -3)
    assert r.odom == (0.0, 0.0, 0.0, 0.0, 0.0)  # the first counters are the origin


def test_odometry_advances_with_the_step_counters():
    c = linked()
    c.feed(10.0, 1000.0, sensor_bytes(0, 0))
    (r,) = c.feed(11.0, 1001.0, sensor_bytes(1000, 1000))     # one wheel turn, in 1 s
    x, y, th, v, w = r.odom
    assert x == pytest.approx(2 * math.pi * 0.0205, abs=1e-12)
    assert (y, th, w) == (0.0, 0.0, 0.0)
    assert v == pytest.approx(2 * math.pi * 0.0205 / 1.0)
    (r,) = c.feed(11.5, 1001.5, sensor_bytes(500, 1500))       # a turn on the spot
    x2, y2, th2, v2, w2 = r.odom
    assert (x2, y2) == pytest.approx((x, 0.0), abs=1e-12) and v2 == pytest.approx(0.0)
    assert th2 == pytest.approx(1000 * PER_STEP / 0.053) == pytest.approx(2.4302, abs=1e-4)
    assert w2 == pytest.approx(1000 * PER_STEP / 0.053 / 0.5)


def test_odometry_across_the_int16_wrap_of_the_counters():
    c = linked()
    c.feed(10.0, 1000.0, sensor_bytes(32000, 32000))
    (r,) = c.feed(11.0, 1001.0, sensor_bytes(32000 + 1000 - 65536, 32000 + 1000 - 65536))
    assert r.odom[0] == pytest.approx(1000 * PER_STEP)


def test_a_packet_split_across_reads_is_joined():
    c = linked()
    data = sensor_bytes(1, 2) + EMPTY + sensor_bytes(3, 4)
    assert c.feed(10.0, 1000.0, data[:50]) == []
    out = c.feed(10.1, 1000.1, data[50:])
    assert [type(x) for x in out] == [Reading, Reading]
    assert [x.sensors.steps_right for x in out] == [2, 4]
    v = values(c, 10.1)
    assert (v['sensors'], v['empty'], v['stream_errors']) == ('2', '2', '0')


def test_garbage_bytes_are_counted_as_stream_errors():
    c = linked()
    out = c.feed(10.0, 1000.0, b'\xff\x00' + sensor_bytes(5, 5))
    assert [x.sensors.steps_left for x in out] == [5]        # found again after the garbage
    v = values(c)
    assert v['stream_errors'] == '2' and v['last_stream_error'] == 'unexpected header byte 0x00'
    c.disconnected('reset')
    c.connected(11.0, 1001.0)
    assert values(c, 11.0)['stream_errors'] == '2'           # kept across reconnections


def test_an_image_packet_only_when_images_were_requested():
    image = bytes([p.IMAGE]) + bytes(p.IMAGE_LEN)
    c = linked(images=True)
    out = c.feed(10.0, 1000.0, image + sensor_bytes())
    assert [type(x) for x in out] == [ImageReading, Reading]
    assert out[0].t == 10.0 and out[0].rgb565 == bytes(p.IMAGE_LEN)
    assert values(c)['images'] == '1'
    c = linked()                                             # images not requested
    c.feed(10.0, 1000.0, bytes([p.IMAGE]))
    assert values(c)['stream_errors'] == '1' and values(c)['images'] == '0'
