"""Benchmarks (``make bench``): prints one table. Figures are measured in this run, on this
machine; compare ratios within one run, not across machines.

Rows:
  sim alone: real-time factor with 4 / 16 / 64 moving robots (speedup 0 = as fast as possible,
      ground truth at 30 Hz, one subscriber per ground-truth topic in a separate process,
      localization none, watchdog off so one command keeps each robot moving);
  physics step: wall time of World.step (pure module) per step;
  speedup: achieved against requested real-time factor, 4 robots (simulated time of the first
      and last /sim/stats of the window, each against its arrival time);
  controller update: FormationController.step (pure module), follower with 3 robot obstacles;
  pose -> cmd_vel latency through ROS (median, p99), 4 and 32 controllers, speedup 1;
  Ctrl-C: wall time from SIGINT to roslaunch's exit, team.launch robots:=6 (roslaunch escalates
      to SIGTERM after 15 s; tests/ros/test_shutdown.py checks the stop is clean);
  S4 run: real-time factor of the whole 4-robot S4 run (run_scenario, as fast as possible);
  rospy: CPU per message delivery (ping-pong) and the real-time factor it bounds an S4 team to;
  team sizes: the same for 4, 8 and 16 robots (a generated wedge, 60 s), and the cost per robot
      per simulated second against 4 robots (``--team``: these rows alone);
  S4 failure cases (thesis section 4.3): detection latency (last heartbeat of the killed robot
      to the first role table without it) and re-formation time (every follower within 5 cm of
      its slot for 5 s) per event, both in simulated time, from each case's report.json.
  bags/: each recorded bag's size and all of them (issue 13: at most 5 MB each, 20 MB in all),
      and the replay of the S4 bag through the controller cores (formation_sim.replay):
      simulated seconds of the 4-robot team replayed per wall second, reading excluded;
  the e-puck2 driver: benchmarks/driver.py (latency, rates for 4 and 8 robots, watchdog,
      reconnection, E4 in hil against ideal mode).
  the overhead localization: benchmarks/localization.py (ROS-free): accuracy of ours (floor-plane
      method) against the apriltag_ros / ar_track_alvar baseline (one PnP solution, yaw from
      Euler angles) on the same rendered frames, per corner source, and detection speed.
      ``--localization``: these rows alone (with ``--quick``: fewer frames); then through ROS
      (benchmarks/localization_node.py): image stamp -> TF of the node, and E4 in camera mode
      against ideal mode (not with ``--quick``).
"""
import contextlib
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', 'tests'))
from harness import RosEnv  # noqa: E402
from driver import bench_driver  # noqa: E402
from runs import scenario_rtf, team_scenario  # noqa: E402
from rospy_cost import ping_pong  # noqa: E402
from localization_node import bench_e4_camera, bench_stamp_to_tf  # noqa: E402

ROWS = []


OUT = os.path.join(HERE, '..', 'out', 'bench', 'results.json')
HEADER = '  %-44s %14s %-5s %-16s %-4s %s' % ('metric', 'value', 'unit', 'goal', 'met',
                                             'conditions')


def row(what, value, unit, conditions, goal='', met=None):
    """One row of the table. ``met``: True / False against ``goal``, None when the metric has no
    goal or was not counted (its run failed: said in ``conditions``)."""
    ROWS.append(dict(metric=what, value=value, unit=unit, goal=goal, met=met,
                     conditions=conditions))
    print('  %-44s %14s %-5s %-16s %-4s %s' % (what, value, unit, goal,
                                               {True: 'yes', False: 'NO', None: '-'}[met],
                                               conditions), flush=True)


def write_results():
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, 'w') as f:
        json.dump({'cores': os.cpu_count(), 'rows': ROWS}, f, indent=1)
    met = [r for r in ROWS if r['met'] is not None]
    print('%d rows, %d with a goal: %d met, %d NOT met; %s' % (
        len(ROWS), len(met), sum(r['met'] for r in met), sum(not r['met'] for r in met),
        os.path.relpath(OUT)))


