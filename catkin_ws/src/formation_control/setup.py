# Exports the ROS-free core in src/formation_control (REP 8; catkin's installing_python howto).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['formation_control'],
    package_dir={'': 'src'},
))
