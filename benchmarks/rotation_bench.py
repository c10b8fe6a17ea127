#!/usr/bin/python3
"""Robustness to a rigid motion of the input: the same benches once as they are and once turned
by a small rotation (default 2° about the (1, 1, 1) axis through each target's centroid; ground
truth, similarity, nose tip and manual landmarks turned with it, so the scorers still apply).
A method that only depends on the surface gives the same result up to that rotation; what
differs is the run-to-run spread a user sees on their own scans.

Runs bench_scans.py on both (automatic landmarks, expressions off) and prints per case: the
difference of the fitted similarities after the rotation is taken out (angle, scale), the
mean drift of the fitted 68 landmarks (mm), and visible fit and inside-out triangles of both
runs.

usage: rotation_bench.py [--benches scan-dev foreign-dev] [--degrees 2] [--work DIR]
                         [-- EXTRA FIT OPTIONS]
Both runs read copies (the first turned by the identity, so a PLY target is read as the same
OBJ in both); the copies and both outputs go to --work (default: a new temporary folder).
"""
import argparse, json, os, subprocess, sys, tempfile
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, '..', 'shared')
sys.path.insert(0, os.path.join(SHARED, 'tools'))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from score_foreign import UNIT_MM, read_ply  # noqa: E402  (the benches' units and binary PLY)
from bench_common import read_obj_vertices, split_extra  # noqa: E402


