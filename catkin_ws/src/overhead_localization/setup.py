# Exports the ROS-free tag, camera, renderer, detector and pose modules (REP 8).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['overhead_localization'],
    package_dir={'': 'src'},
))
