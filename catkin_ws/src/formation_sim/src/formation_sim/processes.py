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
    return stop_groups([popen], timeout)[0]


def stop_groups(popens, timeout=20.0):
    """Stop the process groups led by ``popens`` together: SIGINT to each, then wait for all
    within one ``timeout``, SIGKILL for what is left; returns their exit codes. (Each ROS node
    unregisters from the master as it stops, which takes a second or two: in parallel, not one
    after the other.)"""
    interrupt_groups(popens)
    return wait_groups(popens, timeout)


def interrupt_groups(popens):
    """SIGINT to each process group of ``popens`` (``stop_groups``' first half)."""
    for popen in popens:
        try:
            os.killpg(popen.pid, signal.SIGINT)
        except ProcessLookupError:
            pass


def wait_groups(popens, timeout):
    """Wait for the process groups of ``popens`` to end within ``timeout``, then SIGKILL what
    is left; returns their exit codes (``stop_groups``' second half)."""
    deadline = time.monotonic() + timeout
    left = list(popens)
    while left and time.monotonic() < deadline:
        for popen in list(left):
            popen.poll()        # reap the leader, so a zombie does not keep the group alive
            try:
                os.killpg(popen.pid, 0)
            except ProcessLookupError:
                left.remove(popen)
        if left:
            time.sleep(0.05)
    for popen in left:
        try:
            os.killpg(popen.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    for popen in popens:
        popen.wait()
    return [popen.returncode for popen in popens]
