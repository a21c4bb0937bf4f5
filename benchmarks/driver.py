"""The e-puck2 driver's benchmark rows (``make bench``; issue "e-puck2 Wi-Fi driver"): the driver
node against emulators over loopback TCP, wall time (no simulator), and the E4 run in hil against
ideal mode. Called from benchmarks/run.py with its ``row`` and ``RosEnv``.

Rows:
  cmd_vel -> packet latency: from publishing a Twist in this process (synchronous publisher) to
      the command's arrival at an emulator in this process (median, p99), commands at 50 Hz;
  sustained rates: 4 and 8 robots, one driver each, against ``rosrun epuck2_driver emulator``
      (paced like the firmware, 50 Hz), commands at 50 Hz per robot: the slowest robot's sensor
      and command rates (the drivers' driver/status), and the sensor packets' lag growth
      (odom arrival rate in this process over the first and second half of the window);
  watchdog: wall time from the last cmd_vel to the emulator's wheels at zero (cmd_timeout 0.5 s);
  reconnection: wall time from an emulator's return to the driver's first command to it;
  E4 in hil: the real-time factor of e4_leader_failure in hil against ideal mode, in one run.
"""
import statistics
import threading
import time
import warnings

from runs import ratio_row, scenario_rtf

GEOMETRY = ['_wheel_radius:=0.0205', '_axle:=0.053']
# queue_size=None is rospy's synchronous publisher, on purpose (rospy warns as if it were unset)
warnings.filterwarnings('ignore', 'The publisher should be created with an explicit')


def driver(env, robot, port, name, extra=()):
    return env.start(['rosrun', 'epuck2_driver', 'epuck2_driver', '__ns:=/' + robot,
                      '_epuck2_address:=127.0.0.1', '_port:=%d' % port] + GEOMETRY + list(extra),
                     name)


class Arrivals:
    """An in-process emulator that notes when each command arrives (perf_counter)."""

    def __init__(self, port=0):
        from epuck2_driver.emulator import EmulatorServer
        self.times, self.speeds = [], []
        self.lock = threading.Lock()
        self.server = EmulatorServer(port, '127.0.0.1', on_command=self.on_command)
        self.server.start_paced()

    def on_command(self, left, right):
        with self.lock:
            self.times.append(time.perf_counter())
            self.speeds.append((left, right))

    def close(self):
        self.server.close()


def wait(predicate, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.005)
    return False


def percentile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))] if values else float('nan')


def median_max_row(row, what, took, conditions, bound):
    """A row of durations [s]: median / max of ``took``, the goal max <= ``bound``; not met when
    nothing was measured."""
    median = statistics.median(took) if took else float('nan')
    worst = max(took) if took else float('nan')
    row(what, '%.3f / %.3f' % (median, worst), 's',
        'median / max of %d, %s' % (len(took), conditions), 'max <= %g' % bound, worst <= bound)


def bench_latency(env, row):
    import rospy
    from geometry_msgs.msg import Twist
    emu = Arrivals()
    p = driver(env, 'lat0', emu.server.port, 'drv_latency')
    # synchronous (queue_size=None): the bytes are on the socket when publish returns, so the
    # figure is the transport and the driver, not a queued publisher's thread hand-off
    pub = rospy.Publisher('/lat0/mobile_base/cmd_vel', Twist, queue_size=None, tcp_nodelay=True)
    wait(lambda: pub.get_num_connections() > 0 and emu.server.connected, 30)
    time.sleep(0.5)
    lat = []
    for k in range(600):
        with emu.lock:
            n = len(emu.times)
        t0 = time.perf_counter()
        pub.publish(Twist(linear=type(Twist().linear)(0.01 + 1e-4 * (k % 50), 0, 0)))
        if wait(lambda: len(emu.times) > n, 0.5):
            lat.append(emu.times[n] - t0)
        time.sleep(0.02)
    pub.unregister()
    p.stop()
    emu.close()
    med, p99 = 1e3 * statistics.median(lat), 1e3 * percentile(lat, 0.99)
    row('driver: cmd_vel -> packet latency', '%.2f / %.2f' % (med, p99), 'ms',
        'median / p99, loopback, synchronous publisher, %d commands at 50 Hz' % len(lat),
        '<= 0.5 / 2', med <= 0.5 and p99 <= 2.0)


