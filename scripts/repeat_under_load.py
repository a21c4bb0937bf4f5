#!/usr/bin/env python3
"""Run one scenario N times in a row with CPU burners running, and print each run's verdict and
figures (issue 10: the role manager restart 20 times under two burners):

    python scripts/repeat_under_load.py tests/data/manager_restart.yaml --runs 20 --burners 2

Each burner is a process that keeps a core busy. Exits 0 when every run passed, 1 otherwise.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys


def slot_check(rep):
    """The figure of the report's first 'max slot error in [a, b]' check [m], else None."""
    for c in rep.get('checks', []):
        m = re.match(r'max slot error in \[[^]]*\]: ([-+.e\d]+) m', c['check'])
        if m:
            return float(m.group(1))
    return None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('scenario')
    ap.add_argument('--runs', type=int, default=20)
    ap.add_argument('--burners', type=int, default=2)
    ap.add_argument('--out', default='out/repeat')
    args = ap.parse_args(argv)
    burners = [subprocess.Popen([sys.executable, '-c', 'while True: pass'])
               for _ in range(args.burners)]
    rows = []
    try:
        for k in range(args.runs):
            out = os.path.join(args.out, 'run%02d' % k)
            code = subprocess.call(['rosrun', 'formation_sim', 'run_scenario', args.scenario,
                                    '--out', out, '--quiet', '--no-plots'],
                                   stdout=subprocess.DEVNULL)
            rep = json.load(open(os.path.join(out, 'report.json'))) if code in (0, 1) else {}
            rows.append((k, code, slot_check(rep), rep.get('real_time_factor'),
                         len(rep.get('role_changes', []))))
            print('run %2d: %s  max slot error (its check) %s m  rtf %s  role tables acted on '
                  '%d' % (k, {0: 'PASSED', 1: 'FAILED'}.get(code, 'ERROR %d' % code),
                          *rows[-1][2:]), flush=True)
    finally:
        for b in burners:
            b.kill()
            b.wait()
    passed = sum(r[1] == 0 for r in rows)
    mx = [r[2] for r in rows if r[2] is not None]
    print('%d of %d passed in a row with %d burners; max slot error min / median / max: '
          '%.3g / %.3g / %.3g m' % (passed, len(rows), args.burners, min(mx),
                                    statistics.median(mx), max(mx)) if mx else 'no report')
    return 0 if passed == len(rows) else 1


if __name__ == '__main__':
    sys.exit(main())
