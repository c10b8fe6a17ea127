#!/usr/bin/python3
"""Is a change better than the run-to-run spread? The fit's figures move by several flips and
inside-out triangles per case when the input is only turned a little (rotation_bench.py), so one
run of a variant against one run of the baseline says little. This runs both on the same turned
copies of the benches (the first not turned, the others by `--degrees` about different axes),
automatic landmarks, expressions off, and prints per bench the baseline's and the variant's mean
over the turns with their range, and the mean paired difference with its standard deviation.

The variant is the baseline binary run with extra fit options (after `--`) and/or environment
variables (`--env NAME=VALUE`, repeatable; e.g. for a prototype switched on by one).

With --base-env NAME=VALUE the baseline runs get an environment variable instead (to compare
against a prototype that is on unless switched off); --both OPTION passes a fit option to both
(e.g. --both=--no-cache when the variant changes the template's detected landmarks). With
--base-binary and --binary the two runs use different builds (a change of code against the build
before it; copy the binaries aside first so that a rebuild does not change them mid-run).

usage: variant_bench.py [--benches scan-dev foreign-dev] [--turns 4] [--degrees 1.5] [--work DIR]
                        [--env NAME=VALUE ...] [--base-env NAME=VALUE ...] [--both OPTION ...]
                        [--base-binary PATH] [--binary PATH] [-- EXTRA FIT OPTIONS]
"""
import argparse, json, os, subprocess, sys, tempfile
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, '..', 'shared')
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import split_extra  # noqa: E402
from rotation_bench import rotation, turn_bench  # noqa: E402

AXES = [(1, 1, 1), (1, -1, 0), (0, 1, -1), (1, 0, 1), (-1, 1, 1), (0, 0, 1)]


def figures(out, bench):
    """The bench's summed or averaged figures of one run, from the scorers' JSON."""
    def cases(name):
        path = os.path.join(out, bench, name)
        return json.load(open(path))['cases'] if os.path.isfile(path) else []
    gt = [c for c in cases('score.json') if 'fit_mm' in c]
    fo = [c for c in cases('score_foreign.json') if 'inverted_on_target' in c]
    summary = os.path.join(out, bench, 'summary.json')
    rows = json.load(open(summary))['rows'] if os.path.isfile(summary) else []
    f = {'failed targets': sum(r['status'] == 'failed' for r in rows)}
    if gt:
        f['fit mean, mm'] = np.mean([c['fit_mm']['mean'] for c in gt])
        if all('fit_visible_mm' in c for c in gt):
            f['visible fit, mm'] = np.mean([c['fit_visible_mm']['mean'] for c in gt])
            f['hidden fit, mm'] = np.mean([c['fit_hidden_mm']['mean'] for c in gt])
        f['flips, all cases'] = sum(c['flipped_face_triangles'] for c in gt)
        f['68 landmarks, mm'] = np.mean([c['landmark_mean_mm'] for c in gt if c.get('landmark_mean_mm') is not None])
    if fo:
        f['inside-out, all cases'] = sum(c['inverted_on_target'] for c in fo)
        f['inside-out, worst case'] = max(c['inverted_on_target'] for c in fo)
    return f


def run(root, out, extra, env, binary):
    p = subprocess.run(['/usr/bin/python3', os.path.join(ROOT, 'benchmarks', 'bench_scans.py'), '--benches'] +
                       sorted(os.listdir(root)) + ['--bench-root', root, '--out', out, '--binary', binary, '--',
                                                   '--no-expressions'] + extra,
                       capture_output=True, text=True, env=env)
    if p.returncode != 0:
        sys.exit('bench_scans.py failed on %s: %s' % (root, p.stderr.strip() or p.stdout.strip()[-400:]))


def main():
    argv, extra = split_extra(sys.argv[1:])
    ap = argparse.ArgumentParser()
    ap.add_argument('--benches', nargs='*', default=['scan-dev', 'foreign-dev'])
    ap.add_argument('--turns', type=int, default=4, help='copies of each bench: as is and turned (at most %d)' % (len(AXES) + 1))
    ap.add_argument('--degrees', type=float, default=1.5)
    ap.add_argument('--work', default=None)
    ap.add_argument('--env', action='append', default=[], help='NAME=VALUE for the variant runs')
    ap.add_argument('--base-env', action='append', default=[], help='NAME=VALUE for the baseline runs')
    ap.add_argument('--both', action='append', default=[], help='a fit option for both runs')
    default_binary = os.path.join(ROOT, 'build', 'facexfer')
    ap.add_argument('--base-binary', default=default_binary, help='the baseline runs\' build')
    ap.add_argument('--binary', default=default_binary, help='the variant runs\' build')
    a = ap.parse_args(argv)
    if not 1 <= a.turns <= len(AXES) + 1:
        sys.exit('--turns must be 1 to %d' % (len(AXES) + 1))
    if not extra and not a.env and not a.base_env and a.binary == a.base_binary:
        sys.exit('give the variant: extra fit options after --, --env, --base-env NAME=VALUE or --binary')
    work = a.work or tempfile.mkdtemp(prefix='facexfer-variant-')
    base_env = dict(os.environ, **dict(e.split('=', 1) for e in a.base_env))
    variant_env = dict(os.environ, **dict(e.split('=', 1) for e in a.env))
    results = {'baseline': [], 'variant': []}
    for k in range(a.turns):
        Q = np.eye(3) if k == 0 else rotation(a.degrees, AXES[k - 1])
        root = os.path.join(work, 'turn-%d' % k)
        for bench in a.benches:
            turn_bench(os.path.join(SHARED, 'bench', bench), os.path.join(root, bench), Q)
        for label, options, env, binary in (('baseline', a.both, base_env, a.base_binary),
                                            ('variant', a.both + extra, variant_env, a.binary)):
            out = os.path.join(work, '%s-%d' % (label, k))
            run(root, out, options, env, binary)
            results[label].append({bench: figures(out, bench) for bench in a.benches})
    print('baseline: %s %s; variant: %s %s; both: %s\n' % (a.base_binary, ' '.join(a.base_env) or '-', a.binary,
                                                           ' '.join(a.env + extra) or '-', ' '.join(a.both) or '-'))
    for bench in a.benches:
        print('### %s, %d runs (as is and turned by %g°)\n' % (bench, a.turns, a.degrees))
        print('| figure | baseline mean (range) | variant mean (range) | variant − baseline, mean ± sd |')
        print('|---|---|---|---|')
        for name in results['baseline'][0][bench]:
            b = np.array([r[bench][name] for r in results['baseline']], float)
            v = np.array([r[bench][name] for r in results['variant']], float)
            d = v - b
            fmt = (lambda x: '%.0f' % x) if 'mm' not in name else (lambda x: '%.2f' % x)
            print('| %s | %s (%s–%s) | %s (%s–%s) | %+.2f ± %.2f |' % (
                name, fmt(b.mean()), fmt(b.min()), fmt(b.max()), fmt(v.mean()), fmt(v.min()), fmt(v.max()), d.mean(),
                d.std(ddof=1) if len(d) > 1 else 0.0))
        print()
    print('(work folder: %s)' % work)


if __name__ == '__main__':
    main()
