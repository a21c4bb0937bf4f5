"""The roslaunch XML that brings up a team's robots: a ``<machine>`` per roster ``machines:``
entry, then one ``<include>`` of robot.launch per robot in join order, on its roster machine
(roslaunch XML cannot loop, so the bring-up generates this part). No ROS.
"""
import os
from xml.sax.saxutils import escape, quoteattr


def launch_arg(value):
    """A parameter as a roslaunch argument string: booleans as true/false, None as ''."""
    if isinstance(value, bool):
        return 'true' if value else 'false'
    return '' if value is None else str(value)


def machine_of(robot, roster):
    """The roster machine ``robot`` runs on, or None (this computer; also without roster)."""
    if roster is None:
        return None
    return next((r.machine for r in roster.robots if r.name == robot), None)


def default_env_loader(robot_launch):
    """The checkout's scripts/env.sh beside the launch/ folder holding ``robot_launch``: a
    machine without its own env loader has the checkout at the same path."""
    launch_dir = os.path.dirname(os.path.abspath(robot_launch))
    return os.path.join(os.path.dirname(launch_dir), 'scripts', 'env.sh')


def _attrs(attrs):
    return ' '.join('%s=%s' % (k, quoteattr(v)) for k, v in attrs.items())


def machine_xml(machine, robot_launch):
    """One ``<machine .../>`` element of a roster.Machine."""
    attrs = {'name': machine.name, 'address': machine.address,
             'ssh-port': str(machine.ssh_port), 'timeout': '%g' % machine.timeout}
    if machine.user:
        attrs['user'] = machine.user
    attrs['env-loader'] = machine.env_loader or default_env_loader(robot_launch)
    return '<machine %s/>' % _attrs(attrs)


def include_xml(robot_launch, args):
    """One ``<include>`` of robot_launch with ``args`` ({name: str}) as its ``<arg>``s."""
    return '<include file=%s>%s</include>' % (quoteattr(robot_launch), ''.join(
        '<arg %s/>' % _attrs({'name': k, 'value': v}) for k, v in args.items()))


def localization_xml(params):
    """The /overhead_localization node with its private parameters ``params`` (a dict)."""
    import yaml
    return ('<node pkg="overhead_localization" type="overhead_localization" '
            'name="overhead_localization" output="log"><rosparam>%s</rosparam></node>'
            % escape(yaml.safe_dump(params, default_flow_style=None)))


def team_launch_xml(robots, roster, robot_launch, args, localization=None):
    """The launch document: ``roster``'s machines (roster.Roster, or None), the overhead
    localization with parameters ``localization`` (a dict; None: not run), then robot_launch
    included once per robot of ``robots`` (join order) with ``args`` ({name: str}, the same for
    every robot) plus ``robot`` and ``machine`` (its roster machine, '' = this computer)."""
    xml = ['<launch>']
    if localization is not None:
        xml.append('  ' + localization_xml(localization))
    for m in (roster.machines.values() if roster else ()):
        xml.append('  ' + machine_xml(m, robot_launch))
    for robot in robots:
        xml.append('  ' + include_xml(robot_launch, dict(
            args, robot=robot, machine=machine_of(robot, roster) or '')))
    xml.append('</launch>')
    return '\n'.join(xml)
