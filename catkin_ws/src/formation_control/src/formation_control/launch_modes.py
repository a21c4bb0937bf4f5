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


def localization_mode(localization, scenario_localization):
    """The localization a run uses: the argument ``localization`` unless it is '' (then the
    scenario's), 'ideal' when neither says."""
    return str(localization or scenario_localization or 'ideal').strip()


def resolve_modes(sim, localization, scenario_localization, source='the scenario',
                  installed=_installed):
    """The modes a launch runs: ``sim`` as given (true | hil | false, any case), localization
    the argument's unless it is '' (then the scenario's, from file ``source``). Real robots
    (sim false) need the camera. Raises LaunchModeError with the fix when a mode is unknown or
    its package missing (``installed(package) -> bool``)."""
    sim = str(sim).strip().lower()
    if sim not in SIM_CHOICES:
        raise LaunchModeError('sim:=%s: unknown. Fix: use one of %s' % (sim, '|'.join(SIM_CHOICES)))
    loc = localization_mode(localization, scenario_localization)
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


HIL_ADDRESS = '127.0.0.1'
EMULATOR_PORT_PARAM = '/sim/emulators/%s'   # set by the simulator in hil (formation_sim.hil)


def driver_params(modes, robot, profile, roster=None, source='the roster'):
    """The e-puck2 driver's private parameters for ``robot`` (robot.launch gives them to
    /<robot>/epuck2_driver; the driver imports nothing from this package): its address (in hil
    the simulator's emulator, whose port the simulator sets in EMULATOR_PORT_PARAM; on real
    robots the roster's address and port) and the wheel geometry of ``profile``
    (profiles.RobotProfile). Raises LaunchModeError with the fix for a robot type the driver
    cannot drive or a real team without a roster."""
    if not profile.steps_per_rev:
        raise LaunchModeError(
            'sim:=%s runs e-puck2 drivers, but the robot profile is %r. Fix: profile: epuck2 in '
            'the scenario, or sim:=true' % (modes.sim, profile.name))
    params = dict(wheel_radius=profile.wheel_radius, axle=profile.axle,
                  steps_per_rev=profile.steps_per_rev,
                  speed_clamp=profile.wheel_clamp_steps)
    if modes.simulated:
        params.update(epuck2_address=HIL_ADDRESS, port_param=EMULATOR_PORT_PARAM % robot)
        return params
    entry = {r.name: r for r in roster.robots}.get(robot) if roster is not None else None
    if entry is None:
        raise LaunchModeError(
            'sim:=false drives the real robots, whose addresses come from a roster: %s. Fix: '
            'give roster:=FILE with {name: %s, tag_id, address, port} for each robot'
            % ('none given' if roster is None else '%s has no robot %s' % (source, robot), robot))
    params.update(epuck2_address=entry.address, port=entry.port)
    return params


def localization_params(modes, scn, profile, roster=None, camera_pose_file=''):
    """The overhead localization's private parameters (camera mode; the node imports nothing
    from this package): the robots' tags (the roster's, or robot k on tag k in the simulator,
    camera_setup.team_tags), the profile's top speed and turn rate (the filter's gates) and the
    camera's pose: ``camera_pose_file`` (the calibration's
    YAML) when given, else the scenario camera's (camera_setup: reference tags to calibrate
    from, or its pose by hand with ``calibrate: false``). Raises LaunchModeError with the fix
    for real robots without a roster."""
    from formation_control.camera_setup import camera_setup, team_tags
    if not modes.simulated and roster is None:
        raise LaunchModeError('sim:=false: the overhead localization needs the robots\' tag ids '
                              'from a roster. Fix: give roster:=FILE')
    tags = team_tags(scn, profile, roster)
    params = camera_setup(scn, profile, tags).localization_params(tags)
    # the filter's gates: the fastest the robots can drive and turn
    params.update(max_speed=round(profile.max_v, 6), max_turn_rate=round(profile.max_w, 6))
    if camera_pose_file:
        params.pop('camera_pose', None)
        params['camera_pose_file'] = str(camera_pose_file)
    return params
