"""Process helpers shared by the scenario runner, the test harness and the benchmarks (no ROS).

ROS processes are started in their own process groups; stopping one means SIGINT to the group,
waiting for the whole group (``rosbag record``'s wrapper exits before its recorder child, which
must still close the bag), then SIGKILL for what is left.
"""
import os
import signal
import socket
import time

ROS_DEFAULT_PORT = 11311


def free_port():
    """A free TCP port on loopback, never ROS's default 11311 (a shared master lives there)."""
    while True:
        with socket.socket() as s:
            s.bind(('127.0.0.1', 0))
            port = s.getsockname()[1]
        if port != ROS_DEFAULT_PORT:
            return port


def stop_group(popen, timeout=20.0):
    """Stop the process group led by ``popen`` (started with ``start_new_session=True``);
    returns its exit code."""
    try:
        os.killpg(popen.pid, signal.SIGINT)
    except ProcessLookupError:
        pass
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        popen.poll()            # reap the leader, so a zombie does not keep the group alive
        try:
            os.killpg(popen.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    try:
        os.killpg(popen.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    popen.wait()
    return popen.returncode
