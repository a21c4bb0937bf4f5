"""Shared pytest setup: make the ROS-free cores importable without sourcing devel/setup.bash."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
for pkg in ('formation_control', 'formation_sim', 'epuck2_driver', 'overhead_localization'):
    src = os.path.join(ROOT, 'catkin_ws', 'src', pkg, 'src')
    if src not in sys.path:
        sys.path.append(src)   # after devel space, which carries the generated messages


def pytest_addoption(parser):
    parser.addoption('--soak', action='store_true',
                     help='also run the tests marked soak (the 600 s seeded soak; make soak)')


def pytest_configure(config):
    config.addinivalue_line('markers', 'soak: a long soak run, only with --soak (make soak)')


def run_order(item):
    """Longest first (the scheduling rule "longest processing time first"): with two workers
    (make test) a long scenario run handed out near the end kept one worker busy alone. The
    scenario runs first, E4's leader failure in camera mode and hil (the longest, 1.5-4 min)
    at their head, then the other ROS tests, the unit tests last; each module's own order is
    kept otherwise (a stable sort)."""
    path = item.nodeid.split('::')[0]
    return (0 if path.endswith('test_scenarios.py') else 1 if '/ros/' in path else 2,
            0 if 'e4_leader_failure_suite' in item.nodeid else 1)


def pytest_collection_modifyitems(config, items):
    """The run order (``run_order``); without --soak the soak tests are deselected (reported
    as such), not run."""
    items.sort(key=run_order)
    if config.getoption('--soak'):
        return
    soak = [i for i in items if i.get_closest_marker('soak')]
    if soak:
        config.hook.pytest_deselected(items=soak)
        items[:] = [i for i in items if not i.get_closest_marker('soak')]
