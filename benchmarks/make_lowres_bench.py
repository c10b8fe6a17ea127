#!/usr/bin/python3
"""A low-resolution copy of a ground-truth bench: every target decimated (quadric error
metric, Garland & Heckbert 1997, Open3D's simplify_quadric_decimation) to about --vertices
vertices, the way a coarse real scan or a scan exported for the web looks. Ground truth,
similarity, manual landmarks and the case lists are copied unchanged, so score.py applies
(its `visible_vertices` still say which template vertices lie on the scanned surface; the
floor is recomputed by score.py from the decimated surface).

The copy is written to OUT/<bench name>/ (default out/benches-lowres/scan-dev), so that
`bench_scans.py --bench-root OUT --benches scan-dev` scores it:

  /usr/bin/python3 benchmarks/make_lowres_bench.py
  /usr/bin/python3 benchmarks/bench_scans.py --bench-root out/benches-lowres --benches scan-dev \
      --out out/lowres-bench

usage: make_lowres_bench.py [--bench DIR] [--out DIR] [--vertices 2500] [--cases NAME ...]
"""
import argparse, json, os, shutil, sys

import numpy as np
import open3d as o3d

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, '..', 'shared')
sys.path.insert(0, os.path.join(SHARED, 'tools'))
from score_foreign import read_ply  # noqa: E402  (binary PLY targets)


def read_mesh(path):
    """(V, F) of an OBJ (polygons fan-triangulated) or PLY target."""
    if path.endswith('.ply'):
        return read_ply(path)
    V, F = [], []
    for line in open(path, errors='replace'):
        if line.startswith('v '):
            V.append([float(x) for x in line.split()[1:4]])
        elif line.startswith('f '):
            ids = [int(t.split('/')[0]) for t in line.split()[1:]]
            ids = [i - 1 if i > 0 else len(V) + i for i in ids]
            F += [[ids[0], ids[k], ids[k + 1]] for k in range(1, len(ids) - 1)]
    return np.array(V, float), np.array(F, int)


def decimate(V, F, vertices):
    """Quadric decimation to about `vertices` vertices (2 triangles per vertex on a closed
    surface; Open3D takes a triangle count), winding kept."""
    m = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V), o3d.utility.Vector3iVector(F))
    m.remove_duplicated_vertices()
    m.remove_unreferenced_vertices()
    triangles = int(len(m.triangles) * vertices / max(1, len(m.vertices)))
    d = m.simplify_quadric_decimation(target_number_of_triangles=triangles)
    d.remove_degenerate_triangles()
    d.remove_unreferenced_vertices()
    return np.asarray(d.vertices), np.asarray(d.triangles)


def write_obj(path, V, F):
    with open(path, 'w') as f:
        f.write('# decimated by facexfer benchmarks/make_lowres_bench.py\n')
        for p in V:
            f.write('v %.9g %.9g %.9g\n' % tuple(p))
        for t in F:
            f.write('f %d %d %d\n' % tuple(t + 1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--bench', default=os.path.join(SHARED, 'bench', 'scan-dev'))
    ap.add_argument('--out', default=os.path.join(ROOT, 'out', 'benches-lowres'))
    ap.add_argument('--vertices', type=int, default=2500)
    ap.add_argument('--cases', nargs='*', help='only these cases (default: all)')
    a = ap.parse_args()
    dst_bench = os.path.join(a.out, os.path.basename(os.path.normpath(a.bench)))
    for case in sorted(os.listdir(a.bench)):
        src = os.path.join(a.bench, case)
        if not os.path.isfile(os.path.join(src, 'case.json')) or (a.cases and case not in a.cases):
            continue
        dst = os.path.join(dst_bench, case)
        os.makedirs(dst, exist_ok=True)
        c = json.load(open(os.path.join(src, 'case.json')))
        V, F = read_mesh(os.path.join(src, c.get('target', 'target.obj')))
        DV, DF = decimate(V, F, a.vertices)
        write_obj(os.path.join(dst, 'target.obj'), DV, DF)
        for name in os.listdir(src):
            if name != c.get('target', 'target.obj') and os.path.isfile(os.path.join(src, name)) and name != 'case.json':
                shutil.copy(os.path.join(src, name), os.path.join(dst, name))
        c['target'] = 'target.obj'
        c['target_vertices'], c['target_triangles'] = int(len(DV)), int(len(DF))
        c['description'] = c.get('description', '') + '; decimated to %d vertices' % len(DV)
        json.dump(c, open(os.path.join(dst, 'case.json'), 'w'), indent=1)
        print('%s: %d -> %d vertices, %d triangles' % (case, len(V), len(DV), len(DF)))
    readme = os.path.join(a.bench, 'README.md')
    if os.path.isfile(readme):
        shutil.copy(readme, os.path.join(dst_bench, 'README.md'))


if __name__ == '__main__':
    main()
