#!/usr/bin/python3
"""Accuracy on scans and heads of other origins: runs `facexfer batch` (automatic landmarks, all
expressions) over ../shared/bench/scan-dev, foreign-dev and ict-dev, scores scan-dev and ict-dev
with ../shared/tools/score.py (ground truth; fit_visible / fit_hidden for scan-like cases) and
every bench with ../shared/tools/score_foreign.py (inside-out triangles, surface distance, jaw).
Prints one markdown table per bench.

With --landmarks manual (the case's manual_landmarks.pp) or true68 (the ground truth's 68 iBUG
points: gt_neutral.obj at the case's landmarks68_template_vertices, in the target's frame;
--true-ids picks some of them, e.g. 17-67) the ground-truth benches are fitted with given
landmarks instead of detected ones: how far the fit gets with better landmarks.

With --validate the batches also write every .glb (fitted neutral with morph targets and
materials, overlay/target.glb) and each is run through the Khronos glTF validator
(tests/validator/validate.mjs); the counts are printed per bench.

usage: bench_scans.py [--benches scan-dev foreign-dev ict-dev] [--out DIR] [--binary PATH]
                      [--template DIR] [--bench-root DIR] [-j N] [--validate]
                      [--landmarks auto|manual|true68 [--true-ids A-B,C,...]] [-- EXTRA FIT OPTIONS]
"""
import argparse, json, os, subprocess, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import name_of, read_obj_vertices, split_extra  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, '..', 'shared')
SCORE = os.path.join(SHARED, 'tools', 'score.py')
SCORE_FOREIGN = os.path.join(SHARED, 'tools', 'score_foreign.py')
GROUND_TRUTH = {'scan-dev', 'ict-dev'}


def cases_of(bench_dir):
    """(name, target mesh) of every case folder (case.json names the target; default target.obj)."""
    out = []
    for d in sorted(os.listdir(bench_dir)):
        cj = os.path.join(bench_dir, d, 'case.json')
        if os.path.isfile(cj):
            out.append((d, os.path.join(bench_dir, d, json.load(open(cj)).get('target', 'target.obj'))))
    return out


def parse_ids(spec):
    """'0-16,30' -> [0, …, 16, 30]."""
    ids = []
    for part in spec.split(','):
        lo, _, hi = part.partition('-')
        ids += list(range(int(lo), int(hi or lo) + 1))
    return ids


def given_landmarks(bench_dir, name, kind, ids, out):
    """The landmark file a case is fitted with: '' (detect), its manual picks, or true points."""
    case_dir = os.path.join(bench_dir, name)
    if kind == 'auto':
        return ''
    if kind == 'manual':
        pp = os.path.join(case_dir, 'manual_landmarks.pp')
        return os.path.abspath(pp) if os.path.isfile(pp) else ''
    case = json.load(open(os.path.join(case_dir, 'case.json')))
    if 'landmarks68_template_vertices' not in case:
        return ''
    gt = read_obj_vertices(os.path.join(case_dir, 'gt_neutral.obj'))
    vertices = case['landmarks68_template_vertices']
    points = {name_of(k): gt[vertices[k]].tolist() for k in (ids if ids is not None else range(len(vertices)))}
    path = os.path.join(out, 'true_landmarks', name + '.json')
    os.makedirs(os.path.dirname(path), exist_ok=True)
    json.dump({'landmarks': points}, open(path, 'w'))
    return os.path.abspath(path)


def run_batch(binary, template, bench_dir, out, jobs, extra, glb, landmarks='auto', ids=None):
    os.makedirs(out, exist_ok=True)
    targets = os.path.join(out, 'targets.csv')
    with open(targets, 'w') as f:
        for name, mesh in cases_of(bench_dir):
            f.write('%s,%s,%s\n' % (os.path.abspath(mesh), given_landmarks(bench_dir, name, landmarks, ids, out), name))
    t0 = time.time()
    p = subprocess.run([binary, 'batch', '--targets', targets, '--out', out, '--template', template, '-j', str(jobs),
                        '--no-resume', '-q'] + ([] if glb else ['--no-glb', '--no-previews']) + extra,
                       capture_output=True, text=True)
    seconds = time.time() - t0
    if p.returncode not in (0, 3, 6):  # 3: some target flagged, 6: some failed (the summary says which)
        sys.exit('batch on %s failed (%d): %s' % (bench_dir, p.returncode, p.stderr.strip()))
    summary = json.load(open(os.path.join(out, 'summary.json')))
    return seconds, {t['name']: t for t in summary['rows']}


def score(script, bench_dir, template, out):
    js = os.path.join(out, os.path.basename(script).replace('.py', '.json'))
    p = subprocess.run(['/usr/bin/python3', script, bench_dir, template, out, '--json', js], capture_output=True, text=True)
    if p.returncode != 0 or not os.path.isfile(js):
        sys.exit('%s failed: %s' % (script, p.stderr.strip()))
    return {c['case']: c for c in json.load(open(js))['cases']}, json.load(open(js)).get('summary', {})


