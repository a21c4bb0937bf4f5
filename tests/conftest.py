"""Shared pytest setup: make the ROS-free cores importable without sourcing devel/setup.bash."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
for pkg in ('formation_control', 'formation_sim', 'epuck2_driver', 'overhead_localization'):
    src = os.path.join(ROOT, 'catkin_ws', 'src', pkg, 'src')
    if src not in sys.path:
        sys.path.append(src)   # after devel space, which carries the generated messages