def bench_pure():
    from formation_control.formation_controller import FormationController
    from formation_control.limit_cycle import Obstacle
    from formation_control.posture import LeaderState
    from formation_control.profiles import get_profile
    from formation_control.scenario import load
    from formation_sim.world import World
    p = get_profile('generic')
    for n in (4, 16, 64):
        w = World(['r%d' % i for i in range(n)], p, [(i * 0.5, 0, 0) for i in range(n)])
        for i in range(n):
            w.set_command('r%d' % i, 0.2, 0.1)
        steps = 3000
        t0 = time.perf_counter()
        for _ in range(steps):
            w.step()
        row('physics step, %d robots' % n, '%.1f' % ((time.perf_counter() - t0) / steps * 1e6),
            'us', 'World.step, pure module')
    scn = load('s4_nominal')
    c = FormationController(p, scn.make_trajectory(), scn.slots, scn.controller)
    ref = scn.make_trajectory().sample(10.0)
    leader = LeaderState(ref.x, ref.y, ref.theta, ref.v, ref.w, 0.0, 0.0)
    obs = [Obstacle('robot%d' % i, 10 + i, 10, p.radius, 'robot') for i in range(3)]
    pose = scn.initial_pose('robot1')
    n = 5000
    t0 = time.perf_counter()
    for k in range(n):
        c.step(10.0 + k * 1e-3, pose, 1, leader, 10.0, obs)
    row('controller update (follower)', '%.1f' % ((time.perf_counter() - t0) / n * 1e6), 'us',
        'FormationController.step, 3 robot obstacles')


BAGS = os.path.join(HERE, '..', 'bags')


def bench_bags():
    from formation_sim import replay
    from formation_sim.bagcheck import load_scenario
    from formation_sim.bagio import topics
    names = sorted(f for f in os.listdir(BAGS) if f.endswith('.bag'))
    mb = {f: os.path.getsize(os.path.join(BAGS, f)) / 2 ** 20 for f in names}
    for f in names:
        row('bag size, bags/%s' % f, '%.2f' % mb[f], 'MB', 'bz2, --bag-topics minimal',
            '<= 5', mb[f] <= 5.0)
    row('bag size, bags/ in all', '%.2f' % sum(mb.values()), 'MB', '%d bags' % len(names),
        '<= 20', sum(mb.values()) <= 20.0)
    path = os.path.join(BAGS, 's4_leader_failure.bag')
    scn = load_scenario(path, topics(path))
    rec = replay.load(path, scn.robots)
    t0 = time.perf_counter()
    ticks = sum(len(life) for r in scn.robots for life in replay.replay_controller(rec, scn, r))
    wall = time.perf_counter() - t0
    row('replay, S4 bag through the controller cores', '%.1fx' % (scn.duration / wall), '',
        '%d ticks of %d robots, %g s simulated in %.1f s' % (
            ticks, len(scn.robots), scn.duration, wall))


SUBSCRIBER = r'''
import sys, rospy
from nav_msgs.msg import Odometry
rospy.init_node('bench_sub')
n = int(sys.argv[1])
subs = [rospy.Subscriber('/r%d/ground_truth' % i, Odometry, lambda m: None, queue_size=10)
        for i in range(n)]
rospy.spin()
'''

DRIVER = r'''
import sys, time, rospy
from geometry_msgs.msg import Twist
rospy.init_node('bench_drv')
n = int(sys.argv[1])
pubs = [rospy.Publisher('/r%d/mobile_base/cmd_vel' % i, Twist, queue_size=1, latch=True)
        for i in range(n)]
m = Twist(); m.linear.x = 0.1; m.angular.z = 0.05
for p in pubs:
    p.publish(m)
rospy.spin()
'''


def sim_rtf(env, n, speedup, measure=8.0, extra=()):
    from formation_sim.msg import SimStats
    import rospy
    names = ' '.join('r%d' % i for i in range(n))
    procs = [env.start([sys.executable, '-c', SUBSCRIBER, str(n)], 'sub%d' % n),
             env.start([sys.executable, '-c', DRIVER, str(n)], 'drv%d' % n)]
    time.sleep(2.0)
    procs.append(env.start(['rosrun', 'formation_sim', 'sim', '_robots:=' + names,
                            '_speedup:=%g' % speedup, '_localization:=none',
                            '_watchdog:=false', '_ground_truth_rate:=30', '_clock_period:=0.02']
                           + list(extra), 'sim%d' % n))
    got = []
    sub = rospy.Subscriber('/sim/stats', SimStats, lambda m: got.append((time.monotonic(), m)))
    deadline = time.monotonic() + 60
    while (not got or got[-1][1].sim_time < 1.0) and time.monotonic() < deadline:
        time.sleep(0.1)
    start = len(got) - 1
    time.sleep(measure)
    sub.unregister()
    for p in reversed(procs):
        p.stop()
    return stats_rate(got[start:])


