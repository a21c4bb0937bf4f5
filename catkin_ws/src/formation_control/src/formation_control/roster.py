"""Roster files (docs/INTERFACE.md "Roster, tags and camera"): who is in the team, loaded and
checked.

    robots:                       # join order
      - {name: robot0, tag_id: 0, address: 192.168.1.10, port: 1000, heading_offset_deg: 0,
         machine: pi-a}           # port, heading_offset_deg and machine are optional
    tag_size: 0.04                # [m] edge of a tag's black square
    tag_height: 0.05              # [m] tag above the floor
    machines:                     # optional: computers that run robots' nodes (roslaunch <machine>)
      - {name: pi-a, address: 192.168.1.50, user: lab, env_loader: /opt/fc/scripts/env.sh}

Every key is checked; an error (``RosterError``, a ``ScenarioError``) names the file, the key and
the fix. The driver and the overhead localization (later issues) use the tag and network fields;
the simulated team uses the names, their order and the machines.
"""
import ipaddress
import math
import re
from dataclasses import dataclass
from typing import Dict, List, Optional


from formation_control import schema
from formation_control.schema import ScenarioError

TOP_KEYS = {'robots', 'tag_size', 'tag_height', 'machines'}
ROBOT_KEYS = {'name', 'tag_id', 'address', 'port', 'heading_offset_deg', 'machine'}
MACHINE_KEYS = {'name', 'address', 'user', 'env_loader', 'ssh_port', 'timeout'}
TAG36H11_CODES = 587             # tag36h11 ids 0..586
NAME = re.compile(r'^[A-Za-z][A-Za-z0-9_]*$')          # a valid ROS graph name component
HOST = re.compile(r'^[A-Za-z0-9]([A-Za-z0-9-]*[A-Za-z0-9])?(\.[A-Za-z0-9]([A-Za-z0-9-]*[A-Za-z0-9])?)*$')


class RosterError(ScenarioError):
    """A roster file is invalid; the message says where and how to fix."""


@dataclass
class Machine:
    name: str
    address: str
    user: Optional[str] = None
    env_loader: Optional[str] = None
    ssh_port: int = 22
    timeout: float = 10.0


@dataclass
class RosterRobot:
    name: str
    tag_id: int
    address: str
    port: int = 1000
    heading_offset_deg: float = 0.0
    machine: Optional[str] = None


@dataclass
class Roster:
    robots: List[RosterRobot]
    tag_size: float
    tag_height: float
    machines: Dict[str, Machine]
    source: str

    @property
    def names(self):
        return [r.name for r in self.robots]


def _fail(source, key, problem, fix):
    schema.fail(source, key, problem, fix, RosterError)


def _keys(source, key, d, allowed, required=()):
    schema.check_keys(source, key, d, allowed, required, RosterError)


def _positive(source, key, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
        _fail(source, key, 'expected a number > 0, got %r' % (v,), 'give it in metres')
    return float(v)


def _int(source, key, v, lo, hi, what):
    return schema.integer(source, key, v, lo, hi, what, RosterError)


def _address(source, key, v):
    if not isinstance(v, str) or not v:
        _fail(source, key, 'expected an IPv4 address or host name, got %r' % (v,),
              'e.g. 192.168.1.10')
    try:
        ipaddress.IPv4Address(v)
        return v
    except ValueError:
        pass
    if re.fullmatch(r'[0-9.]+', v) or not HOST.match(v):
        _fail(source, key, 'not an IPv4 address or host name: %r' % v, 'e.g. 192.168.1.10')
    return v


def parse_roster(data, source='<roster>'):
    """Validate a roster mapping and return a ``Roster``."""
    _keys(source, '', data, TOP_KEYS, required=('robots', 'tag_size', 'tag_height'))
    machines = {}
    for k, m in enumerate(data.get('machines') or []):
        key = 'machines[%d]' % k
        _keys(source, key, m, MACHINE_KEYS, required=('name', 'address'))
        if not isinstance(m['name'], str) or not NAME.match(m['name']):
            _fail(source, key + '.name', 'bad machine name %r' % (m['name'],),
                  'letters, digits and _ only')
        if m['name'] in machines:
            _fail(source, key + '.name', 'duplicate machine %r' % m['name'], 'name each once')
        machines[m['name']] = Machine(
            m['name'], _address(source, key + '.address', m['address']), m.get('user'),
            m.get('env_loader'), _int(source, key + '.ssh_port', m.get('ssh_port', 22), 1,
                                      65535, 'a TCP port'),
            _positive(source, key + '.timeout', m.get('timeout', 10.0)))
    robots = data['robots']
    if not isinstance(robots, list) or not robots:
        _fail(source, 'robots', 'expected a non-empty list', 'list the robots as {name, tag_id, '
              'address}')
    out, tags = [], {}
    for k, r in enumerate(robots):
        key = 'robots[%d]' % k
        _keys(source, key, r, ROBOT_KEYS, required=('name', 'tag_id', 'address'))
        name = r['name']
        if not isinstance(name, str) or not NAME.match(name):
            _fail(source, key + '.name', 'bad robot name %r' % (name,),
                  'start with a letter; letters, digits and _ only (it becomes a namespace)')
        if name in [o.name for o in out]:
            _fail(source, key + '.name', 'duplicate robot %r' % name, 'list each robot once')
        tag = _int(source, key + '.tag_id', r['tag_id'], 0, TAG36H11_CODES - 1,
                   'a tag36h11 id')
        if tag in tags:
            _fail(source, key + '.tag_id', 'tag %d is also %s\'s' % (tag, tags[tag]),
                  'give each robot its own tag')
        tags[tag] = name
        machine = r.get('machine')
        if machine is not None and machine not in machines:
            _fail(source, key + '.machine', 'unknown machine %r' % (machine,),
                  'declare it under machines: (known: %s) or remove the key' % sorted(machines))
        offset = r.get('heading_offset_deg', 0.0)
        if isinstance(offset, bool) or not isinstance(offset, (int, float)) \
                or not math.isfinite(offset):
            _fail(source, key + '.heading_offset_deg', 'expected a number, got %r' % (offset,),
                  'give degrees')
        out.append(RosterRobot(name, tag, _address(source, key + '.address', r['address']),
                               _int(source, key + '.port', r.get('port', 1000), 1, 65535,
                                    'a TCP port (the e-puck2 listens on 1000)'),
                               float(offset), machine))
    height = data['tag_height']
    if isinstance(height, bool) or not isinstance(height, (int, float)) \
            or not math.isfinite(height) or height < 0:
        _fail(source, 'tag_height', 'expected a number >= 0, got %r' % (height,),
              'give the tag\'s height above the floor in metres')
    return Roster(out, _positive(source, 'tag_size', data['tag_size']), float(height), machines,
                  source)


def load_roster(path):
    """Load and validate a roster file."""
    return parse_roster(schema.load_yaml(path, 'roster', RosterError), source=path)
