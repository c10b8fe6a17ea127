#!/usr/bin/python3
"""Performance of the whole pipeline, measured: per stage, scaling with target size, batch
throughput. Prints markdown tables (machine, medians, peak memory, fitted slopes).

  1. Per stage (report.json timings) on every ict-dev case, automatic landmarks, 53 expressions,
     all outputs; and the 49k-vertex ict-01 five times (median).
  2. Scaling: ict-04's target midpoint-subdivided by code to 29k ... 1.9M vertices (the same
     surface), fitted with automatic landmarks; time and peak memory per size, and the slope k of
     time ∝ size^k per stage (least squares in log-log over the sizes ≥ 29k); and the 1.9M mesh
     cropped to its front 1M vertices, fitted three times (the 1M goal measured, not interpolated).
  3. Batch throughput, -j 1 against -j 2, the ict-dev cases twice under other names.

usage: perf_bench.py [--bench DIR] [--out DIR] [--binary PATH] [--max-level N] [--repeats N]
"""
import argparse, json, os, re, statistics, subprocess, sys, time
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import read_obj_vertices  # noqa: E402

STAGES = ['read_clean', 'landmarks', 'similarity', 'rbf_landmarks', 'rbf_dense', 'projection', 'slide', 'relaxation', 'smoothing', 'transfer',
          'write_expressions', 'write_glb_landmarks', 'preview', 'total']


def timed(args):
    t0 = time.time()
    p = subprocess.run(['/usr/bin/time', '-v'] + args, capture_output=True, text=True)
    m = re.search(r'Maximum resident set size \(kbytes\): (\d+)', p.stderr)
    return p.returncode, time.time() - t0, int(m.group(1)) / 1024 if m else float('nan'), p.stderr


def read_faces(path):
    F = []
    with open(path) as f:
        for line in f:
            if line.startswith('f '):
                idx = [int(t.split('/')[0]) - 1 for t in line.split()[1:]]
                for k in range(1, len(idx) - 1):
                    F.append((idx[0], idx[k], idx[k + 1]))
    return np.array(F, dtype=np.int64)


def subdivide(V, F):
    """One 1:4 midpoint subdivision (same surface, 4x the triangles)."""
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    uniq, inv = np.unique(E, axis=0, return_inverse=True)
    mid = len(V) + inv.reshape(3, -1).T  # per face: midpoints of edges 01, 12, 20
    V2 = np.vstack([V, 0.5 * (V[uniq[:, 0]] + V[uniq[:, 1]])])
    a, b, c = F[:, 0], F[:, 1], F[:, 2]
    m01, m12, m20 = mid[:, 0], mid[:, 1], mid[:, 2]
    F2 = np.vstack([np.c_[a, m01, m20], np.c_[m01, b, m12], np.c_[m20, m12, c], np.c_[m01, m12, m20]])
    return V2, F2


def write_obj(path, V, F):
    with open(path, 'w') as f:
        f.write(''.join('v %.9g %.9g %.9g\n' % tuple(v) for v in V))
        f.write(''.join('f %d %d %d\n' % tuple(t) for t in F + 1))


def fit(binary, target, out, cache, extra=()):
    code, wall, rss, err = timed([binary, 'fit', '--target', target, '--out', out, '-q', '--cache-dir', cache] + list(extra))
    if code != 0:
        raise RuntimeError('fit %s failed: %s' % (target, err[-500:]))
    return json.load(open(os.path.join(out, 'report.json')))['seconds'], wall, rss


