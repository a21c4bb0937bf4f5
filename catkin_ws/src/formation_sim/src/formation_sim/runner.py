"""Runs a scenario's processes (talks to ROS): its own ROS master on a free port, ``rosbag
record`` and ``launch/team.launch`` with simulated time held at 0; time resumes once every robot's
controller is up, and is paused around each event (``/sim/pause_at``) so process start-up and
``rosnode kill`` cost no simulated time.

The ROS client reads ROS_MASTER_URI when it connects, so the runner sets its own master's
address in the environment before its first call (``start_team``).

The runner judges nothing itself: a launched robot that the role manager does not take back
while time is paused is left to the scenario's checks (``joined_within``, ``roles``) once time
runs on. What it received beside the bag (``live``: the simulator's last SimStats, the killed
robots' last heartbeats) goes into the report (``report.Live``).
"""
import os
import subprocess
import threading
import time
import xmlrpc.client

import rosgraph
import rosnode
import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from std_msgs.msg import Float64, String
from std_srvs.srv import Empty

from formation_control import ros_node
from formation_control.launch_modes import localization_mode
from formation_control.msg import Heartbeat, RoleTable
from formation_control.paths import PACKAGE_DIR
from formation_sim.msg import SimStats, TruthBatch
from formation_sim.processes import free_port, interrupt_groups, stop_groups, wait_groups
from formation_sim import recording
from formation_sim.recording import BAG_COMPRESSION, BAG_TOPICS, SCENARIO_TOPIC, TRUTH_TOPIC
from formation_sim.report import Live
from formation_sim.srv import RobotFault

# The checkout: launch/ sits at its top, three levels above formation_control's package folder
# (catkin_ws/src/formation_control); the launch files are not installed.
REPO = os.path.normpath(os.path.join(PACKAGE_DIR, '..', '..', '..'))
TEAM_LAUNCH = os.path.join(REPO, 'launch', 'team.launch')
ROBOT_LAUNCH = os.path.join(REPO, 'launch', 'robot.launch')
JOIN_WAIT = 30.0     # [s of wall time] with time paused, for the role manager to take a robot back


def node_uri(node):
    """``node``'s XML-RPC address as the master holds it (any registration, parameter
    subscriptions included, which ``rosnode.get_node_names`` does not list), or None."""
    try:
        return rosgraph.Master('/scenario_runner').lookupNode(node)
    except rosgraph.MasterError:
        return None


def registered(node):
    """Whether the master still holds ``node``'s name (``node_uri``)."""
    return node_uri(node) is not None


def check_launch_files():
    """Raises RuntimeError naming the fix when launch/team.launch or launch/robot.launch is
    missing at the checkout's top (REPO)."""
    for path in (TEAM_LAUNCH, ROBOT_LAUNCH):
        if not os.path.isfile(path):
            raise RuntimeError(
                '%s not found: the launch files are read from the top of the checkout holding '
                'the formation_control package found by rospkg (%s). Fix: source the '
                'catkin_ws/devel/setup.bash of a source checkout (launch/ beside catkin_ws/; '
                'an install space has no launch/)' % (path, PACKAGE_DIR))


