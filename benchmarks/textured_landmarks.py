#!/usr/bin/python3
"""What painting the detector's views with a scan's texture changes, on the real scan
(Lee Perry-Smith, CC BY 3.0, ../shared/data/lee-perry-smith): the detected points
(`facexfer landmarks --refine none`) and the fitted template's (`facexfer fit`, landmarks.json),
painted (default) and with --no-paint, against six points picked on its texture
(benchmarks/data/lee-perry-smith-picks.json: eye corners at the closed lids' slit, mouth corners).
Millimetres, the scan's unit_mm from foreign-dev's case.json (90 mm between the outer eye corners).

usage: textured_landmarks.py [--binary PATH] [--out DIR]
"""
import argparse, json, os, subprocess, sys
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, '..', 'shared')
OBJ = os.path.join(SHARED, 'data', 'lee-perry-smith', 'LeePerrySmith.obj')
UNIT_MM = json.load(open(os.path.join(SHARED, 'bench', 'foreign-dev', 'lee-perry-smith', 'case.json')))['unit_mm']


def read_obj_uv(path):
    V, T, F = [], [], []
    for line in open(path):
        if line.startswith('v '):
            V.append([float(x) for x in line.split()[1:4]])
        elif line.startswith('vt '):
            T.append([float(x) for x in line.split()[1:3]])
        elif line.startswith('f '):
            c = [w.split('/') for w in line.split()[1:]]
            F.append(([int(a[0]) - 1 for a in c], [int(a[1]) - 1 for a in c]))
    return np.array(V), np.array(T), F


def picks_3d():
    """The picks on the surface: the triangle whose UVs hold each picked texture point."""
    picks = json.load(open(os.path.join(ROOT, 'benchmarks', 'data', 'lee-perry-smith-picks.json')))
    V, T, F = read_obj_uv(OBJ)
    n = picks['texture_size']
    out = {}
    for name, (px, py) in picks['picks_px'].items():
        p = np.array([px / n, py / n])  # the OBJ's v runs down its image
        for fv, ft in F:
            a, b, c = T[ft]
            M = np.c_[b - a, c - a]
            if abs(np.linalg.det(M)) < 1e-15:
                continue
            w = np.linalg.solve(M, p - a)
            bary = np.array([1 - w.sum(), w[0], w[1]])
            if bary.min() >= -1e-9:
                out[name] = bary @ V[fv]
                break
    return out


def errors(landmarks_json, picks):
    d = json.load(open(landmarks_json))['landmarks']
    return {k: float(np.linalg.norm(np.array(d[k]['xyz'] if isinstance(d[k], dict) else d[k]) - p) * UNIT_MM)
            for k, p in picks.items() if k in d}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'facexfer'))
    ap.add_argument('--out', default=os.path.join(ROOT, 'out', 'textured-landmarks'))
    a = ap.parse_args()
    picks = picks_3d()
    rows = []
    for label, extra in (('painted (default)', []), ('shaded (--no-paint)', ['--no-paint'])):
        tag = 'shaded' if extra else 'painted'
        det = os.path.join(a.out, tag + '-detected.json')
        subprocess.run([a.binary, 'landmarks', OBJ, '-o', det, '--refine', 'none', '-q'] + extra, check=True)
        fit = os.path.join(a.out, tag + '-fit')
        subprocess.run([a.binary, 'fit', '--target', OBJ, '--out', fit, '--no-expressions', '--no-glb', '--no-previews',
                        '-q'] + extra, check=True)
        report = json.load(open(os.path.join(fit, 'report.json')))
        for what, path in (('detected', det), ('fitted', os.path.join(fit, 'landmarks.json'))):
            e = errors(path, picks)
            rows.append((label, what, e, report.get('detection_look'), report['inside_out_triangles']))
    names = list(picks)
    print('| views | points | ' + ' | '.join(names) + ' | mean | detection_look | inside-out |')
    print('|---' * (len(names) + 5) + '|')
    for label, what, e, look, inv in rows:
        cells = ['%.1f' % e[k] if k in e else '-' for k in names]
        inv = inv.get('after', inv) if isinstance(inv, dict) else inv
        print('| %s | %s | %s | %.2f | %s | %s |' % (label, what, ' | '.join(cells), np.mean(list(e.values())), look, inv))


if __name__ == '__main__':
    sys.exit(main())
