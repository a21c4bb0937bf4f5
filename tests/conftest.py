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


def pytest_collection_modifyitems(config, items):
    """Without --soak the soak tests are deselected (reported as such), not run."""
    if config.getoption('--soak'):
        return
    soak = [i for i in items if i.get_closest_marker('soak')]
    if soak:
        config.hook.pytest_deselected(items=soak)
        items[:] = [i for i in items if not i.get_closest_marker('soak')]