class Runner:
    """One run of scenario ``scn`` with its logs, ROS home and bag in folder ``out``."""

    def __init__(self, scn, out, speedup, clock_period, quiet, sim='true', bag_topics='all',
                 bag_compression='none', localization=''):
        if bag_topics not in BAG_TOPICS or bag_compression not in BAG_COMPRESSION:
            raise ValueError('bag_topics must be one of %s and bag_compression one of %s, got '
                             '%r, %r' % (sorted(BAG_TOPICS), BAG_COMPRESSION, bag_topics,
                                         bag_compression))
        self.scn, self.out, self.quiet, self.sim = scn, out, quiet, sim
        self.bag_topics, self.bag_compression = bag_topics, bag_compression
        self.localization = localization   # ideal | camera | '' (the scenario's)
        self.camera = localization_mode(localization, scn.localization) == 'camera'
        self.speedup, self.clock_period = speedup, clock_period
        self.procs = []
        self.env = dict(os.environ)
        port = free_port()
        self.env.update({'ROS_MASTER_URI': 'http://127.0.0.1:%d' % port, 'ROS_IP': '127.0.0.1',
                         'ROS_HOME': os.path.join(out, 'ros_home'),
                         'ROS_LOG_DIR': os.path.join(out, 'logs'), 'PYTHONUNBUFFERED': '1'})
        self.env.pop('ROS_HOSTNAME', None)
        self.port = port
        self.lock = threading.Lock()
        self.beats = {}            # robot -> last heartbeat (wall time, msg)
        self.stats = None          # newest SimStats
        self.truth_t = -1.0        # [s] the newest /sim/truth's stamp
        self.roles = None          # newest RoleTable
        self.heard = {}            # robot -> [stamp of its last heartbeat when it was killed]
        self.pause_pub = None

    # -- processes ------------------------------------------------------------------------
    def start(self, args, name):
        log = open(os.path.join(self.out, 'logs', name + '.log'), 'ab')
        p = subprocess.Popen(args, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, start_new_session=True, cwd=REPO)
        p.name = name
        self.procs.append(p)
        return p

    def shutdown(self, meanwhile=lambda: None):
        """Every process together, then the master (the others unregister from it as they
        stop); ``meanwhile`` is called once they have been asked to stop."""
        rest = [p for p in self.procs if p.name != 'master']
        interrupt_groups(rest)
        meanwhile()
        wait_groups(rest, 30)
        stop_groups([p for p in self.procs if p.name == 'master'], 30)
        self.procs = []

    def check_alive(self, what=None):
        """Raises RuntimeError when the master or the team has exited."""
        for p in self.procs:
            if p.poll() is not None and p.name in ('master', 'team'):
                raise RuntimeError('%s exited (code %s)%s; see %s' % (
                    p.name, p.returncode, ' while waiting for %s' % what if what else '',
                    os.path.join(self.out, 'logs', p.name + '.log')))

    # -- ROS side -------------------------------------------------------------------------
    def wait(self, pred, timeout, what):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if pred():
                return
            self.check_alive(what)
            time.sleep(0.05)
        raise RuntimeError('timed out after %.0f s waiting for %s' % (timeout, what))

    def on_beat(self, msg):
        with self.lock:
            old = self.beats.get(msg.robot)
            if old is None or msg.header.stamp >= old[1].header.stamp:   # (as the role
                self.beats[msg.robot] = (time.monotonic(), msg)        # manager: late = old)

    def on_stats(self, msg):
        self.stats = msg

    def on_truth(self, msg):
        self.truth_t = msg.header.stamp.to_sec()

    def on_roles(self, msg):
        self.roles = msg

    def hears_from(self, uri):
        """Whether our /team/heartbeat subscription still has a link from the node at ``uri``."""
        return uri is not None and uri in {c.endpoint_id for c in self.beat_sub.impl.connections}

    def commands_from(self, robot, uri):
        """Whether robot's command subscriber (the simulator, in hil its driver) still has a
        link from the node at ``uri``."""
        sub = '/sim' if self.sim == 'true' else '/%s/epuck2_driver' % robot
        return ('i', '/%s/mobile_base/cmd_vel' % robot, uri) in self.links(sub)

    def acting(self, robot, joined=False):
        """Whether robot is in the newest role table and its heartbeat acts on that epoch.
        A robot ``joined`` while time is held, with the ticks of /team/poses (ideal
        localization), takes the table up at the next tick (README "Tick order"): then being
        in it is enough."""
        t = self.roles
        if t is None or robot not in list(t.slots) + list(t.standby):
            return False
        with self.lock:
            beat = self.beats.get(robot)
        return beat is not None and (beat[1].epoch == t.epoch or joined and not self.camera)

    @staticmethod
    def links(node):
        """A node's live TCP connections from its own bus info: {(direction, topic, peer)}."""
        try:
            uri = rosgraph.Master('/scenario_runner').lookupNode(node)
            code, _, info = xmlrpc.client.ServerProxy(uri).getBusInfo('/scenario_runner')
        except Exception:        # not registered yet, or gone
            return set()
        return {(c[2], c[4], c[1]) for c in info if code == 1 and c[5]}

    def robot_connected(self, robot):
        """Whether robot's controller has live links (not just registrations): heartbeats to
        the recorder, commands to the simulator, its pose in (the ticks of /team/poses in
        ideal localization)."""
        links = self.links('/%s/controller' % robot)
        return ({('o', '/team/heartbeat', '/recorder'),
                 ('o', '/%s/mobile_base/cmd_vel' % robot, '/sim')} <= links
                and any(d == 'i' and t in ('/%s/pose' % robot, '/team/poses')
                        for d, t, _ in links))

    def recorder_linked(self):
        """Whether every robot's pose and ground truth reach the recorder: the controllers take
        the ticks of /team/poses, so their own links no longer imply it. Asked of the
        publishers (rospy lists a subscriber once its handshake is done; rosbag's own bus info
        lists a link before, and a bag missed the first poses)."""
        sim = self.links('/sim')
        loc = self.links('/overhead_localization') if self.camera else sim
        return ('o', TRUTH_TOPIC, '/recorder') in sim and all(
            ('o', '/%s/ground_truth' % r, '/recorder') in sim
            and ('o', '/%s/pose' % r, '/recorder') in loc for r in self.scn.robots)

    def manager_connected(self):
        """Whether the simulator's lockstep hears the role manager (/team/role_manager/heard)."""
        return any(d == 'i' and t == '/team/role_manager/heard' for d, t, _ in self.links('/sim'))

    # -- the run ----------------------------------------------------------------------------
    def run(self):
        """The whole run; returns (bag path, wall-clock seconds of simulated time)."""
        check_launch_files()
        os.makedirs(os.path.join(self.out, 'logs'), exist_ok=True)
        bag = self.start_team()
        self.wait_for_team()
        wall0 = time.monotonic()
        self.log('team up (%s); simulated time starts' % ' '.join(self.scn.robots))
        self.play()
        wall = time.monotonic() - wall0
        self.log('done: %.1f s simulated in %.1f s wall (%.1fx real time)'
                 % (self.scn.duration, wall, self.scn.duration / wall))
        self.stop()
        return bag, wall

    def start_team(self):
        """Master, this runner's node, the recorder and team.launch; returns the bag path."""
        self.start(['rosmaster', '--core', '-p', str(self.port), '-w', '16'], 'master')
        os.environ.update(self.env)
        self.wait(lambda: rosgraph.Master('/runner').is_online(), 20, 'the ROS master')
        rospy.set_param('/use_sim_time', True)
        ros_node.init_node('scenario_runner', disable_signals=True)
        self.beat_sub = rospy.Subscriber('/team/heartbeat', Heartbeat, self.on_beat,
                                         queue_size=100)
        rospy.Subscriber('/sim/stats', SimStats, self.on_stats, queue_size=10)
        rospy.Subscriber(TRUTH_TOPIC, TruthBatch, self.on_truth, queue_size=10)
        rospy.Subscriber('/team/roles', RoleTable, self.on_roles, queue_size=10)
        self.pause_pub = rospy.Publisher('/sim/pause_at', Float64, queue_size=1, latch=True)
        # the scenario in the bag itself, so that check_bag needs nothing beside it
        self.scenario_pub = rospy.Publisher(SCENARIO_TOPIC, String, queue_size=1, latch=True)
        with open(self.scn.source) as f:
            self.scenario_pub.publish(String(f.read()))
        bag = os.path.join(self.out, 'run.bag')
        topics = recording.bag_topics(self.bag_topics, self.scn.robots)
        self.bag = bag
        self.start(['rosbag', 'record', '-O', bag, '__name:=recorder'] + topics, 'rosbag')
        self.start(['roslaunch', TEAM_LAUNCH, 'scenario:=' + self.scn.source,
                    'start_paused:=true', 'speedup:=%g' % self.speedup,
                    'clock_period:=%g' % self.clock_period, 'sync:=true', 'sim:=' + self.sim,
                    'localization:=' + self.localization], 'team')
        return bag

    def wait_for_team(self):
        self.wait(lambda: self.stats is not None, 60, 'the simulator')
        self.wait(lambda: set(self.scn.robots) <= set(self.beats), 90,
                  'a heartbeat from every robot (%s)' % ' '.join(self.scn.robots))
        # healthy, so that the role manager starts the team in join order (in hil: every
        # driver linked to its emulator)
        self.wait(lambda: all(self.beats[r][1].health == Heartbeat.OK for r in self.scn.robots),
                  30, 'every robot to report OK (in hil: its driver linked)')
        for r in self.scn.robots:
            self.wait(lambda: self.robot_connected(r), 30,
                      '%s/controller to connect to the simulator and the recorder' % r)
        self.wait(lambda: all(self.acting(r) for r in self.scn.robots), 30,
                  'the role manager to assign every robot a role')
        self.wait(self.manager_connected, 30, 'the simulator to connect to the role manager')
        self.wait(self.recorder_linked, 30, 'the recorder to link to every pose and ground truth')

    def play(self):
        """Simulated time up to each event (done while time is paused), then to the end."""
        resume = rospy.ServiceProxy('/sim/resume', Empty)
        stops = [(e.t, e) for e in self.scn.events] + [(self.scn.duration, None)]
        held = None        # the instant time is held at, after an event
        for t_stop, event in stops:
            # events at one instant all happen while time is held there: a pause asked for the
            # instant time already holds at was taken at once, and the resume after it let time
            # run on past the next event for good (s7_lose_three, three kills at t = 30)
            if held is None or t_stop > held + 1e-9:
                self.pause_pub.publish(Float64(t_stop))
                # resumed only once the simulator has the instant: the topic and the service
                # reach it on two threads, and time resumed first could run past an event
                # a few steps on
                self.wait(lambda: self.stats is not None
                          and abs(self.stats.pause_at - t_stop) < 1e-9, 30,
                          'the simulator to take the pause at t = %g s' % t_stop)
                resume()
                self.progress_until(t_stop)
                held = t_stop
            if event is not None:
                self.do_event(event)

    def stop(self):
        # the simulator sends the last ground truth when time is held at the end: once it has
        # reached us it has reached the recorder, which writes all it received before it stops
        self.wait(lambda: self.truth_t >= self.scn.duration - 1e-6, 20,
                  'the last ground truth (/sim/truth) of the run')
        # then the recorder (SIGINT: rosbag closes the bag properly), the team and this node
        # together: time is held, so what they still send (heartbeats while held, the
        # controllers' stops) is no part of the run
        self.shutdown(meanwhile=lambda: rospy.signal_shutdown('scenario done'))
        self.compress_bag()

    def compress_bag(self):
        """Compress the bag once the run is over (``rosbag compress``), not while recording:
        ``rosbag record --bz2`` on 2 loaded cores lost bursts of every topic (0.4 s of S4 at
        once, heartbeats included), which the replay tests cannot do without."""
        if self.bag_compression == 'none':
            return
        log = open(os.path.join(self.out, 'logs', 'rosbag_compress.log'), 'ab')
        code = subprocess.call(['rosbag', 'compress', '-q', '-f', '--' + self.bag_compression,
                                self.bag], env=self.env, stdout=log, stderr=subprocess.STDOUT)
        if code != 0:
            raise RuntimeError('rosbag compress --%s %s failed (code %d); see %s' % (
                self.bag_compression, self.bag, code, log.name))
        orig = self.bag[:-len('.bag')] + '.orig.bag'
        if os.path.exists(orig):
            os.remove(orig)

    def progress_until(self, t_stop):
        last = 0.0
        while True:
            s = self.stats
            if s is not None and s.paused and s.sim_time >= t_stop - 1e-6:
                return
            self.check_alive()
            if time.monotonic() - last > 2.0 and s is not None:
                last = time.monotonic()
                with self.lock:
                    roles = {m.robot: m.role for _, m in self.beats.values()
                             if time.monotonic() - _ < 2.0}
                order = sorted(roles, key=lambda r: (roles[r] < 0, roles[r]))
                self.log('t = %6.1f / %g s  rtf %4.1fx  roles: %s' % (
                    s.sim_time, self.scn.duration, s.real_time_factor,
                    ' '.join('%s=%d' % (r, roles[r]) for r in order)))
            time.sleep(0.05)

    # -- events -----------------------------------------------------------------------------
    def do_event(self, e):
        self.log('event at t = %g s: %s %s' % (e.t, e.kind, e.target))
        if e.kind in ('kill', 'kill_node'):
            node = '/%s/controller' % e.target if e.kind == 'kill' else e.target
            uri = node_uri(node)
            rosnode.kill_nodes([node])
            # gone from the master's registry, not just from its topic lists: a name the master
            # still holds makes the relaunch shut down whatever node now has its old address
            self.wait(lambda: not registered(node), 30, '%s to exit and leave the master' % node)
            if e.kind == 'kill':
                # its heartbeat link closed: every heartbeat it sent has been read (rospy calls
                # back in the link's own thread, before it drops the link)
                self.wait(lambda: not self.hears_from(uri), 30,
                          'the heartbeat link of %s to close' % node)
                # and its command link: the stop it sent on shutdown has been applied (the
                # simulator, or in hil the driver, calls back before it drops the link), so the
                # failed robot stops where it is in every run, not 0.5 s later by the watchdog
                self.wait(lambda: not self.commands_from(e.target, uri), 30,
                          'the command link of %s to close' % node)
                with self.lock:
                    beat = self.beats.pop(e.target, None)
                if beat is not None:
                    self.heard.setdefault(e.target, []).append(beat[1].header.stamp.to_sec())
        elif e.kind == 'launch':
            self.launch_robot(e)
        elif e.kind == 'freeze':
            rospy.ServiceProxy('/sim/freeze', RobotFault)(e.target, True, 0.0)
        elif e.kind in ('drop_localization', 'cut_link'):
            answer = rospy.ServiceProxy('/sim/' + e.kind, RobotFault)(
                e.target['robot'], True, float(e.target['for']))
            if not answer.ok:
                raise RuntimeError('event %s at t = %g: %s' % (e.kind, e.t, answer.message))

    def launch_robot(self, e):
        """A failed robot back (robot.launch), waited for until the role manager takes it."""
        with self.lock:
            self.beats.pop(e.target, None)
        driver = '/%s/epuck2_driver' % e.target
        old_driver = node_uri(driver)
        self.start(['roslaunch', ROBOT_LAUNCH, 'robot:=' + e.target, 'sim:=' + self.sim,
                    'localization:=' + self.localization, 'scenario:=' + self.scn.source], 'launch_%s_%g' % (e.target, e.t))
        # Up means: it heartbeats on the current simulated time, i.e. it receives /clock
        # (a new node first reports t = 0, before its /clock subscription connects).
        self.wait(lambda: e.target in self.beats and
                  self.beats[e.target][1].header.stamp.to_sec() >= e.t - 1e-6, 60,
                  'a heartbeat from %s at t = %g s' % (e.target, e.t))
        self.wait(lambda: self.robot_connected(e.target), 30,
                  '%s/controller to connect to the simulator and the recorder' % e.target)
        if self.sim == 'hil':       # the new driver has replaced the old one and is linked
            self.wait(lambda: node_uri(driver) not in (None, old_driver), 60,
                      'the new %s to register' % driver)
            self.wait_driver_linked(e.target, node_uri(driver))
        try:
            self.wait(lambda: self.acting(e.target, joined=True), JOIN_WAIT,
                      'the role manager to take %s back' % e.target)
        except RuntimeError as err:       # the checks judge it (the team is still up)
            self.check_alive()
            self.log('%s; simulated time runs on' % err)

    def wait_driver_linked(self, robot, uri):
        """Until the driver at ``uri`` reports its link up on ``driver/status``."""
        got = []
        sub = rospy.Subscriber('/%s/driver/status' % robot, DiagnosticStatus, got.append,
                               queue_size=20)
        try:
            self.wait(lambda: any(m.level == DiagnosticStatus.OK and
                                  ('node', uri) in [(v.key, v.value) for v in m.values]
                                  for m in list(got)), 60, 'the new driver of %s to link' % robot)
        finally:
            sub.unregister()

    def live(self):
        """What the runner received beside the bag (``report.Live``)."""
        s = self.stats
        return Live(min_robot_distance=s.min_robot_distance if s is not None else None,
                    contacts=(s.robot_contacts + s.obstacle_contacts + s.bounds_exits)
                    if s is not None else None,
                    heard={r: list(v) for r, v in self.heard.items()})

    def log(self, text):
        if not self.quiet:
            print('[run_scenario %s] %s' % (self.scn.name, text), flush=True)