def rotation(degrees, axis=(1, 1, 1)):
    """Rotation by `degrees` about `axis` (default (1, 1, 1); Rodrigues)."""
    a = np.array(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    t = np.radians(degrees)
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K


def turn_obj(src, dst, Q, c):
    """Copy of OBJ `src` with its positions turned about c and its normals turned."""
    out = []
    for line in open(src, errors='replace'):
        if line.startswith(('v ', 'vn ')):
            p = line.split()
            x = np.array([float(t) for t in p[1:4]])
            y = Q @ (x - c) + c if p[0] == 'v' else Q @ x
            out.append('%s %.9g %.9g %.9g%s\n' % (p[0], y[0], y[1], y[2], ''.join(' ' + t for t in p[4:])))
        else:
            out.append(line)
    with open(dst, 'w') as f:
        f.writelines(out)


def turn_bench(src, dst, Q):
    """A turned copy of bench folder `src` in `dst` (PLY targets written as OBJ)."""
    for case in sorted(os.listdir(src)):
        cd, od = os.path.join(src, case), os.path.join(dst, case)
        if not os.path.isfile(os.path.join(cd, 'case.json')):
            continue
        os.makedirs(od, exist_ok=True)
        c = json.load(open(os.path.join(cd, 'case.json')))
        target = c.get('target', 'target.obj')
        if target.endswith('.ply'):
            V, F = read_ply(os.path.join(cd, target))
            centre = V.mean(0)
            with open(os.path.join(od, 'target.obj'), 'w') as f:
                f.writelines('v %.9g %.9g %.9g\n' % tuple(v) for v in (V - centre) @ Q.T + centre)
                f.writelines('f %d %d %d\n' % tuple(t + 1) for t in F)
            c['target'] = 'target.obj'
        else:
            centre = read_obj_vertices(os.path.join(cd, target)).mean(0)
            turn_obj(os.path.join(cd, target), os.path.join(od, target), Q, centre)
        if os.path.isfile(os.path.join(cd, 'gt_neutral.obj')):
            turn_obj(os.path.join(cd, 'gt_neutral.obj'), os.path.join(od, 'gt_neutral.obj'), Q, centre)
        c['turned_about'] = centre.tolist()  # the centre of the turn, for comparing the runs
        turn = lambda p: (Q @ (np.array(p) - centre) + centre).tolist()
        if 'similarity' in c:
            s = c['similarity']
            s['rotation'] = (Q @ np.array(s['rotation'])).tolist()
            s['translation'] = turn(s['translation'])
        if 'nose_tip' in c:
            c['nose_tip'] = turn(c['nose_tip'])
        if 'manual_landmarks' in c:
            c['manual_landmarks'] = {n: turn(p) for n, p in c['manual_landmarks'].items()}
        json.dump(c, open(os.path.join(od, 'case.json'), 'w'), indent=1)


def landmark_drift_mm(a, b, Q, centre, mm):
    """Mean distance of the fitted landmarks of run a and run b, b's turned back about `centre`."""
    A, B = json.load(open(a))['landmarks'], json.load(open(b))['landmarks']
    names = [n for n in A if A[n] and B.get(n)]
    if not names:
        return None
    PA = np.array([A[n]['xyz'] for n in names])
    PB = (np.array([B[n]['xyz'] for n in names]) - centre) @ Q + centre
    return float(np.linalg.norm(PA - PB, axis=1).mean() * mm)


def main():
    argv, extra = split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser()
    ap.add_argument('--benches', nargs='*', default=['scan-dev', 'foreign-dev'])
    ap.add_argument('--degrees', type=float, default=2.0)
    ap.add_argument('--work', default=None)
    a = ap.parse_args(argv)
    work = a.work or tempfile.mkdtemp(prefix='facexfer-rotation-')
    Q = rotation(a.degrees)
    # Both runs read copies made the same way (a PLY target becomes an OBJ in both), the first
    # turned by the identity.
    for bench in a.benches:
        turn_bench(os.path.join(SHARED, 'bench', bench), os.path.join(work, 'as-is', bench), np.eye(3))
        turn_bench(os.path.join(SHARED, 'bench', bench), os.path.join(work, 'turned', bench), Q)
    runs = {'as is': (os.path.join(work, 'as-is'), os.path.join(work, 'out')),
            'turned': (os.path.join(work, 'turned'), os.path.join(work, 'out-turned'))}
    for label, (root, out) in runs.items():
        p = subprocess.run(['/usr/bin/python3', os.path.join(ROOT, 'benchmarks', 'bench_scans.py'), '--benches'] +
                           a.benches + ['--bench-root', root, '--out', out, '--', '--no-expressions'] + extra,
                           capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit('bench_scans.py (%s) failed: %s' % (label, p.stderr.strip() or p.stdout.strip()[-400:]))
    base, turned = runs['as is'][1], runs['turned'][1]
    for bench in a.benches:
        score = lambda out, name: {c['case']: c for c in json.load(open(os.path.join(out, bench, name)))['cases']} \
            if os.path.isfile(os.path.join(out, bench, name)) else {}
        gt0, gt1 = score(base, 'score.json'), score(turned, 'score.json')
        fo0, fo1 = score(base, 'score_foreign.json'), score(turned, 'score_foreign.json')
        print('\n### %s turned by %g°\n' % (bench, a.degrees))
        print('| case | similarity Δ angle / scale | fitted landmarks drift | visible fit as is / turned | inside-out as is / turned |')
        print('|---|---|---|---|---|')
        for case in sorted(fo0):
            r0, r1 = (os.path.join(out, bench, case, 'report.json') for out in (base, turned))
            if not (os.path.isfile(r0) and os.path.isfile(r1)):
                print('| %s | failed | | | |' % case)
                continue
            A, B = json.load(open(r0)), json.load(open(r1))
            Ra, Rb = np.array(A['similarity']['rotation']), Q.T @ np.array(B['similarity']['rotation'])
            angle = np.degrees(np.arccos(np.clip((np.trace(Ra.T @ Rb) - 1) / 2, -1, 1)))
            scale = 100 * (B['similarity']['scale'] / A['similarity']['scale'] - 1)
            c = json.load(open(os.path.join(work, 'turned', bench, case, 'case.json')))
            mm = c['unit_mm'] if 'unit_mm' in c else UNIT_MM[c['units']]
            drift = landmark_drift_mm(*(os.path.join(out, bench, case, 'landmarks.json') for out in (base, turned)), Q,
                                      np.array(c['turned_about']), mm)
            vis = lambda g: '%.2f' % g[case]['fit_visible_mm']['mean'] if case in g and 'fit_visible_mm' in g[case] else '-'
            inv = lambda f: str(f.get(case, {}).get('inverted_on_target', '-'))
            print('| %s | %.2f° / %+.2f %% | %s mm | %s / %s | %s / %s |' % (
                case, angle, scale, '-' if drift is None else '%.2f' % drift, vis(gt0), vis(gt1), inv(fo0), inv(fo1)))
    print('\n(work folder: %s)' % work)


if __name__ == '__main__':
    main()
