#!/usr/bin/python3
"""Low-resolution scans (issue 28): two ground-truth cases decimated to about 2.5k vertices by
benchmarks/make_lowres_bench.py (quadric decimation, Debian's python3-open3d), fitted with
automatic landmarks (`facexfer fit`) and scored with ../shared/tools/score.py.

- ict-01 has every hidden part (open eye sockets, deep nostrils, a mouth socket): coarse as it
  is, none may be taken for absent, and its fit must stay close to the full-resolution one.
- scan-01 is a scan (eyes closed over, shallow nostrils, lips one surface): its nostril, lid and
  lip walls are absent, and the visible fit must not fall back from what it measures today.

usage: lowres_bench_test.py FACEXFER_BINARY SHARED_DIR
"""
import json, os, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SKIPPED = 77  # ctest's SKIP_RETURN_CODE for this test

# Measured 2026-12-25 (quadric decimation to 2,515 / 2,711 vertices): ict-01 fit 1.17 mm (1.15 at
# full resolution), scan-01 visible 1.30 mm (1.25 at full resolution; 1.89 before coarse meshes
# were detected on their Loop subdivision). Issue 28 asks visible <= 1.6 mm on every decimated
# scan: met on scan-01 and -04, not on the others (docs/accuracy.md, "Low-resolution scans");
# these bounds guard what is reached.
BOUNDS = {'ict-01-scan-cm': {'fit_mean': 1.35}, 'scan-01-allround-cm': {'fit_visible_mean': 1.5}}


def main():
    binary, shared = sys.argv[1], sys.argv[2]
    try:
        import open3d  # noqa: F401
        have_open3d = True
    except ImportError:
        have_open3d = False
    missing = [w for w, ok in (('python3-open3d', have_open3d), (shared, os.path.isdir(shared))) if not ok]
    if missing:
        if os.environ.get('CI'):
            print('FAIL: missing %s (install with scripts/setup-debian.sh)' % ', '.join(missing)); return 1
        print('skipped: missing %s' % ', '.join(missing)); return SKIPPED
    env = dict(os.environ, FACEXFER_DATA=os.path.join(shared, 'data'))
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        for bench, case in (('ict-dev', 'ict-01-scan-cm'), ('scan-dev', 'scan-01-allround-cm')):
            subprocess.run(['/usr/bin/python3', os.path.join(ROOT, 'benchmarks', 'make_lowres_bench.py'), '--bench',
                            os.path.join(shared, 'bench', bench), '--out', os.path.join(tmp, 'benches'), '--cases', case],
                           check=True, capture_output=True)
            bench_dir = os.path.join(tmp, 'benches', bench)
            c = json.load(open(os.path.join(bench_dir, case, 'case.json')))
            if not 2000 <= c['target_vertices'] <= 3000:
                failures.append('%s: decimated to %d vertices, not about 2.5k' % (case, c['target_vertices']))
            out = os.path.join(tmp, 'out', bench)
            r = subprocess.run([binary, 'fit', '--target', os.path.join(bench_dir, case, 'target.obj'), '--out',
                                os.path.join(out, case), '--no-glb', '--no-previews', '--no-expressions', '-q'],
                               capture_output=True, text=True, env=env)
            if r.returncode != 0:
                print('FAIL: facexfer fit on %s exited %d: %s' % (case, r.returncode, r.stderr.strip())); return 1
            report = json.load(open(os.path.join(out, case, 'report.json')))
            js = os.path.join(tmp, case + '.json')
            subprocess.run(['/usr/bin/python3', os.path.join(shared, 'tools', 'score.py'), bench_dir,
                            os.path.join(shared, 'data', 'ict-facekit', 'template'), out, '--json', js],
                           check=True, capture_output=True)
            score = json.load(open(js))['cases'][0]
            got = {'fit_mean': score['fit_mm']['mean'], 'fit_visible_mean': (score.get('fit_visible_mm') or {}).get('mean')}
            absent = report['absent_parts']['parts']
            print('%s (%d vertices): absent parts %d, fit %.2f mm, visible %s mm' % (
                case, c['target_vertices'], absent, got['fit_mean'],
                '-' if got['fit_visible_mean'] is None else '%.2f' % got['fit_visible_mean']))
            if bench == 'ict-dev' and absent != 0:
                failures.append('%s has every part, yet %d were taken for absent' % (case, absent))
            if bench == 'scan-dev' and absent < 3:
                failures.append('%s closes its nostrils, lids and lips over, yet only %d parts are absent' % (case, absent))
            for key, bound in BOUNDS[case].items():
                if got[key] is None or got[key] > bound:
                    failures.append('%s: %s %s mm > %.2f' % (case, key, got[key], bound))
    for f in failures:
        print('FAIL: ' + f)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
