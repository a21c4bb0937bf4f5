"""The checks every team file (scenario, roster, formations) is held to, and their one error.

An error names the file, the key, the problem and the fix:
``lab.yaml: robots[1].name: duplicate robot 'a'. Fix: list each robot once``.
"""
import math

import yaml


class ScenarioError(ValueError):
    """A scenario, formation or roster file is invalid; the message says where and how to fix."""


def fail(source, key, problem, fix, error=ScenarioError):
    raise error('%s: %s: %s. Fix: %s' % (source, key, problem, fix))


def check_keys(source, where, d, allowed, required=(), error=ScenarioError):
    """``d`` is a mapping with keys from ``allowed`` and every key of ``required``."""
    if not isinstance(d, dict):
        fail(source, where or '(top level)', 'expected a mapping, got %r' % (d,),
             'write it as {key: value}', error)
    unknown = sorted(set(d) - set(allowed))
    if unknown:
        fail(source, '%s%s' % (where + '.' if where else '', unknown[0]), 'unknown key',
             'use one of %s' % sorted(allowed), error)
    for req in required:
        if req not in d:
            fail(source, where or req, 'missing field %r' % req,
                 'add %s (see the README)' % req, error)


def number(source, key, value, positive=False, error=ScenarioError):
    """A finite number (> 0 with ``positive``), as float."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        fail(source, key, 'expected a number, got %r' % (value,), 'give a finite number', error)
    if positive and value <= 0:
        fail(source, key, 'must be > 0, got %r' % (value,), 'give a positive number', error)
    return float(value)


def integer(source, key, value, lo, hi, what, error=ScenarioError):
    """An int in [lo, hi]; ``what`` says what it is (the fix)."""
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        fail(source, key, 'expected an integer %d..%d, got %r' % (lo, hi, value), what, error)
    return value


def load_yaml(path, what, error=ScenarioError):
    """A YAML file's contents; a missing file or bad YAML is an ``error`` naming ``what``."""
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as e:
        raise error('%s: cannot read the %s: %s. Fix: give an existing file'
                    % (path, what, e.strerror)) from None
    except yaml.YAMLError as e:
        raise error('%s: not valid YAML: %s. Fix: correct the syntax' % (path, e)) from None
