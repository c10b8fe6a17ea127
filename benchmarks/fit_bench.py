#!/usr/bin/python3
"""Fit accuracy on ict-dev, stage by stage: runs `facexfer fit` on every case under several
configurations and scores each with ../shared/tools/score.py. Prints a markdown table.

usage: fit_bench.py [--bench DIR] [--template DIR] [--out DIR] [--binary PATH] [--only NAME ...]
"""
import argparse, json, os, subprocess, sys, time
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import name_of, read_obj_vertices  # noqa: E402

CONFIGS = [
    # name, uses ground-truth landmarks, extra fit arguments
    ('seed method, 68 true landmarks, nearest target vertex', True,
     ['--projection', 'vertex', '--rbf-levels', '0', '--icp-rounds', '0', '--landmark-regularization', '0', '--no-slide',
      '--no-relax', '--no-smooth']),
    ('seed method, 68 true landmarks, closest surface point', True,
     ['--rbf-levels', '0', '--icp-rounds', '0', '--landmark-regularization', '0', '--no-slide', '--no-relax', '--no-smooth']),
    ('+ dense RBF + ICP, 68 true landmarks', True, ['--no-slide', '--no-relax', '--no-smooth']),
    ('+ slide on the surface, 68 true landmarks', True, ['--no-relax', '--no-smooth']),
    ('+ relaxation + smoothing (full), 68 true landmarks', True, []),
    ('full, 9 manual landmarks (manual_landmarks.pp)', 'pp', []),
    ('full, automatic landmarks', False, []),
]



def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser()
    ap.add_argument('--bench', default=os.path.join(root, '..', 'shared', 'bench', 'ict-dev'))
    ap.add_argument('--template', default=os.path.join(root, '..', 'shared', 'data', 'ict-facekit', 'template'))
    ap.add_argument('--out', default=os.path.join(root, 'out', 'fit-bench'))
    ap.add_argument('--binary', default=os.path.join(root, 'build', 'facexfer'))
    ap.add_argument('--only', nargs='*', type=int, help='indices of configurations to run')
    a = ap.parse_args()
    scorer = os.path.join(a.bench, '..', '..', 'tools', 'score.py')
    cases = sorted(d for d in os.listdir(a.bench) if os.path.isfile(os.path.join(a.bench, d, 'case.json')))
    gt_dir = os.path.join(a.out, 'ground-truth-landmarks')
    os.makedirs(gt_dir, exist_ok=True)
    for c in cases:  # the case's 68 landmark vertices of gt_neutral.obj, as a landmark file
        cj = json.load(open(os.path.join(a.bench, c, 'case.json')))
        G = read_obj_vertices(os.path.join(a.bench, c, 'gt_neutral.obj'))
        L = cj['landmarks68_template_vertices']
        json.dump({'landmarks': {name_of(k): list(G[L[k]]) for k in range(68)}},
                  open(os.path.join(gt_dir, c + '.json'), 'w'))
    rows = []
    for i, (name, gt, extra) in enumerate(CONFIGS):
        if a.only and i not in a.only:
            continue
        out = os.path.join(a.out, 'config%d' % i)
        times, failed = [], []
        for c in cases:
            cj = json.load(open(os.path.join(a.bench, c, 'case.json')))
            args = [a.binary, 'fit', '--template', a.template, '--target', os.path.join(a.bench, c, cj['target']),
                    '--out', os.path.join(out, c), '-q', '--no-expressions', '--no-glb'] + extra
            if gt == 'pp':
                args += ['--target-landmarks', os.path.join(a.bench, c, 'manual_landmarks.pp')]
            elif gt:
                args += ['--target-landmarks', os.path.join(gt_dir, c + '.json')]
            t0 = time.time()
            p = subprocess.run(args, capture_output=True, text=True)
            times.append(time.time() - t0)
            if p.returncode != 0:
                failed.append(c)
                print('%s: %s failed: %s' % (name, c, p.stderr.strip()), file=sys.stderr)
        js = os.path.join(out, 'score.json')
        subprocess.run(['/usr/bin/python3', scorer, a.bench, a.template, out, '--json', js], capture_output=True, text=True)
        score = json.load(open(js))
        rows.append((name, score, float(np.median(times)), failed))
        print('%s: mean %.2f p95 %.2f flips %d' % (name, score['summary']['fit_mean_mm'], score['summary']['fit_p95_mm'],
                                                  score['summary']['flipped_face_triangles']), file=sys.stderr)
    print('| configuration | fit mean | fit p95 | folded triangles | median time per case |')
    print('|---|---|---|---|---|')
    for name, score, t, failed in rows:
        s = score['summary']
        print('| %s | %.2f mm | %.2f mm | %d | %.1f s |' % (name, s['fit_mean_mm'], s['fit_p95_mm'], s['flipped_face_triangles'], t))
    if rows:
        name, score, _, _ = rows[-1]
        print('\nper case (%s):\n' % name)
        print('| case | fit mean | floor mean | fit p95 | floor p95 | folds | landmark mean |')
        print('|---|---|---|---|---|---|---|')
        for r in score['cases']:
            if 'fit_mm' not in r:
                print('| %s | no output | | | | | |' % r['case'])
                continue
            f, fl = r['fit_mm'], r['floor_mm']
            print('| %s | %.2f | %.2f | %.2f | %.2f | %d | %s |' % (r['case'], f['mean'], fl['mean'], f['p95'], fl['p95'],
                  r['flipped_face_triangles'], '%.2f' % r['landmark_mean_mm'] if 'landmark_mean_mm' in r else '-'))
    return 0

if __name__ == '__main__':
    sys.exit(main())