def bench_rates(env, row, n, window=10.0):
    import rospy
    from diagnostic_msgs.msg import DiagnosticStatus
    from geometry_msgs.msg import Twist
    from nav_msgs.msg import Odometry
    from formation_sim.processes import free_port
    base = free_port()
    emu = env.start(['rosrun', 'epuck2_driver', 'emulator', '--host', '127.0.0.1', '--port',
                     str(base), '--robots', str(n)], 'emu%d' % n)
    time.sleep(1.0)
    robots = ['rate%d' % i for i in range(n)]
    procs = [driver(env, r, base + i, 'drv_rate%d_%d' % (n, i)) for i, r in enumerate(robots)]
    status, odom = {}, {r: [] for r in robots}
    subs = [rospy.Subscriber('/%s/driver/status' % r, DiagnosticStatus,
                             lambda m, r=r: status.__setitem__(r, m)) for r in robots]
    subs += [rospy.Subscriber('/%s/odom' % r, Odometry,
                              lambda m, r=r: odom[r].append(time.monotonic())) for r in robots]
    pubs = [rospy.Publisher('/%s/mobile_base/cmd_vel' % r, Twist, queue_size=1) for r in robots]
    wait(lambda: all(status.get(r) is not None and status[r].level == 0 for r in robots), 30)
    stop = threading.Event()

    def command():
        m = Twist()
        m.linear.x = 0.02
        while not stop.is_set():
            for pub in pubs:
                pub.publish(m)
            time.sleep(0.02)
    t = threading.Thread(target=command, daemon=True)
    t.start()
    time.sleep(2.0)
    t0 = time.monotonic()
    time.sleep(window)
    t1 = time.monotonic()
    values = {r: {v.key: v.value for v in status[r].values} for r in robots}
    stop.set()
    t.join()
    for s in subs:
        s.unregister()
    for p in pubs:
        p.unregister()
    half = (t0 + t1) / 2
    first = min(sum(t0 <= x < half for x in odom[r]) for r in robots) / (half - t0)
    second = min(sum(half <= x < t1 for x in odom[r]) for r in robots) / (t1 - half)
    sensor = min(float(v['sensor_rate_hz']) for v in values.values())
    cmd = min(float(v['cmd_rate_hz']) for v in values.values())
    for p in reversed(procs):
        p.stop()
    emu.stop()
    row('driver: %d robots, slowest sensor / cmd rate' % n, '%.1f / %.1f' % (sensor, cmd), 'Hz',
        'emulators paced at 50 Hz, commands 50 Hz', '>= 45 / 45', sensor >= 45 and cmd >= 45)
    row('driver: %d robots, odom rate 1st / 2nd half' % n, '%.1f / %.1f' % (first, second), 'Hz',
        'slowest robot, %g s window: no growing lag when equal' % window,
        '2nd >= 0.95 x 1st', first > 0 and second >= 0.95 * first)


def bench_watchdog(env, row, repeats=5):
    import rospy
    from geometry_msgs.msg import Twist
    emu = Arrivals()
    p = driver(env, 'wd0', emu.server.port, 'drv_watchdog')
    pub = rospy.Publisher('/wd0/mobile_base/cmd_vel', Twist, queue_size=1, tcp_nodelay=True)
    wait(lambda: pub.get_num_connections() > 0 and emu.server.connected, 30)
    took = []
    m = Twist()
    m.linear.x = 0.05
    for _ in range(repeats):
        for _ in range(10):
            last = time.perf_counter()
            pub.publish(m)
            time.sleep(0.05)
        wait(lambda: emu.server.firmware.left != 0, 2)
        if wait(lambda: emu.server.firmware.left == 0, 5):
            with emu.lock:
                zero = [t for t, s in zip(emu.times, emu.speeds) if s == (0, 0) and t > last]
            took.append(zero[0] - last)
    pub.unregister()
    p.stop()
    emu.close()
    median_max_row(row, 'driver: last cmd_vel -> wheels at zero', took, 'cmd_timeout 0.5 s', 0.55)


def bench_reconnect(env, row, repeats=5):
    from diagnostic_msgs.msg import DiagnosticStatus
    import rospy
    emu = Arrivals()
    port = emu.server.port
    status = []
    p = driver(env, 'rc0', port, 'drv_reconnect')
    sub = rospy.Subscriber('/rc0/driver/status', DiagnosticStatus, status.append)
    wait(lambda: emu.server.connected, 30)
    took = []
    for _ in range(repeats):
        emu.close()
        wait(lambda: status and status[-1].level == 2, 10)     # the driver saw the link down
        time.sleep(1.0)                                        # backoff at its longest
        t0 = time.perf_counter()
        emu = Arrivals(port)
        if wait(lambda: emu.times, 10):
            took.append(emu.times[0] - t0)
    sub.unregister()
    p.stop()
    emu.close()
    median_max_row(row, 'driver: emulator back -> first packet', took, 'backoff up to 0.5 s', 1.0)


def bench_e4_hil(row):
    counted, ratio, value, cond = ratio_row(
        row, ('hil', 'ideal'), scenario_rtf('e4_leader_failure', '--sim', 'hil'),
        scenario_rtf('e4_leader_failure'), 'one run each')
    row('E4 run RTF, hil / ideal', value, '', 'ratio %.2f, %s' % (ratio, cond), 'ratio >= 0.5',
        ratio >= 0.5 if counted else None)


def bench_driver(env, row, quick=False):
    import rospy
    # wall time, as on real robots (a team.launch run before leaves /use_sim_time set, and the
    # drivers started here would wait for a /clock that nobody publishes)
    rospy.set_param('/use_sim_time', False)
    bench_latency(env, row)
    for n in (4, 8):
        bench_rates(env, row, n)
    bench_watchdog(env, row)
    bench_reconnect(env, row)
    if not quick:
        bench_e4_hil(row)
