# Exports the ROS-free protocol, wheel, driver-core and firmware-emulator modules (REP 8).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=['epuck2_driver'],
    package_dir={'': 'src'},
))
