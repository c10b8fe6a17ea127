#!/usr/bin/python3
"""Speed and memory of the whole pipeline, measured as a user runs it: medians with their spread
(min–max), per stage (report.json `seconds`) and for the whole process (wall time, peak resident
memory), against a baseline. Prints markdown tables; writes OUT/perf.json.

  1. `facexfer fit` on ict-01 (49k vertices) and scan-02, all outputs, `--repeats` times each.
  2. Per head inside a batch: four copies of ict-01 in one `batch -j 1` (the template and the dlib
     model loaded once), `--repeats` batches; per-head figures from each report.json.
  3. A one-million-vertex target: ict-04 midpoint-subdivided by code four times (1.9M vertices,
     the same surface), cropped to its front 1M vertices (a frontal scan of that density).
  4. Throughput: the seven ict-dev cases twice under other names, `batch -j 1` against `-j 2`.
  5. (`--parts scaling`, not by default) ict-04 subdivided 0–4 times: stages and memory per size.

The baseline is either a second binary measured in the same run (`--baseline-binary`, e.g. a
build of the commit before a change: the fair comparison on a shared machine) or a stored
OUT/perf.json of an earlier run (`--baseline-json`, default benchmarks/data/perf_baseline.json).

usage: perf_bench.py [--binary PATH] [--baseline-binary PATH | --baseline-json FILE]
                     [--repeats N] [--parts fit,batch,million,throughput,scaling] [--out DIR]
"""
import argparse, json, os, re, shutil, statistics, subprocess, sys, time
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import read_obj_vertices  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, '..', 'shared')


def timed(args):
    """Runs a command under /usr/bin/time: (exit code, wall seconds, peak resident MiB, stderr)."""
    t0 = time.time()
    p = subprocess.run(['/usr/bin/time', '-v'] + args, capture_output=True, text=True)
    m = re.search(r'Maximum resident set size \(kbytes\): (\d+)', p.stderr)
    return p.returncode, time.time() - t0, int(m.group(1)) / 1024 if m else float('nan'), p.stderr


def spread(values):
    """{'median', 'min', 'max', 'n'} of a list of numbers."""
    return {'median': statistics.median(values), 'min': min(values), 'max': max(values), 'n': len(values)}


def stage_spreads(reports):
    stages = []
    for r in reports:
        for s in r:
            if s not in stages:
                stages.append(s)
    return {s: spread([r.get(s, 0.0) for r in reports]) for s in stages}


def fit_runs(binary, target, out, cache, repeats):
    seconds, walls, rss = [], [], []
    for i in range(repeats):
        o = os.path.join(out, 'run-%d' % i)
        shutil.rmtree(o, ignore_errors=True)
        code, wall, mem, err = timed([binary, 'fit', '--target', target, '--out', o, '-q', '--cache-dir', cache])
        if code != 0:
            raise RuntimeError('fit %s failed: %s' % (target, err[-800:]))
        seconds.append(json.load(open(os.path.join(o, 'report.json')))['seconds'])
        walls.append(wall)
        rss.append(mem)
        if i + 1 < repeats:
            shutil.rmtree(o, ignore_errors=True)  # the last run's outputs are kept to look at
    return {'stages': stage_spreads(seconds), 'wall': spread(walls), 'peak_mib': spread(rss)}


def batch_heads(binary, target, out, cache, repeats, copies=4):
    """Per-head seconds inside `batch -j 1` of `copies` copies of one target."""
    folder = os.path.join(out, 'targets')
    os.makedirs(folder, exist_ok=True)
    for k in range(copies):
        link = os.path.join(folder, 'head-%d%s' % (k, os.path.splitext(target)[1]))
        if not os.path.lexists(link):
            os.symlink(os.path.abspath(target), link)
    seconds, walls, rss = [], [], []
    for i in range(repeats):
        o = os.path.join(out, 'run-%d' % i)
        shutil.rmtree(o, ignore_errors=True)
        code, wall, mem, err = timed([binary, 'batch', '--targets', folder, '--out', o, '-j', '1', '-q', '--cache-dir', cache])
        if code != 0:
            raise RuntimeError('batch failed: %s' % err[-800:])
        for k in range(copies):
            seconds.append(json.load(open(os.path.join(o, 'head-%d' % k, 'report.json')))['seconds'])
        walls.append(wall / copies)
        rss.append(mem)
        shutil.rmtree(o, ignore_errors=True)
    return {'stages': stage_spreads(seconds), 'wall_per_head': spread(walls), 'peak_mib': spread(rss)}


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
    with open(path + '.tmp', 'w') as f:
        f.write(''.join('v %.9g %.9g %.9g\n' % tuple(v) for v in V))
        f.write(''.join('f %d %d %d\n' % tuple(t) for t in F + 1))
    os.replace(path + '.tmp', path)


