"""The cost of one rospy message delivery on this machine (``make bench``): the ceiling a rospy
team runs into (issue 10). A publisher process sends a small stamped message (a Heartbeat-like
std_msgs/Header) to a subscriber process in ping-pong (the subscriber answers each message, as a
controller answers a pose), and the CPU time both processes used is divided by the deliveries.
No team here: ``rows(master_env)`` runs the two processes against a master given by the caller.
"""
import os
import subprocess
import sys
import time

PEER = r'''
import sys, time, threading, warnings
warnings.filterwarnings('ignore', 'The publisher should be created')   # (queue_size=None: sync)
import rospy
from std_msgs.msg import Header
role, n = sys.argv[1], int(sys.argv[2])
rospy.init_node('cost_' + role, disable_signals=True)
done = threading.Event()
count = [0]
if role == 'echo':
    pub = rospy.Publisher('/cost/back', Header, queue_size=None, tcp_nodelay=True)
    def cb(m):
        pub.publish(m)
        count[0] += 1
        if count[0] >= n:
            done.set()
    rospy.Subscriber('/cost/out', Header, cb, queue_size=10, tcp_nodelay=True)
    while pub.get_num_connections() == 0:
        time.sleep(0.01)
    done.wait(120)
    time.sleep(0.2)
else:
    got = threading.Event()
    rospy.Subscriber('/cost/back', Header, lambda m: got.set(), queue_size=10, tcp_nodelay=True)
    pub = rospy.Publisher('/cost/out', Header, queue_size=None, tcp_nodelay=True)
    while pub.get_num_connections() == 0:
        time.sleep(0.01)
    time.sleep(0.5)
    t0, c0 = time.monotonic(), time.process_time()
    for k in range(n):
        got.clear()
        pub.publish(Header(seq=k))
        got.wait(5)
    wall, cpu = time.monotonic() - t0, time.process_time() - c0
    print('%.6f %.6f' % (wall, cpu), flush=True)
'''


def cpu_of(pid):
    """CPU seconds (user + system) of a live process, from /proc."""
    with open('/proc/%d/stat' % pid) as f:
        fields = f.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def ping_pong(env, n=2000):
    """(wall, CPU of both processes) per delivery [s] over ``n`` round trips (2 n deliveries)."""
    echo = subprocess.Popen([sys.executable, '-c', PEER, 'echo', str(n)], env=env)
    try:
        time.sleep(1.0)
        send = subprocess.Popen([sys.executable, '-c', PEER, 'send', str(n)], env=env,
                                stdout=subprocess.PIPE, text=True)
        c_echo0 = None
        while c_echo0 is None:
            try:
                c_echo0 = cpu_of(echo.pid)
            except FileNotFoundError:
                break
        out, _ = send.communicate(timeout=300)
        c_echo1 = cpu_of(echo.pid)
        wall, cpu_send = (float(v) for v in out.split())
        return wall / (2 * n), (cpu_send + (c_echo1 - c_echo0)) / (2 * n)
    finally:
        echo.kill()
        echo.wait()
