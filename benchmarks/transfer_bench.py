#!/usr/bin/python3
"""Expression transfer, batch and auto-versus-manual comparison on ict-dev.

Runs `facexfer batch` over the ict-dev cases (automatic landmarks; -j 1 and -j 2), scores the
outputs with ../shared/tools/score.py (fit, folds, expression error, motion error, blink), runs
the same with ground-truth landmarks for both transfer modes, `facexfer compare` with the
ground-truth landmarks as the manual side, and a 60-target batch (six cases repeated under other
names) for memory. Prints markdown tables.

usage: transfer_bench.py [--bench DIR] [--template DIR] [--out DIR] [--binary PATH] [--skip-60]
"""
import argparse, json, os, re, statistics, subprocess, sys, time
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import NAMED, name_of, read_obj_vertices  # noqa: E402


def timed(args):
    """Runs args under GNU time: (exit code, wall seconds, peak RSS in MiB, output)."""
    t0 = time.time()
    p = subprocess.run(['/usr/bin/time', '-v'] + args, capture_output=True, text=True)
    wall = time.time() - t0
    m = re.search(r'Maximum resident set size \(kbytes\): (\d+)', p.stderr)
    return p.returncode, wall, (int(m.group(1)) / 1024 if m else float('nan')), p.stdout + p.stderr


def score(scorer, bench, template, out):
    j = out + '.score.json'
    subprocess.run(['/usr/bin/python3', scorer, bench, template, out, '--json', j], check=True, capture_output=True)
    return json.load(open(j))


