"""Hardware in the loop (``sim:=hil``, the simulator's ``~hil``), without ROS: one e-puck2
firmware emulator per robot (``epuck2_driver.emulator``: a real TCP server speaking the robot's
protocol), whose received wheel speeds move the robot's body in the simulator, and whose reply
stream runs on simulated time (``advance``), so that hil runs faster than real time too.

The path of a command: controller -> ``mobile_base/cmd_vel`` -> the robot's driver -> TCP ->
its emulator -> ``on_command(robot, v, w)`` (the wheel speeds [steps/s] the firmware keeps,
clamped at the firmware's clamp, turned back into v, w with the profile's geometry).
"""
from epuck2_driver.emulator import EmulatorServer
from epuck2_driver.firmware import Firmware


class Emulators:
    """The emulators of ``robots`` (names) for a stepper robot ``profile``
    (formation_control.profiles.RobotProfile), listening on free ports of ``host``."""

    def __init__(self, robots, profile, on_command, host='127.0.0.1'):
        self.per_step = profile.metres_per_step
        self.profile = profile
        self.servers = {}
        self.cut_until = {}              # robot -> simulated time its link fault ends [s]
        try:
            for k, name in enumerate(robots):
                self.servers[name] = EmulatorServer(
                    0, host, Firmware(seed=k, speed_clamp=profile.wheel_clamp_steps),
                    on_command=lambda left, right, name=name: on_command(
                        name, *self.twist(left, right)))
        except OSError:
            self.close()
            raise

    def twist(self, left, right):
        """(v [m/s], w [rad/s]) of wheel speeds [steps/s] (eq. 3.2)."""
        return self.profile.unicycle(right * self.per_step, left * self.per_step)

    @property
    def ports(self):
        return {name: s.port for name, s in self.servers.items()}

    def connected(self, robot):
        """Whether the robot's driver is linked to its emulator."""
        s = self.servers.get(robot)
        return s is not None and s.connected

    def cut_link(self, robot, t, duration):
        """The link fault from simulated time ``t`` for ``duration`` [s] (<= 0: until
        restored with ``restore_link``): the robot's emulator serves no client. Returns the
        end time."""
        until = t + duration if duration > 0 else float('inf')
        self.cut_until[robot] = until
        self.servers[robot].set_offline(True)
        return until

    def restore_link(self, robot):
        self.cut_until.pop(robot, None)
        self.servers[robot].set_offline(False)

    def advance(self, t):
        """Simulated time is ``t`` [s]: link faults end when due, motors turn, reply cycles
        go out when due."""
        for robot, until in list(self.cut_until.items()):
            if t >= until:
                self.restore_link(robot)
        for s in self.servers.values():
            s.advance(t)

    def close(self):
        for s in self.servers.values():
            s.close()
