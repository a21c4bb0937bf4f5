"""Sim, hil or real: the launch choice, and who provides what in each (the Launch matrix of the
team's interface, README "Sim, hil or real").

| sim   | localization | /clock | pose + TF             | driver/status | cmd_vel goes to             |
|-------|--------------|--------|-----------------------|---------------|-----------------------------|
| true  | ideal        | /sim   | /sim                  | /sim (OK)     | /sim                        |
| true  | camera       | /sim   | /overhead_localization| /sim (OK)     | /sim                        |
| hil   | either       | /sim   | as above              | the driver    | driver -> TCP -> emulator -> /sim |
| false | camera       | -      | /overhead_localization| the driver    | driver -> the robot         |

``/use_sim_time`` is set only when the simulator runs (sim true or hil). A launch argument left
at its default ('' for localization) never overrides the scenario file's value.
"""
from dataclasses import dataclass

import rospkg

SIM_CHOICES = ('true', 'hil', 'false')
LOCALIZATION_CHOICES = ('ideal', 'camera')
DRIVER_PACKAGE = 'epuck2_driver'
LOCALIZATION_PACKAGE = 'overhead_localization'


class LaunchModeError(ValueError):
    """A sim/localization choice that is invalid or whose parts are not installed."""


@dataclass(frozen=True)
class Modes:
    sim: str             # true | hil | false
    localization: str    # ideal | camera

    @property
    def simulated(self):
        """Whether the simulator runs (and so /clock and /use_sim_time)."""
        return self.sim != 'false'

    @property
    def drivers(self):
        """Whether every robot's commands go through its e-puck2 driver."""
        return self.sim != 'true'


def _installed(package):
    try:
        rospkg.RosPack().get_path(package)
        return True
    except rospkg.ResourceNotFound:
        return False


def resolve_modes(sim, localization, scenario_localization, source='the scenario',
                  installed=_installed):
    """The modes a launch runs: ``sim`` as given (true | hil | false, any case), localization
    the argument's unless it is '' (then the scenario's, from file ``source``). Real robots
    (sim false) need the camera. Raises LaunchModeError with the fix when a mode is unknown or
    its package missing (``installed(package) -> bool``)."""
    sim = str(sim).strip().lower()
    if sim not in SIM_CHOICES:
        raise LaunchModeError('sim:=%s: unknown. Fix: use one of %s' % (sim, '|'.join(SIM_CHOICES)))
    loc = str(localization or scenario_localization or 'ideal').strip()
    if loc not in LOCALIZATION_CHOICES:
        raise LaunchModeError('localization:=%s: unknown. Fix: use ideal or camera' % loc)
    if sim == 'false' and loc == 'ideal':
        raise LaunchModeError('sim:=false with localization ideal: without the simulator only '
                              'the overhead camera gives poses. Fix: localization:=camera')
    if sim != 'true' and not installed(DRIVER_PACKAGE):
        raise LaunchModeError(
            'sim:=%s runs every robot through its e-puck2 driver (package %s), which is not in '
            'this workspace yet (it arrives with the driver issue). Fix: use sim:=true'
            % (sim, DRIVER_PACKAGE))
    if loc == 'camera' and not installed(LOCALIZATION_PACKAGE):
        where = 'localization:=camera' if localization else '%s: localization: camera' % source
        raise LaunchModeError(
            '%s: needs the overhead AprilTag localization (package %s), which is not in this '
            'workspace yet (it arrives with the localization issue). Fix: localization:=ideal'
            % (where, LOCALIZATION_PACKAGE))
    return Modes(sim, loc)