def write_list(path, rows):
    with open(path, 'w') as f:
        f.write('mesh,landmarks,name\n')
        for mesh, lm, name in rows:
            f.write('%s,%s,%s\n' % (mesh, lm, name))


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser()
    ap.add_argument('--bench', default=os.path.join(root, '..', 'shared', 'bench', 'ict-dev'))
    ap.add_argument('--template', default=os.path.join(root, '..', 'shared', 'data', 'ict-facekit', 'template'))
    ap.add_argument('--out', default=os.path.join(root, 'out', 'transfer-bench'))
    ap.add_argument('--binary', default=os.path.join(root, 'build', 'facexfer'))
    ap.add_argument('--skip-60', action='store_true', help='skip the 60-target memory batch')
    a = ap.parse_args()
    scorer = os.path.join(a.bench, '..', '..', 'tools', 'score.py')
    cases = sorted(d for d in os.listdir(a.bench) if os.path.isfile(os.path.join(a.bench, d, 'case.json')))
    info = {c: json.load(open(os.path.join(a.bench, c, 'case.json'))) for c in cases}
    target = {c: os.path.join(a.bench, c, info[c]['target']) for c in cases}
    os.makedirs(a.out, exist_ok=True)
    gt = {}
    for c in cases:
        G = read_obj_vertices(os.path.join(a.bench, c, 'gt_neutral.obj'))
        L = info[c]['landmarks68_template_vertices']
        gt[c] = os.path.join(a.out, 'gt-' + c + '.json')
        json.dump({'landmarks': {name_of(k): list(G[L[k]]) for k in range(68)}}, open(gt[c], 'w'))
    subprocess.run(['rm', '-rf'] + [os.path.join(a.out, d) for d in ('auto-j1', 'auto-j2', 'gt-similarity', 'gt-local', 'compare', 'sixty')])

    # 1. Batch, automatic landmarks, -j 1 and -j 2.
    write_list(os.path.join(a.out, 'auto.csv'), [(target[c], '', c) for c in cases])
    runs = {}
    for j in (1, 2):
        out = os.path.join(a.out, 'auto-j%d' % j)
        code, wall, rss, log = timed([a.binary, 'batch', '--targets', os.path.join(a.out, 'auto.csv'), '--out', out, '-j', str(j), '-q'])
        rows = json.load(open(os.path.join(out, 'summary.json')))['rows']
        runs[j] = (code, wall, rss, statistics.median(r['seconds'] for r in rows))
    s = score(scorer, a.bench, a.template, os.path.join(a.out, 'auto-j2'))
    print('## Batch of the %d ict-dev cases, automatic landmarks\n' % len(cases))
    print('| -j | wall | per target (median) | peak memory | exit |')
    print('|---|---|---|---|---|')
    for j, (code, wall, rss, med) in runs.items():
        print('| %d | %.1f s | %.1f s | %.0f MiB | %d |' % (j, wall, med, rss, code))
    print('\nthroughput -j 2 / -j 1: %.2fx\n' % (runs[1][1] / runs[2][1]))

    def table(title, s):
        print('### ' + title + '\n')
        print('| case | fit mean | fit p95 | folds | expr mean | expr − fit | motion | blink gap excess | expressions |')
        print('|---|---|---|---|---|---|---|---|---|')
        for r in s['cases']:
            if 'error' in r:
                print('| %s | %s |' % (r['case'], r['error'])); continue
            ex = r.get('expr_mean_mm', float('nan'))
            blink = max((v.get('lid_gap_mm', 0) - v.get('lid_gap_gt_mm', 0)) for v in r['expressions'].values() if v and 'lid_gap_mm' in v) \
                if any(v and 'lid_gap_mm' in v for v in r['expressions'].values()) else float('nan')
            print('| %s | %.2f | %.2f | %d | %.2f | %+.2f | %.1f%% | %.2f | %d/%d |' % (
                r['case'], r['fit_mm']['mean'], r['fit_mm']['p95'], r['flipped_face_triangles'], ex,
                ex - r['fit_mm']['mean'], 100 * r.get('expr_motion_rel', float('nan')), blink,
                r.get('expressions_found', 0), r.get('expressions_total', 0)))
        sm = s['summary']
        print('| **mean** | %.2f | %.2f | %d | %.2f | %+.2f | %.1f%% | | |\n' % (
            sm['fit_mean_mm'], sm['fit_p95_mm'], sm['flipped_face_triangles'], sm.get('expr_mean_mm', float('nan')),
            sm.get('expr_mean_mm', float('nan')) - sm['fit_mean_mm'], 100 * sm.get('expr_motion_rel', float('nan'))))

    table('Automatic landmarks, similarity transfer (default)', s)

    # 2. Ground-truth landmarks, both transfer modes.
    write_list(os.path.join(a.out, 'gt.csv'), [(target[c], gt[c], c) for c in cases])
    for mode in ('similarity', 'local'):
        out = os.path.join(a.out, 'gt-' + mode)
        subprocess.run([a.binary, 'batch', '--targets', os.path.join(a.out, 'gt.csv'), '--out', out, '-j', '2', '-q',
                        '--transfer', mode])
        table('Ground-truth landmarks, %s transfer' % mode, score(scorer, a.bench, a.template, out))

    # 3. compare: automatic against the ground-truth ("manual") landmarks, in template-frame mm.
    out = os.path.join(a.out, 'compare')
    subprocess.run([a.binary, 'compare', '--targets', os.path.join(a.out, 'gt.csv'), '--out', out, '-q'])
    print('## Automatic against manual (ground-truth) landmarks: `facexfer compare`\n')
    def compare_table(field, mean_field, tail_header, tail_cells):
        """One row per case: `field` of each named landmark (template-frame mm), then the extras."""
        print('| case | ' + ' | '.join(n for n, _ in NAMED) + ' | ' + ' | '.join(tail_header) + ' |')
        print('|---|' + '---|' * (len(NAMED) + len(tail_header)))
        per = {n: [] for n, _ in NAMED}
        for c in cases:
            p = os.path.join(out, c, 'compare.json')
            if not os.path.exists(p):
                print('| %s | failed |' % c); continue
            r = json.load(open(p))
            mm = 10.0 / info[c]['similarity']['scale']  # target units -> template cm -> mm
            cells = []
            for n, _ in NAMED:
                d = r['landmarks'].get(n, {}).get(field)
                cells.append('%.2f' % (d * mm) if d is not None else '-')
                if d is not None:
                    per[n].append(d * mm)
            print('| %s | %s | %.2f | %s' % (c, ' | '.join(cells), r[mean_field] * mm, tail_cells(r, mm)))
        print('| **mean** | ' + ' | '.join('%.2f' % np.mean(per[n]) if per[n] else '-' for n, _ in NAMED) +
              ' |' * len(tail_header) + ' |\n')

    compare_table('distance', 'landmark_mean', ['68-pt mean', '% IOD', 'neutrals mean/max', 'expressions mean/max'],
                  lambda r, mm: '%.1f | %.2f / %.2f | %.2f / %.2f |' % (
                      r['landmark_mean_percent_iod'], r['neutral_distance']['mean'] * mm, r['neutral_distance']['max'] * mm,
                      r['expression_distance']['mean'] * mm, r['expression_distance']['max'] * mm))
    print('The same, for the automatic fit\'s refined points (the template\'s landmarks on the fitted neutral):\n')
    compare_table('fitted_distance', 'fitted_landmark_mean', ['68-pt mean'], lambda r, mm: '')

    # 4. Memory: 6 targets against 60 (the first six cases under ten names each).
    if not a.skip_60:
        six = cases[:6]
        out6, out60 = os.path.join(a.out, 'sixty', 'six'), os.path.join(a.out, 'sixty', 'sixty')
        os.makedirs(os.path.dirname(out6), exist_ok=True)
        write_list(out6 + '.csv', [(target[c], '', c) for c in six])
        write_list(out60 + '.csv', [(target[c], '', '%s-%02d' % (c, i)) for i in range(10) for c in six])
        print('## Memory: batch -j 2 of 6 and of 60 targets\n')
        print('| targets | wall | per target | peak memory | exit |')
        print('|---|---|---|---|---|')
        for n, o in ((6, out6), (60, out60)):
            code, wall, rss, _ = timed([a.binary, 'batch', '--targets', o + '.csv', '--out', o, '-j', '2', '-q'])
            print('| %d | %.0f s | %.2f s | %.0f MiB | %d |' % (n, wall, wall / n, rss, code))


if __name__ == '__main__':
    main()
