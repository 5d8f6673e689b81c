#!/usr/bin/env python3
"""Interleaved A/B timing of `daylight study --example` between builds and skies (issue 9's yardstick).

Usage: study_cpu_ab.py [--reps N] LABEL=BINARY:SKY [LABEL=BINARY:SKY ...]
e.g.   study_cpu_ab.py base=/tmp/daylight_1592690:cie-overcast cur=build/apps/daylight:cie:12 cur=build/apps/daylight:cie:7

Each repetition runs every configuration once, in order (interleaved, so that a shared machine's load changes
hit all of them alike), one time (2026-03-20T12:00Z), one thread. Printed per configuration: the process's CPU
time (perf stat task-clock, else user+sys of the child) and the study's own study_cpu_s from summary.json, as
min and median over the repetitions, and their ratios to the first configuration. CPU, not wall: the machines
are shared. Ratios measured in one run are the figures to quote.
"""
import json, os, resource, shutil, statistics, subprocess, sys, tempfile

def main(argv):
    reps = 8
    if len(argv) >= 2 and argv[0] == '--reps':
        reps = int(argv[1]); argv = argv[2:]
    if not argv:
        print(__doc__); return 2
    configs = []
    for a in argv:
        label, _, rest = a.partition('=')
        binary, _, sky = rest.partition(':')
        if not label or not binary or not sky or not os.access(binary, os.X_OK):
            print(f'study_cpu_ab: bad configuration {a!r} (LABEL=BINARY:SKY, an executable binary)', file=sys.stderr)
            return 2
        configs.append((f'{label} {sky}', binary, sky))
    perf = shutil.which('perf')
    process, study = {c[0]: [] for c in configs}, {c[0]: [] for c in configs}
    with tempfile.TemporaryDirectory() as out:
        for _ in range(reps):
            for name, binary, sky in configs:
                cmd = [binary, 'study', '--example', '--sky', sky, '--time', '2026-03-20T12:00:00Z', '--threads', '1',
                       '--out', out]
                if perf:
                    r = subprocess.run([perf, 'stat', '-x,', '-e', 'task-clock'] + cmd, capture_output=True, text=True)
                    ms = [l.split(',')[0] for l in r.stderr.splitlines() if 'task-clock' in l]
                    cpu = float(ms[0]) / 1000.0 if ms else float('nan')
                else:
                    before = resource.getrusage(resource.RUSAGE_CHILDREN)
                    r = subprocess.run(cmd, capture_output=True, text=True)
                    after = resource.getrusage(resource.RUSAGE_CHILDREN)
                    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
                if r.returncode != 0:
                    print(f'study_cpu_ab: {name} failed ({r.returncode}): {r.stderr.strip()[-300:]}', file=sys.stderr)
                    return 1
                with open(os.path.join(out, 'summary.json')) as f:
                    study[name].append(json.load(f)['timings']['study_cpu_s'])
                process[name].append(cpu)
    first = configs[0][0]
    print(f'| configuration | process CPU min [s] | median [s] | × first (min / median) | study_cpu_s min [s] | median [s] | × first (min / median) |')
    print('|---|---|---|---|---|---|---|')
    for name, _, _ in configs:
        p, s = process[name], study[name]
        pf, sf = process[first], study[first]
        print(f'| {name} | {min(p):.3f} | {statistics.median(p):.3f} | {min(p)/min(pf):.2f} / {statistics.median(p)/statistics.median(pf):.2f} '
              f'| {min(s):.3f} | {statistics.median(s):.3f} | {min(s)/min(sf):.2f} / {statistics.median(s)/statistics.median(sf):.2f} |')
    print(f'\n{reps} interleaved repetitions; process CPU from {"perf stat task-clock" if perf else "getrusage"}.')
    return 0

if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
