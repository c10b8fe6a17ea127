#!/usr/bin/python3
"""Automatic-landmark accuracy on ict-dev: runs `facexfer landmarks` on every case (and on the
ICT template) and compares with the ground truth: the case's 68 template landmark vertices taken
from gt_neutral.obj. Errors in mm of the template frame (target units / case scale, cm -> mm).

usage: landmarks_bench.py [--bench DIR] [--template DIR] [--out DIR] [--binary PATH] [-- extra args]
"""
import argparse, json, os, subprocess, sys, time
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import NAMED, name_of, read_obj_vertices  # noqa: E402




def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser()
    ap.add_argument('--bench', default=os.path.join(root, '..', 'shared', 'bench', 'ict-dev'))
    ap.add_argument('--template', default=os.path.join(root, '..', 'shared', 'data', 'ict-facekit', 'template'))
    ap.add_argument('--out', default=os.path.join(root, 'out', 'landmarks-bench'))
    ap.add_argument('--binary', default=os.path.join(root, 'build', 'facexfer'))
    ap.add_argument('extra', nargs='*')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    vi = json.load(open(os.path.join(a.template, '..', 'FaceXModel', 'vertex_indices.json')))['idx_to_landmark_verts']
    cases = sorted(d for d in os.listdir(a.bench) if os.path.isfile(os.path.join(a.bench, d, 'case.json')))
    rows, per_point, times, failed = [], {n: [] for n, _ in NAMED}, [], []
    jobs = [('ict-template', os.path.join(a.template, 'neutral.obj'), read_obj_vertices(os.path.join(a.template, 'neutral.obj')), 1.0, vi)]
    for c in cases:
        cj = json.load(open(os.path.join(a.bench, c, 'case.json')))
        jobs.append((c, os.path.join(a.bench, c, cj['target']), read_obj_vertices(os.path.join(a.bench, c, 'gt_neutral.obj')),
                     cj['similarity']['scale'], cj['landmarks68_template_vertices']))
    for name, target, gtV, scale, L in jobs:
        out = os.path.join(a.out, name)
        os.makedirs(out, exist_ok=True)
        gt_path = os.path.join(out, 'ground_truth.json')
        json.dump({'landmarks': {name_of(k): list(gtV[L[k]]) for k in range(68)}}, open(gt_path, 'w'))
        t0 = time.time()
        p = subprocess.run([a.binary, 'landmarks', target, '-o', os.path.join(out, 'landmarks.json'),
                            '--overlay', os.path.join(out, 'overlay.png'), '--reference', gt_path, '-q'] + a.extra,
                           capture_output=True, text=True)
        dt = time.time() - t0
        if p.returncode != 0:
            failed.append((name, p.stderr.strip()))
            print('%-22s FAILED: %s' % (name, p.stderr.strip()))
            continue
        times.append(dt)
        pts = json.load(open(os.path.join(out, 'landmarks.json')))['landmarks']
        mm = 10.0 / scale
        errs = {}
        for k in range(68):
            n = name_of(k)
            if n in pts:
                errs[n] = float(np.linalg.norm(np.array(pts[n]['xyz']) - gtV[L[k]]) * mm)
        named = [errs.get(n, float('nan')) for n, _ in NAMED]
        for (n, _), e in zip(NAMED, named):
            per_point[n].append(e)
        all68 = list(errs.values())
        rows.append((name, named, np.mean(all68) if all68 else float('nan'), len(errs), dt))
    print('\nper case: error of the 9 named points (mm, template frame)')
    hdr = '%-22s' % 'case' + ''.join('%8s' % n.replace('right_', 'r_').replace('left_', 'l_').replace('mouth_corner', 'mouth')
                                       .replace('_eye', 'eye').replace('subnasale', 'subnas')[:8] for n, _ in NAMED)
    print(hdr + '    mean9   max9  mean68  found  time')
    for name, named, m68, nfound, dt in rows:
        v = np.array(named)
        print('%-22s' % name + ''.join('%8.2f' % e for e in v) + '  %7.2f %6.2f %7.2f %5d %5.1fs' %
              (np.nanmean(v), np.nanmax(v), m68, nfound, dt))
    print('%-22s' % 'mean' + ''.join('%8.2f' % np.nanmean(per_point[n]) for n, _ in NAMED))
    if times:
        print('median time per mesh: %.2f s' % float(np.median(times)))
    if failed:
        print('failed:', failed)
    json.dump({'rows': [{'case': r[0], 'named_mm': dict(zip([n for n, _ in NAMED], r[1])), 'mean68_mm': r[2], 'found': r[3], 'seconds': r[4]} for r in rows],
               'failed': failed}, open(os.path.join(a.out, 'summary.json'), 'w'), indent=1)
    return 1 if failed else 0

if __name__ == '__main__':
    sys.exit(main())
