"""Where the package's data live: ``config/`` (profiles, formations) and ``scenarios/``.

Found through the ROS package index (rospkg, as ``rosrun`` and ``$(find ...)`` find them), so a
node reads the same files as team.launch whether it runs from the source or an install space;
without a ROS environment (a laptop reading a bag) the files beside this module's source tree.
"""
import os

import rospkg

PACKAGE = 'formation_control'


def package_dir():
    """The formation_control package folder (the one holding config/ and scenarios/)."""
    try:
        return rospkg.RosPack().get_path(PACKAGE)
    except rospkg.ResourceNotFound:     # not on ROS_PACKAGE_PATH: this source tree's
        return os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                             '..', '..'))


PACKAGE_DIR = package_dir()
CONFIG_DIR = os.path.join(PACKAGE_DIR, 'config')
PROFILES_FILE = os.path.join(CONFIG_DIR, 'profiles.yaml')
FORMATIONS_FILE = os.path.join(CONFIG_DIR, 'formations.yaml')
SCENARIO_DIR = os.path.join(PACKAGE_DIR, 'scenarios')
DEFAULT_SCENARIO = os.path.join(SCENARIO_DIR, 's4_nominal.yaml')