def stats_rate(samples):
    """Simulated seconds per wall second between the first and the last of ``samples`` [(arrival
    wall time, SimStats)]. /sim/stats comes once a wall second: each sim_time is paired with its
    own arrival, not with the instant it is read (a reading up to 1 s stale at the end of 6 s
    made speedup 1 read anywhere from 0.84x to 1.01x while /clock kept real time exactly)."""
    (w0, m0), (w1, m1) = samples[0], samples[-1]
    return (m1.sim_time - m0.sim_time) / (w1 - w0) if w1 > w0 else float('nan')


def latency(env, n):
    """Median and p99 [ms] from a pose's arrival to the controller's command's arrival, both
    seen by this process."""
    import rospy
    from geometry_msgs.msg import PoseStamped, Twist
    scn = os.path.join(HERE, '..', 'catkin_ws', 'src', 'formation_control', 'scenarios',
                       's4_nominal.yaml')
    procs = [env.launch('team.launch', 'team%d' % n, scenario=scn, robots=n, speedup=1)]
    last_pose = {}
    lat = []

    def on_pose(m, r):
        last_pose[r] = time.perf_counter()

    def on_cmd(m, r):
        if r in last_pose:
            lat.append(time.perf_counter() - last_pose.pop(r))
    subs = []
    for i in range(n):
        r = 'robot%d' % i
        subs.append(rospy.Subscriber('/%s/pose' % r, PoseStamped, on_pose, r, tcp_nodelay=True))
        subs.append(rospy.Subscriber('/%s/mobile_base/cmd_vel' % r, Twist, on_cmd, r,
                                     tcp_nodelay=True))
    deadline = time.monotonic() + 120
    while len(lat) < 200 and time.monotonic() < deadline:
        time.sleep(0.2)
    lat.clear()
    time.sleep(8.0)
    for s in subs:
        s.unregister()
    for p in procs:
        p.stop()
    lat.sort()
    if not lat:
        return float('nan'), float('nan')
    return 1e3 * statistics.median(lat), 1e3 * lat[min(len(lat) - 1, int(0.99 * len(lat)))]


def shutdown_time(env, n):
    """Wall seconds from SIGINT (Ctrl-C) to roslaunch's exit, a running team of ``n`` robots."""
    import rosgraph
    from formation_sim.msg import SimStats
    import rospy
    nodes = {'/sim', '/team/bringup', '/team/role_manager'} | {
        '/robot%d/controller' % i for i in range(n)}
    got = []
    sub = rospy.Subscriber('/sim/stats', SimStats, lambda m: got.append(m.sim_time))
    proc = env.launch('team.launch', 'stop%d' % n, robots=n)
    master = rosgraph.Master('/bench')

    def registered():
        pubs, subs, srvs = master.getSystemState()
        return {node for _, names in pubs + subs + srvs for node in names}
    deadline = time.monotonic() + 120
    while (not nodes <= registered() or not got or got[-1] < 2.0) and \
            time.monotonic() < deadline:
        time.sleep(0.2)
    sub.unregister()
    t0 = time.monotonic()
    os.killpg(proc.popen.pid, signal.SIGINT)
    try:
        proc.popen.wait(60)
        took = time.monotonic() - t0
    except subprocess.TimeoutExpired:
        took = float('nan')
    clean = 'escalating' not in proc.output()
    proc.stop()
    return took, clean


@contextlib.contextmanager
def bench_master():
    """A master on a free port for the ROS rows, this process a node of it; shut down after."""
    env = RosEnv(tempfile.mkdtemp(prefix='fc_bench_'), 'bench')
    env.start_master()
    os.environ.update({k: env.env[k] for k in ('ROS_MASTER_URI', 'ROS_HOME', 'ROS_LOG_DIR',
                                                'ROS_IP')})
    import rospy
    rospy.init_node('bench', disable_signals=True)
    try:
        yield env
    finally:
        env.shutdown()


