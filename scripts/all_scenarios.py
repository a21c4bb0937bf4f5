"""Run every packaged scenario (`make scenarios`) and print one table of their results.

    python scripts/all_scenarios.py [OUT_DIR] [NAME ...]

Each scenario runs through `rosrun formation_sim run_scenario NAME --out OUT_DIR/NAME`;
the table is built from the report.json files. Exit status 1 if any scenario failed.
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = os.path.join(ROOT, 'catkin_ws', 'src', 'formation_control', 'scenarios')


def fmt(d):
    return ', '.join('%s %s' % (k.split(' at ')[0], 'never' if v is None else '%.2f' % v)
                     for k, v in d.items()) or '-'


def main(argv):
    out = os.path.abspath(argv[0]) if argv else os.path.join(ROOT, 'out', 'scenarios')
    names = argv[1:] or sorted(f[:-5] for f in os.listdir(SCENARIOS) if f.endswith('.yaml'))
    rows, failed = [], []
    for name in names:
        d = os.path.join(out, name)
        subprocess.run(['rosrun', 'formation_sim', 'run_scenario', name, '--out', d,
                        '--quiet'], stdout=subprocess.DEVNULL)
        try:
            with open(os.path.join(d, 'report.json')) as f:
                r = json.load(f)
        except OSError:
            rows.append((name, 'ERROR (no report; see %s/logs)' % d, '', '', '', '', '', ''))
            failed.append(name)
            continue
        bad = [c['check'] for c in r['checks'] if not c['ok']]
        if bad:
            failed.append(name)
        md = r['min_inter_robot_distance_m']
        rows.append((name, 'pass' if not bad else 'FAIL: ' + '; '.join(bad),
                     '-' if md is None else '%.3f' % md, str(r['contacts']),
                     fmt(r['detection_latency_s']), fmt(r.get('join_time_s', {})),
                     fmt(r['reformation_time_s']), '%.1fx' % r['real_time_factor']))
        print('%-20s %s' % (name, rows[-1][1]), flush=True)
    head = ('scenario', 'checks', 'min dist [m]', 'contacts', 'detection [s]', 'joined [s]',
            're-formed after [s]', 'RTF')
    print('\n| ' + ' | '.join(head) + ' |\n|' + '---|' * len(head))
    for row in rows:
        print('| ' + ' | '.join(row) + ' |')
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