def validate(out, names):
    """Khronos validator counts over every .glb of the batch: (files, errors, warnings, infos, lines)."""
    wanted = [f for n in names for f in (os.path.join(out, n, n + '.glb'), os.path.join(out, n, 'overlay', 'target.glb'))]
    files = [f for f in wanted if os.path.isfile(f)]
    for f in wanted:
        if f not in files:
            print('glTF validator: missing %s' % f)
    p = subprocess.run(['node', os.path.join(ROOT, 'tests', 'validator', 'validate.mjs')] + files,
                       capture_output=True, text=True)
    counts = [len(wanted) - len(files), 0, 0]  # a missing file counts as an error
    for line in p.stdout.splitlines():
        parts = line.rsplit(': ', 1)
        if len(parts) == 2 and parts[1].endswith('hints'):
            nums = [int(x.split()[0]) for x in parts[1].split(', ')]
            for k in range(3):
                counts[k] += nums[k]
    return len(files), counts, p.stdout.strip()


def fmt(x, spec='%.2f'):
    return '-' if x is None else spec % x


def table(bench, gt, foreign, statuses):
    rows = []
    if gt is not None:
        rows.append('| case | status | fit mean / p95 | visible | hidden | 68 lm | flips | blink excess | expr. | inside-out | surf. mean / p95 | jaw gap |')
        rows.append('|---|---|---|---|---|---|---|---|---|---|---|---|')
    else:
        rows.append('| case | status | inside-out | surf. mean / p95 | folds | nose tip | jaw gap |')
        rows.append('|---|---|---|---|---|---|---|')
    for name in sorted(foreign):
        f = foreign[name]
        st = statuses.get(name, {}).get('status', '?')
        surf = f.get('surf_mm') or {}
        inv = f.get('inverted_on_target', {})
        inv = inv.get('total', inv) if isinstance(inv, dict) else inv
        if gt is not None:
            g = gt.get(name, {})
            fit, vis, hid = g.get('fit_mm', {}), g.get('fit_visible_mm'), g.get('fit_hidden_mm')
            rows.append('| %s | %s | %s / %s | %s | %s | %s | %s | %s | %s | %s | %s / %s | %s |' % (
                name, st, fmt(fit.get('mean')), fmt(fit.get('p95')), fmt(vis and vis['mean']), fmt(hid and hid['mean']),
                fmt(g.get('landmark_mean_mm')), g.get('flipped_face_triangles', '-'), fmt(g.get('blink_lid_gap_excess_mm')),
                '%s/%s' % (g.get('expressions_found', '-'), g.get('expressions_total', '-')), inv,
                fmt(surf.get('mean')), fmt(surf.get('p95')), fmt(f.get('jaw_gap_ratio'))))
        else:
            rows.append('| %s | %s | %s | %s / %s | %s | %s | %s |' % (
                name, st, inv, fmt(surf.get('mean')), fmt(surf.get('p95')), f.get('folds', '-'), fmt(f.get('nose_tip_mm')),
                fmt(f.get('jaw_gap_ratio'))))
    return '\n'.join(rows)


def main():
    argv, extra = split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser()
    ap.add_argument('--benches', nargs='*', default=['scan-dev', 'foreign-dev', 'ict-dev'])
    ap.add_argument('--out', default=os.path.join(ROOT, 'out', 'scan-bench'))
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'facexfer'))
    ap.add_argument('--template', default=os.path.join(SHARED, 'data', 'ict-facekit', 'template'))
    ap.add_argument('--bench-root', default=os.path.join(SHARED, 'bench'),
                    help='folder holding the bench folders (e.g. the turned copies rotation_bench.py makes)')
    ap.add_argument('-j', type=int, default=2)
    ap.add_argument('--validate', action='store_true', help='write every .glb and run the Khronos glTF validator')
    ap.add_argument('--landmarks', choices=['auto', 'manual', 'true68'], default='auto',
                    help='detect landmarks, or fit the ground-truth benches with their manual or true ones')
    ap.add_argument('--true-ids', help='with --landmarks true68: only these iBUG ids, e.g. 0-16,27-67')
    a = ap.parse_args(argv)
    ids = parse_ids(a.true_ids) if a.true_ids else None
    for bench in a.benches:
        bench_dir = os.path.join(a.bench_root, bench)
        out = os.path.join(a.out, bench)
        seconds, statuses = run_batch(a.binary, a.template, bench_dir, out, a.j, extra, a.validate,
                                     a.landmarks if bench in GROUND_TRUTH else 'auto', ids)
        gt, summary = score(SCORE, bench_dir, a.template, out) if bench in GROUND_TRUTH else (None, {})
        foreign, _ = score(SCORE_FOREIGN, bench_dir, a.template, out)
        print('\n### %s (%d cases, %.0f s with -j %d)\n' % (bench, len(foreign), seconds, a.j))
        print(table(bench, gt, foreign, statuses))
        if a.validate:
            files, (errors, warnings, infos), _ = validate(out, sorted(statuses))
            print('\nglTF validator: %d .glb files, %d errors, %d warnings, %d infos' % (files, errors, warnings, infos))
        if summary:
            print('\nsummary: ' + json.dumps({k: round(v, 3) if isinstance(v, float) else v for k, v in summary.items()}))
        sys.stdout.flush()


if __name__ == '__main__':
    main()
