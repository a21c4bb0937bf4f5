# Exports the ROS-free simulator and scenario-analysis modules in src/formation_sim (REP 8).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['formation_sim'],
    package_dir={'': 'src'},
))
