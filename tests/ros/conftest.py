"""Fixtures for tests through ROS: one real master per test session (free port, own ROS_HOME
and log folder), a probe node in this process, and per-test launches that are torn down.
The session ends by checking that no process it started is still alive."""
import os
import sys
import time
import uuid

import pytest

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from harness import RosEnv, leftover_processes  # noqa: E402

SESSION_ID = uuid.uuid4().hex[:12]


@pytest.fixture(scope='session')
def ros_env(tmp_path_factory):
    env = RosEnv(str(tmp_path_factory.mktemp('ros')), SESSION_ID)
    env.start_master()
    os.environ.update({k: env.env[k] for k in ('ROS_MASTER_URI', 'ROS_HOME', 'ROS_LOG_DIR',
                                                'ROS_IP', 'FC_TEST_SESSION')})
    import rospy
    rospy.init_node('pytest_probe', anonymous=True, disable_signals=True)
    yield env
    rospy.signal_shutdown('test session over')
    env.shutdown()
    deadline = time.monotonic() + 10
    while leftover_processes(SESSION_ID) and time.monotonic() < deadline:
        time.sleep(0.2)
    left = leftover_processes(SESSION_ID)
    for pid, _ in left:
        try:
            os.kill(pid, 9)
        except ProcessLookupError:
            pass
    assert not left, 'processes outlived the test session: %s' % left


@pytest.fixture
def ros(ros_env):
    """The session's ROS world; everything launched in the test is stopped after it."""
    start = len(ros_env.procs)
    yield ros_env
    for p in reversed(ros_env.procs[start:]):
        p.stop()
    del ros_env.procs[start:]
    import rospy
    for name in ('/sim', '/team', '/use_sim_time'):   # parameters do not leak between tests
        if rospy.has_param(name):
            rospy.delete_param(name)
