"""A packaged scenario run through the runner for a benchmark row (no ROS here: a subprocess)."""
import json
import os
import subprocess
import tempfile


def scenario_rtf(name, *args):
    """(real-time factor, passed) of ``rosrun formation_sim run_scenario name args``."""
    out = tempfile.mkdtemp(prefix='fc_bench_%s_' % name)
    res = subprocess.run(['rosrun', 'formation_sim', 'run_scenario', name, '--out', out,
                          '--quiet'] + list(args), check=False, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, 'report.json')) as f:
        return json.load(f)['real_time_factor'], res.returncode == 0


def ratio_row(row, what, slow, fast, conditions):
    """A row comparing two runs' (rtf, passed): 'slow / fast', counted only when both passed."""
    (a, ok_a), (b, ok_b) = slow, fast
    counted = ok_a and ok_b
    return counted, a / b, '%.1fx / %.1fx' % (a, b), conditions + (
        '' if counted else '; a run FAILED (%s passed %s, %s passed %s): not counted'
        % (what[0], ok_a, what[1], ok_b))