def bench_ros():
    with bench_master() as env:
        for n in (4, 16, 64):
            row('sim alone RTF, %d moving robots' % n, '%.1fx' % sim_rtf(env, n, 0), '',
                'speedup 0 (max), GT 30 Hz, 1 subscriber/topic')
        for s in (1, 5, 20, 50):
            got = sim_rtf(env, 4, s, measure=6.0)
            row('speedup requested %g, 4 robots' % s, '%.2fx' % got, '',
                'achieved/requested = %.2f; sim alone' % (got / s), '>= 0.95 x requested',
                got / s >= 0.95)
        for n in (4, 32):
            med, p99 = latency(env, n)
            row('pose -> cmd_vel latency, %d robots' % n, '%.2f / %.2f' % (med, p99), 'ms',
                'median / p99, team.launch speedup 1')
        took, clean = shutdown_time(env, 6)
        row('Ctrl-C to roslaunch exit, 6 robots', '%.1f' % took, 's',
            'SIGINT to roslaunch, team.launch robots:=6; %s' % (
                'no escalation' if clean else 'roslaunch ESCALATED to SIGTERM/SIGKILL'),
            '< 15, no escalation', bool(took < 15.0 and clean))
        bench_driver(env, row, quick='--quick' in sys.argv)
        bench_stamp_to_tf(env, row)
        bench_rospy_ceiling(env)


# Messages delivered per tick of the S4 team (4 robots, ideal localization, the runner's
# recorder; README "Speed"): /team/poses to 4 controllers and the role manager (5), each pose,
# TF and ground truth to the recorder (4 + 1 + 4), /clock at 50 Hz to 7 nodes (10.5), the driver
# status at 10 Hz to controllers and recorder (2.7), heartbeats to the role manager, recorder
# and runner (12), the leader state (4), commands to the simulator and recorder (8), the
# controller states (4), the role manager's report (1.5).
S4_DELIVERIES_PER_TICK = 57
TICKS_PER_S = 30


def bench_rospy_ceiling(env):
    """The cost of one rospy delivery (benchmarks/rospy_cost.py) and the real-time factor that
    bounds an S4 team of rospy nodes on this machine's cores, nothing else computed."""
    wall, cpu = ping_pong(env.env)
    row('rospy delivery, small message', '%.0f / %.0f' % (cpu * 1e6, wall * 1e6), 'us',
        'CPU of both processes / wall per delivery, ping-pong of std_msgs/Header')
    per_s = S4_DELIVERIES_PER_TICK * TICKS_PER_S * cpu
    row('rospy ceiling of the S4 team', '%.1fx' % (os.cpu_count() / per_s), '',
        '%d deliveries per tick x %d ticks/s x %.0f us on %d cores, no computation' % (
            S4_DELIVERIES_PER_TICK, TICKS_PER_S, cpu * 1e6, os.cpu_count()))


def bench_s4():
    out = tempfile.mkdtemp(prefix='fc_bench_s4_')
    res = subprocess.run(['rosrun', 'formation_sim', 'run_scenario', 's4_nominal', '--out', out,
                          '--quiet', '--no-plots'], check=False, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, 'report.json')) as f:
        rep = json.load(f)
    passed = res.returncode == 0
    row('S4 4-robot run RTF', '%.1fx' % rep['real_time_factor'], '',
        '%g s simulated in %.0f s wall, speedup 0%s' % (
            rep['duration_s'], rep['wall_time_s'], '' if passed else '; run FAILED: not counted'),
        '>= 20x', rep['real_time_factor'] >= 20.0 if passed else None)


TEAM_GOALS = {4: 20.0, 8: 10.0, 16: 5.0}   # issue 10: real-time factor of the whole team


def bench_team_sizes():
    """The whole team (simulator, controllers, role manager, recorder) through the runner for
    4, 8 and 16 robots (a wedge on a circle, 60 s simulated, as fast as possible): real-time
    factor against the goals, and the wall cost per robot per simulated second against 4
    robots (linear growth of the whole: a ratio of at most 1)."""
    cost = {}
    for n, goal in TEAM_GOALS.items():
        rtf, passed = scenario_rtf(team_scenario(n))
        cost[n] = 1.0 / (rtf * n)
        row('team of %d robots RTF' % n, '%.1fx' % rtf, '', 'runner, 60 s simulated, wedge; '
            'speedup 0%s' % ('' if passed else '; run FAILED: not counted'), '>= %gx' % goal,
            rtf >= goal if passed else None)
        if n > 4:
            row('cost per robot-second, %d vs 4 robots' % n, '%.2f' % (cost[n] / cost[4]), 'x',
                '%.2f / %.2f ms wall per robot per simulated s' % (1e3 * cost[n], 1e3 * cost[4]),
                '<= 1 (linear)', cost[n] / cost[4] <= 1.0)


