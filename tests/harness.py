"""ROS test harness: a real master on a free port, launch files and nodes as subprocesses,
waiting for topics with timeouts, and teardown that leaves nothing running.

Every process the suite starts inherits ``FC_TEST_SESSION=<id>`` in its environment, so the
suite can prove at the end that no master or node outlived it (``leftover_processes``).
"""
import os
import subprocess
import threading
import time

from formation_sim.processes import free_port, stop_group  # noqa: F401 (re-exported)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAUNCH_DIR = os.path.join(ROOT, 'launch')


def wait_until(predicate, timeout, interval=0.05, what='condition'):
    """Poll ``predicate`` until it is true; AssertionError naming ``what`` after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    raise AssertionError('timed out after %.1f s waiting for %s' % (timeout, what))


class Proc:
    """A subprocess in its own process group, stopped with SIGINT then SIGKILL."""

    def __init__(self, args, env, log_path, cwd=ROOT):
        self.args = args
        self.log_path = log_path
        self.log = open(log_path, 'wb')
        self.popen = subprocess.Popen(args, env=env, cwd=cwd, stdout=self.log,
                                      stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                      start_new_session=True)

    def alive(self):
        return self.popen.poll() is None

    def output(self):
        self.log.flush()
        with open(self.log_path, 'rb') as f:
            return f.read().decode('utf-8', 'replace')

    def stop(self, timeout=20.0):
        code = stop_group(self.popen, timeout)
        self.log.close()
        return code


class RosEnv:
    """One test session's ROS world: a master on a free port with its own ROS_HOME and logs."""

    def __init__(self, tmpdir, session_id):
        self.tmpdir = tmpdir
        self.port = free_port()
        self.env = dict(os.environ)
        self.env.update({
            'ROS_MASTER_URI': 'http://127.0.0.1:%d' % self.port,
            'ROS_HOME': os.path.join(tmpdir, 'ros_home'),
            'ROS_LOG_DIR': os.path.join(tmpdir, 'ros_log'),
            'ROS_IP': '127.0.0.1',
            'FC_TEST_SESSION': session_id,
            'PYTHONUNBUFFERED': '1',
        })
        self.env.pop('ROS_HOSTNAME', None)
        os.makedirs(self.env['ROS_HOME'], exist_ok=True)
        self.procs = []
        self.master = None
        self._count = 0

    def start_master(self):
        self.master = self.start(['rosmaster', '--core', '-p', str(self.port), '-w', '8'],
                                 'master')
        import rosgraph
        wait_until(lambda: rosgraph.Master('/probe', master_uri=self.env['ROS_MASTER_URI'])
                   .is_online(), 15, what='rosmaster on port %d' % self.port)

    def start(self, args, name):
        self._count += 1
        log = os.path.join(self.tmpdir, '%02d_%s.log' % (self._count, name))
        p = Proc(args, self.env, log)
        self.procs.append(p)
        return p

    def launch(self, launch_file, name=None, **args):
        """``roslaunch`` a file from launch/ (or a path) with ``arg:=value`` arguments."""
        path = launch_file if os.path.isabs(launch_file) else os.path.join(LAUNCH_DIR, launch_file)
        argv = ['roslaunch', path] + ['%s:=%s' % kv for kv in args.items()]
        return self.start(argv, name or os.path.basename(path).split('.')[0])

    def shutdown(self):
        for p in reversed(self.procs):
            p.stop()
        self.procs = []


def leftover_processes(session_id):
    """PIDs (with command lines) of live processes carrying this session's marker."""
    found = []
    marker = ('FC_TEST_SESSION=%s' % session_id).encode()
    for pid in os.listdir('/proc'):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            with open('/proc/%s/environ' % pid, 'rb') as f:
                env = f.read().split(b'\0')
            if marker not in env:
                continue
            with open('/proc/%s/stat' % pid) as f:
                if f.read().split(') ')[-1].startswith('Z'):
                    continue     # a zombie is already dead
            with open('/proc/%s/cmdline' % pid, 'rb') as f:
                found.append((int(pid), f.read().replace(b'\0', b' ').decode(errors='replace')))
        except (FileNotFoundError, ProcessLookupError, PermissionError):
            continue
    return found


class Recorder:
    """Collects the messages of one topic (thread-safe) in the test process's node."""

    def __init__(self, topic, msg_type):
        import rospy
        self.messages = []
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, msg_type, self._cb, queue_size=1000)

    def _cb(self, msg):
        with self._lock:
            self.messages.append(msg)

    def snapshot(self):
        with self._lock:
            return list(self.messages)

    def clear(self):
        with self._lock:
            self.messages = []

    def wait_count(self, n, timeout, what=None):
        return wait_until(lambda: len(self.messages) >= n, timeout,
                          what=what or '%d messages on %s' % (n, self.sub.name))

    def close(self):
        self.sub.unregister()
