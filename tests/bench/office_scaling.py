#!/usr/bin/env python3
"""Scaling table of the study transfer on the office floor in a city block (references/scenes/make_office.py):
CPU time and peak memory of `daylight transfer` (CIE overcast sky, study defaults unless the case says
otherwise) against the sensor count (grid spacing), the triangle count (ground cell) and the bounce count,
each with its error against the brute-force path tracer on a fixed subset of 200 sensors.

A benchmark (prints a table; never asserts a time). Usage:
  office_scaling.py DAYLIGHT_EXE WORK_DIR [--reference-paths N] [--cases base,sensors,triangles,bounces]
(further case groups: importance, knobs)
The reference (200 sensors, N paths, 40 reflections) is computed once into WORK_DIR/ref200_N.csv and reused;
each case runs the full grid (time, memory) and takes the error from its rows of the subset; a case with
another grid runs the 200-sensor subset again (the bounce mesh is refined around the sensors' bounding box
in both; the vertex sides computed follow the sensors' importance, --side-importance, so that error is of
a 200-sensor run).
Error: over sensors with DF >= 0.5 % (E >= 0.005 Dv), mean signed and mean absolute relative error of E,
beside the reference's own mean relative standard error (the floor of what the table can show)."""
import csv, os, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
MAKE_OFFICE = os.path.join(HERE, '..', '..', 'references', 'scenes', 'make_office.py')
SKY = ['--sky', 'cie-overcast', '--sun-altitude', '45', '--sun-azimuth', '180']


def run(cmd):
    """Runs cmd; returns (CPU s, wall s, peak resident MB) of that child alone."""
    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.time() - t0
    err = p.stderr.read().decode()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit('failed (%s): %s\n%s' % (os.waitstatus_to_exitcode(status), ' '.join(cmd), err))
    return ru.ru_utime + ru.ru_stime, wall, ru.ru_maxrss / 1024.0


def load(path):
    return [r for r in csv.DictReader(l for l in open(path) if not l.startswith('#'))]


def dv_of(path):
    for l in open(path):
        if l.startswith('# sky') and 'Dv = ' in l:
            return float(l.split('Dv = ')[1].split(' ')[0])
    sys.exit('no Dv in ' + path)


def scene(work, cell, spacing):
    d = os.path.join(work, 'office_c%g_s%g' % (cell, spacing))
    if not os.path.exists(os.path.join(d, 'office.obj')):
        subprocess.run([sys.executable, MAKE_OFFICE, d, str(cell), str(spacing)], check=True, stdout=subprocess.DEVNULL)
    return d


def subset(work, base):
    path = os.path.join(work, 'sub200.csv')
    if not os.path.exists(path):
        rows = open(os.path.join(base, 'office_sensors.csv')).read().split('\n')
        body = [r for r in rows[1:] if r]
        open(path, 'w').write(rows[0] + '\n' + '\n'.join(body[::43][:200]) + '\n')
    return path


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    exe, work = sys.argv[1], sys.argv[2]
    paths, cases = 200000, 'base,sensors,triangles,bounces'
    args = sys.argv[3:]
    for i, a in enumerate(args):
        if a == '--reference-paths': paths = int(args[i + 1])
        if a == '--cases': cases = args[i + 1]
    os.makedirs(work, exist_ok=True)
    base = scene(work, 2.0, 0.25)
    sub = subset(work, base)
    ref_path = os.path.join(work, 'ref200_%d.csv' % paths)
    if not os.path.exists(ref_path):
        cpu, wall, _ = run([exe, 'transfer', os.path.join(base, 'office.obj'), '--up', 'z', '--sensors', sub] + SKY +
                           ['--reference', '--paths', str(paths), '--reference-bounces', '40', '--seed', '5', '--quiet',
                            '--csv', ref_path])
        print('reference: 200 sensors, %d paths, 40 reflections: %.0f s CPU' % (paths, cpu), flush=True)
    ref = load(ref_path)
    dv = dv_of(ref_path)

    table = []
    want = cases.split(',')
    if 'base' in want: table.append(('defaults', 2.0, 0.25, []))
    if 'sensors' in want:
        table += [('sensors 0.75 m grid', 2.0, 0.75, []), ('sensors 0.125 m grid', 2.0, 0.125, [])]
    if 'triangles' in want:
        table += [('ground cell 0.5 m', 0.5, 0.25, []), ('ground cell 0.25 m', 0.25, 0.25, [])]
    if 'bounces' in want:
        table += [('bounces 2', 2.0, 0.25, ['--bounces', '2']), ('bounces 4', 2.0, 0.25, ['--bounces', '4'])]
    if 'importance' in want:  # the bounce mesh's side importance budget (default 1e-5)
        table += [('side importance 0', 2.0, 0.25, ['--side-importance', '0']),
                  ('side importance 1e-6', 2.0, 0.25, ['--side-importance', '1e-6']),
                  ('side importance 1e-4', 2.0, 0.25, ['--side-importance', '1e-4']),
                  ('side importance 1e-3', 2.0, 0.25, ['--side-importance', '1e-3'])]
    if 'knobs' in want:
        table += [('gather rays 512', 2.0, 0.25, ['--gather-rays', '512']),
                  ('gather rays 8192', 2.0, 0.25, ['--gather-rays', '8192']),
                  ('max edge angle 5°', 2.0, 0.25, ['--max-edge-angle', '5']),
                  ('max edge angle 20°', 2.0, 0.25, ['--max-edge-angle', '20']),
                  ('far vertex rays all', 2.0, 0.25, ['--far-vertex-rays', 'all'])]
    print('| case | sensors | triangles | CPU s | wall s | peak MB | bias % | mean abs % | worst % | ref SE % |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    for name, cell, spacing, extra in table:
        d = scene(work, cell, spacing)
        obj = os.path.join(d, 'office.obj')
        sensors = os.path.join(d, 'office_sensors.csv')
        n = sum(1 for _ in open(sensors)) - 1
        tris = sum(1 for l in open(obj) if l.startswith('f ')) * 2
        out = os.path.join(work, 'full.csv')
        cpu, wall, mb = run([exe, 'transfer', obj, '--up', 'z', '--sensors', sensors] + SKY + extra + ['--quiet', '--csv', out])
        if spacing == 0.25:  # the subset's rows of the full run (the side importance depends on all the sensors)
            got = load(out)[::43][:200]
        else:
            out = os.path.join(work, 'sub.csv')
            run([exe, 'transfer', obj, '--up', 'z', '--sensors', sub] + SKY + extra + ['--quiet', '--csv', out])
            got = load(out)
        rel, se = [], []
        for g, r in zip(got, ref):
            e = float(r['total_lx'])
            if e < 0.005 * dv: continue
            rel.append((float(g['total_lx']) - e) / e)
            se.append(float(r['standard_error_lx']) / e)
        print('| %s | %d | %d | %.1f | %.1f | %.0f | %+.2f | %.2f | %.2f | %.2f |' % (
            name, n, tris, cpu, wall, mb, 100 * sum(rel) / len(rel), 100 * sum(abs(x) for x in rel) / len(rel),
            100 * max(abs(x) for x in rel), 100 * sum(se) / len(se)), flush=True)


if __name__ == '__main__':
    main()