def million_mesh(out, count=1000000):
    """ict-04 subdivided four times and cropped to the `count` vertices farthest along the face's
    forward direction (from the case's true similarity); written once under OUT."""
    path = os.path.join(out, 'million.obj')
    if os.path.exists(path):
        return path
    case_dir = os.path.join(SHARED, 'bench', 'ict-dev', 'ict-04-coarse-zup')
    case = json.load(open(os.path.join(case_dir, 'case.json')))
    base = os.path.join(case_dir, 'target.obj')
    V, F = read_obj_vertices(base), read_faces(base)
    for _ in range(4):
        V, F = subdivide(V, F)
    forward = np.array(case['similarity']['rotation']) @ np.array([0.0, 0.0, 1.0])
    proj = (V - V.mean(axis=0)) @ forward
    keep = proj >= np.sort(proj)[len(V) - count]
    faces = F[keep[F].all(axis=1)]
    used = np.unique(faces)
    remap = np.full(len(V), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    write_obj(path, V[used], remap[faces])
    return path


def scaling(binary, out, cache, levels=4):
    """ict-04 midpoint-subdivided 0 … `levels` times (the same surface): per size the stages, wall
    time and peak memory of one fit, and the slope k of time ∝ vertices^k per stage (least squares
    in log-log over the sizes ≥ 20k)."""
    base = os.path.join(SHARED, 'bench', 'ict-dev', 'ict-04-coarse-zup', 'target.obj')
    V, F = read_obj_vertices(base), read_faces(base)
    rows = []
    for level in range(levels + 1):
        if level > 0:
            V, F = subdivide(V, F)
        path = os.path.join(os.path.dirname(out), 'scaled-%d.obj' % level)
        if not os.path.exists(path):
            write_obj(path, V, F)
        r = fit_runs(binary, path, os.path.join(out, 'level-%d' % level), cache, 1)
        rows.append({'vertices': len(V), 'triangles': len(F), 'stages': {s: v['median'] for s, v in r['stages'].items()},
                     'wall': r['wall']['median'], 'peak_mib': r['peak_mib']['median']})
    use = [x for x in rows if x['vertices'] >= 20000]
    slopes = {}
    for s in rows[-1]['stages']:
        t = np.array([max(x['stages'].get(s, 0), 1e-4) for x in use])
        n = np.array([x['vertices'] for x in use], float)
        slopes[s] = float(np.polyfit(np.log(n), np.log(t), 1)[0]) if len(use) >= 2 else float('nan')
    return {'sizes': rows, 'slopes': slopes}


def throughput(binary, out, cache):
    """Wall time of the ict-dev cases twice, batch -j 1 and -j 2."""
    bench = os.path.join(SHARED, 'bench', 'ict-dev')
    cases = sorted(d for d in os.listdir(bench) if os.path.isfile(os.path.join(bench, d, 'case.json')))
    lst = os.path.join(out, 'batch.csv')
    os.makedirs(out, exist_ok=True)
    with open(lst, 'w') as f:
        f.write('mesh,landmarks,name\n')
        for i in range(2):
            for c in cases:
                target = json.load(open(os.path.join(bench, c, 'case.json')))['target']
                f.write('%s,,%s-%d\n' % (os.path.join(bench, c, target), c, i))
    result = {'targets': 2 * len(cases)}
    for j in (1, 2):
        o = os.path.join(out, 'j%d' % j)
        shutil.rmtree(o, ignore_errors=True)
        code, wall, mem, err = timed([binary, 'batch', '--targets', lst, '--out', o, '-j', str(j), '-q', '--cache-dir', cache])
        if code != 0:
            raise RuntimeError('batch -j %d failed: %s' % (j, err[-800:]))
        result['j%d' % j] = {'wall': wall, 'peak_mib': mem}
        shutil.rmtree(o, ignore_errors=True)  # 14 targets' outputs: 4 GB
    result['speedup'] = result['j1']['wall'] / result['j2']['wall']
    return result


def measure(binary, out, repeats, parts):
    cache = os.path.join(out, 'cache')
    ict01 = os.path.join(SHARED, 'bench', 'ict-dev', 'ict-01-scan-cm', 'target.obj')
    scan02 = os.path.join(SHARED, 'bench', 'scan-dev', 'scan-02-frontal-mm', 'target.ply')
    fit_runs(binary, ict01, os.path.join(out, 'warm'), cache, 1)  # fills the template cache
    r = {'binary': binary}
    if 'fit' in parts:
        r['fit_ict01'] = fit_runs(binary, ict01, os.path.join(out, 'fit-ict01'), cache, repeats)
        r['fit_scan02'] = fit_runs(binary, scan02, os.path.join(out, 'fit-scan02'), cache, repeats)
    if 'batch' in parts:
        r['batch_ict01'] = batch_heads(binary, ict01, os.path.join(out, 'batch-ict01'), cache, max(1, repeats // 2))
    if 'million' in parts:
        r['million'] = fit_runs(binary, million_mesh(os.path.dirname(out)), os.path.join(out, 'million'), cache, 3)
    if 'throughput' in parts:
        r['throughput'] = throughput(binary, os.path.join(out, 'throughput'), cache)
    if 'scaling' in parts:
        r['scaling'] = scaling(binary, os.path.join(out, 'scaling'), cache)
    return r


def fmt(s, unit=''):
    return '%.2f%s (%.2f–%.2f)' % (s['median'], unit, s['min'], s['max'])


def report(now, base):
    """Markdown tables of `now` against `base` (either may lack a part)."""
    def both(key):
        return key in now and (base is None or key in base)
    for key, title in (('fit_ict01', '`facexfer fit` on ict-01 (49k vertices), all outputs'),
                       ('fit_scan02', '`facexfer fit` on scan-02, all outputs'),
                       ('batch_ict01', 'per head inside `batch -j 1` (4 copies of ict-01), all outputs'),
                       ('million', 'a 1M-vertex target (ict-04 subdivided, cropped), `facexfer fit`, all outputs')):
        if not both(key):
            continue
        n, b = now[key], base[key] if base else None
        print('\n### %s\n' % title)
        print('Seconds, median (min–max) over %d runs%s.\n' % (
            n['stages']['total']['n'], '' if b is None else '; baseline over %d' % b['stages']['total']['n']))
        print('| stage | baseline | now |' if b else '| stage | now |')
        print('|---|---|---|' if b else '|---|---|')
        stages = list(n['stages'])
        if b:
            stages += [s for s in b['stages'] if s not in stages]
        for s in sorted(stages, key=lambda s: (s == 'total', -max(n['stages'].get(s, {'median': 0})['median'],
                                                                  (b['stages'].get(s, {'median': 0})['median'] if b else 0)))):
            cells = [fmt(x['stages'][s]) if s in x['stages'] else '—' for x in ([b, n] if b else [n])]
            print('| %s | %s |' % (s, ' | '.join(cells)))
        whole = 'wall' if 'wall' in n else 'wall_per_head'
        label = 'process wall time' if whole == 'wall' else 'batch wall time per head'
        print('| %s | %s |' % (label, ' | '.join(fmt(x[whole], ' s') for x in ([b, n] if b else [n]))))
        print('| peak memory (MiB) | %s |' % ' | '.join(
            '%.0f (%.0f–%.0f)' % (x['peak_mib']['median'], x['peak_mib']['min'], x['peak_mib']['max']) for x in ([b, n] if b else [n])))
    if both('throughput'):
        print('\n### Throughput: the 7 ict-dev cases twice (%d targets)\n' % now['throughput']['targets'])
        print('| | -j 1 wall | -j 2 wall | -j 2 / -j 1 | peak memory -j 2 |')
        print('|---|---|---|---|---|')
        for name, x in (('baseline', base), ('now', now)):
            if x and 'throughput' in x:
                t = x['throughput']
                print('| %s | %.1f s | %.1f s | %.2f× | %.0f MiB |' % (name, t['j1']['wall'], t['j2']['wall'], t['speedup'],
                                                                      t['j2']['peak_mib']))


def report_scaling(now):
    rows = now['scaling']['sizes']
    stages = [s for s in rows[-1]['stages'] if s != 'total'] + ['total']
    print('\n### Scaling: ict-04 subdivided (the same surface), one fit each\n')
    print('| vertices | triangles | ' + ' | '.join(stages) + ' | wall | peak memory |')
    print('|---|---|' + '---|' * (len(stages) + 2))
    for x in rows:
        print('| %d | %d | ' % (x['vertices'], x['triangles']) + ' | '.join('%.2f' % x['stages'].get(s, 0) for s in stages) +
              ' | %.1f s | %.0f MiB |' % (x['wall'], x['peak_mib']))
    print('\nslope k (time ∝ vertices^k, sizes ≥ 20k): ' +
          ', '.join('%s %.2f' % (s, now['scaling']['slopes'][s]) for s in stages if s in now['scaling']['slopes']))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'facexfer'))
    ap.add_argument('--baseline-binary', help='a second build, measured in the same run')
    ap.add_argument('--baseline-json', default=os.path.join(ROOT, 'benchmarks', 'data', 'perf_baseline.json'))
    ap.add_argument('--repeats', type=int, default=5)
    ap.add_argument('--parts', default='fit,batch,million,throughput')
    ap.add_argument('--out', default=os.path.join(ROOT, 'out', 'perf-bench'))
    a = ap.parse_args()
    parts = set(a.parts.split(','))
    os.makedirs(a.out, exist_ok=True)
    cpu = re.search(r'model name\s*: (.*)', open('/proc/cpuinfo').read())
    print('Machine: %d cores, %s, %.0f GiB RAM. Template landmarks cached; each process single-target.\n' % (
        os.cpu_count(), cpu.group(1) if cpu else '?', os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES') / 2**30))
    base = None
    if a.baseline_binary:
        base = measure(a.baseline_binary, os.path.join(a.out, 'baseline'), a.repeats, parts)
    elif a.baseline_json and os.path.exists(a.baseline_json):
        base = json.load(open(a.baseline_json))
        print('Baseline: %s (stored)\n' % a.baseline_json)
    now = measure(a.binary, os.path.join(a.out, 'now'), a.repeats, parts)
    with open(os.path.join(a.out, 'perf.json'), 'w') as f:
        json.dump({'now': now, 'baseline': base}, f, indent=1)
    report(now, base)
    if 'scaling' in now:
        report_scaling(now)


if __name__ == '__main__':
    main()