def million_target(a, V, F, case, cache, count=1000000, repeats=3):
    """Crops (V, F) to the `count` vertices farthest along the face's forward direction (from the
    case's true similarity), writes it, fits it `repeats` times; prints the median."""
    forward = np.array(case['similarity']['rotation']) @ np.array([0.0, 0.0, 1.0])
    proj = (V - V.mean(axis=0)) @ forward
    keep = proj >= np.sort(proj)[len(V) - count]
    faces = F[keep[F].all(axis=1)]
    used = np.unique(faces)
    remap = np.full(len(V), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    path = os.path.join(a.out, 'million.obj')
    if not os.path.exists(path):
        write_obj(path, V[used], remap[faces])
    runs = [fit(a.binary, path, os.path.join(a.out, 'million-out'), cache) for _ in range(repeats)]
    print('\n## One-million-vertex target (the densest level cropped to its front %d vertices, %d triangles)\n' % (
        len(used), len(faces)))
    print('| stage | median of %d |' % repeats)
    print('|---|---|')
    for s in STAGES:
        print('| %s | %.2f |' % (s, statistics.median(r[0].get(s, 0) for r in runs)))
    print('\nprocess wall time %.1f s, peak memory %.0f MiB (goal ≤ 15 s, ≤ 2 GB)' % (
        statistics.median(r[1] for r in runs), statistics.median(r[2] for r in runs)))


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser()
    ap.add_argument('--bench', default=os.path.join(root, '..', 'shared', 'bench', 'ict-dev'))
    ap.add_argument('--out', default=os.path.join(root, 'out', 'perf-bench'))
    ap.add_argument('--binary', default=os.path.join(root, 'build', 'facexfer'))
    ap.add_argument('--max-level', type=int, default=4, help='subdivision levels of ict-04 (4: 1.9M vertices)')
    ap.add_argument('--repeats', type=int, default=5)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    cache = os.path.join(a.out, 'cache')
    cases = sorted(d for d in os.listdir(a.bench) if os.path.isfile(os.path.join(a.bench, d, 'case.json')))
    info = {c: json.load(open(os.path.join(a.bench, c, 'case.json'))) for c in cases}
    target = {c: os.path.join(a.bench, c, info[c]['target']) for c in cases}
    cpu = re.search(r'model name\s*: (.*)', open('/proc/cpuinfo').read())
    print('Machine: %d cores, %s, %.0f GiB RAM; single thread unless said; template landmarks cached.\n' % (
        os.cpu_count(), cpu.group(1) if cpu else '?', os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES') / 2**30))
    fit(a.binary, target[cases[0]], os.path.join(a.out, 'warm'), cache)  # fills the template cache

    # 1. Per stage.
    per_case = {c: fit(a.binary, target[c], os.path.join(a.out, 'stages', c), cache) for c in cases}
    big = 'ict-01-scan-cm' if 'ict-01-scan-cm' in cases else cases[0]
    runs = [fit(a.binary, target[big], os.path.join(a.out, 'stages-50k'), cache) for _ in range(a.repeats)]
    print('## Per stage (seconds; automatic landmarks, 53 expressions, OBJ + glb + preview)\n')
    print('| stage | median over the %d cases | %s (%d v), median of %d | goal |' % (
        len(cases), big, info[big]['target_vertices'] if 'target_vertices' in info[big] else 0, a.repeats))
    print('|---|---|---|---|')
    for s in STAGES:
        med_cases = statistics.median(r[0].get(s, 0) for r in per_case.values())
        med_big = statistics.median(r[0].get(s, 0) for r in runs)
        print('| %s | %.3f | %.3f | %s |' % (s, med_cases, med_big, '≤ 2.0 (full pipeline, 50k)' if s == 'total' else ''))
    # The fit's stages and the transfer: every stage from the similarity to the transfer in STAGES.
    fit_stages = STAGES[STAGES.index('similarity'):STAGES.index('transfer') + 1]
    fit_transfer = statistics.median(sum(r[0].get(s, 0) for s in fit_stages) for r in runs)
    print('\nfit + transfer alone (%s): %.2f s (goal ≤ 1.0 s); process wall time %.2f s, peak memory %.0f MiB\n' % (
        big, fit_transfer, statistics.median(r[1] for r in runs), statistics.median(r[2] for r in runs)))

    # 2. Scaling.
    base = os.path.join(a.bench, 'ict-04-coarse-zup', 'target.obj')
    V, F = read_obj_vertices(base), read_faces(base)
    sizes, rows = [], []
    print('## Scaling: ict-04 subdivided (same surface), automatic landmarks, all outputs\n')
    print('| vertices | triangles | ' + ' | '.join(STAGES) + ' | wall | peak memory |')
    print('|---|---|' + '---|' * (len(STAGES) + 2))
    for level in range(a.max_level + 1):
        if level > 0:
            V, F = subdivide(V, F)
        path = os.path.join(a.out, 'scaled-%d.obj' % level)
        if not os.path.exists(path):
            write_obj(path, V, F)
        sec, wall, rss = fit(a.binary, path, os.path.join(a.out, 'scaled-out-%d' % level), cache)
        sizes.append(len(V)); rows.append(sec)
        print('| %d | %d | ' % (len(V), len(F)) + ' | '.join('%.2f' % sec.get(s, 0) for s in STAGES) +
              ' | %.1f s | %.0f MiB |' % (wall, rss))
    use = [i for i, n in enumerate(sizes) if n >= 20000]
    print('\nslope k (time ∝ vertices^k, sizes ≥ 20k; goal k ≤ 1.2 per stage):\n')
    print('| stage | k |')
    print('|---|---|')
    for s in STAGES:
        t = np.array([max(rows[i].get(s, 0), 1e-4) for i in use]); n = np.array([sizes[i] for i in use], float)
        k = np.polyfit(np.log(n), np.log(t), 1)[0] if len(use) >= 2 else float('nan')
        print('| %s | %.2f |' % (s, k))

    # 2b. A one-million-vertex target: the densest level cropped to its front 1M vertices (a frontal
    # scan of that density), fitted a few times.
    if len(V) > 1000000:
        million_target(a, V, F, info['ict-04-coarse-zup'], cache)

    # 3. Batch throughput.
    lst = os.path.join(a.out, 'batch.csv')
    with open(lst, 'w') as f:
        f.write('mesh,landmarks,name\n')
        for i in range(2):
            for c in cases:
                f.write('%s,,%s-%d\n' % (target[c], c, i))
    print('\n## Batch throughput (%d targets: the ict-dev cases twice)\n' % (2 * len(cases)))
    print('| -j | wall | targets/min | peak memory |')
    print('|---|---|---|---|')
    walls = {}
    for j in (1, 2):
        out = os.path.join(a.out, 'batch-j%d' % j)
        subprocess.run(['rm', '-rf', out])
        code, wall, rss, _ = timed([a.binary, 'batch', '--targets', lst, '--out', out, '-j', str(j), '-q', '--cache-dir', cache])
        walls[j] = wall
        print('| %d | %.1f s | %.1f | %.0f MiB |' % (j, wall, 60 * 2 * len(cases) / wall, rss))
    print('\n-j 2 throughput / -j 1: %.2fx (goal ≥ 1.8x)' % (walls[1] / walls[2]))


if __name__ == '__main__':
    main()