S4_CASES = ['s4_leader_failure', 's4_fail_role1', 's4_fail_role2', 's4_fail_role3',
            's4_fail_2_1_0']


def bench_s4_failures():
    for name in S4_CASES:
        out = tempfile.mkdtemp(prefix='fc_bench_%s_' % name)
        res = subprocess.run(['rosrun', 'formation_sim', 'run_scenario', name, '--out', out,
                              '--quiet', '--no-plots'], check=False, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, 'report.json')) as f:
            rep = json.load(f)
        counted = res.returncode == 0
        note = '' if counted else '; run FAILED: not counted'
        for event, latency in rep['detection_latency_s'].items():
            row('%s: detection, %s' % (name, event), '%.2f' % latency if latency else 'never',
                's', 'failure_timeout 0.15 s, heartbeats 30 Hz' + note, '<= 0.3',
                (latency is not None and latency <= 0.3) if counted else None)
        for event, t in rep['reformation_time_s'].items():
            alone = name == 's4_fail_2_1_0' and event.endswith('at 340')
            kill = event.startswith('kill') and not alone
            row('%s: re-formed, %s' % (name, event), '%.1f' % t if t is not None else
                ('n/a' if alone else 'never'), 's',
                ('robot3 alone: nothing to re-form' if alone else
                 'after a failure' if kill else 'rejoin from where it stopped') + note,
                '<= 15' if kill else '', (t is not None and t <= 15.0) if kill and counted
                else None)


def bench_driver_only():
    with bench_master() as env:
        bench_driver(env, row, quick='--quick' in sys.argv)


def bench_localization_rows():
    """The overhead localization's rows (ROS-free), computed in a child process
    (benchmarks/localization.py --rows-json): pupil-apriltags' libapriltag segfaulted once in a
    60-frame run (NOTES.md of overhead_localization), which must not take this table down. If
    the child dies, it runs again without the AprilTag library, and a row says so."""
    out = tempfile.mktemp(prefix='fc_bench_loc_', suffix='.json')
    cmd = [sys.executable, os.path.join(HERE, 'localization.py'), '--rows-json', out] + (
        ['--quick'] if '--quick' in sys.argv else [])
    for attempt in (cmd, cmd + ['--no-apriltag-lib']):
        res = subprocess.run(attempt, check=False, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
        if res.returncode == 0 and os.path.exists(out):
            with open(out) as f:
                for r in json.load(f):
                    row(**r)
            os.unlink(out)
            return
        tail = (res.stdout or '').strip().splitlines()[-1:] or ['no output']
        row('overhead localization', 'failed', '', 'exit %d%s: %s' % (
            res.returncode, ' (without the AprilTag library)' if attempt is not cmd else
            '; again without the AprilTag library', tail[0]))


def main():
    print('Benchmarks on %d cores (%s)' % (os.cpu_count(), ' '.join(os.uname()[2:3])))
    print(HEADER)
    try:
        if '--localization' in sys.argv:    # the localization's rows alone
            bench_localization_rows()
            with bench_master() as env:
                bench_stamp_to_tf(env, row)
            if '--quick' not in sys.argv:
                bench_e4_camera(row)
            return
        if '--team' in sys.argv:             # the team-size rows alone
            with bench_master() as env:
                bench_rospy_ceiling(env)
            bench_s4()
            bench_team_sizes()
            return
        bench_pure()
        bench_bags()
        if '--driver' in sys.argv:          # the driver's rows alone
            bench_driver_only()
            return
        bench_localization_rows()
        bench_ros()
        if '--quick' not in sys.argv:
            bench_s4()
            bench_team_sizes()
            bench_s4_failures()
            bench_e4_camera(row)
    finally:
        write_results()


if __name__ == '__main__':
    main()
