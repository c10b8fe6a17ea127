#!/usr/bin/python3
"""Do the automatic landmarks of a target correspond to the template's? The fit pairs each point
detected on the template with the same point detected on the target, so what biases it is not
how far either lies from a textbook definition but how far the target's point lies from the
point of the target that corresponds (by the ground truth) to the template's detected point.

Runs `facexfer landmarks --refine none` on the ICT template and on every case of the benches,
carries each template point (its closest point on neutral.obj, as triangle and barycentric
weights) onto the case's gt_neutral.obj, and prints per case the mean distance to the target's
point of the same name, by group (jaw, brows, nose, eye corners, lids, mouth), in mm of the
template frame. Cases without ground truth (foreign-dev) are skipped; a case whose detection
fails is reported as failed. Needs numpy and Open3D (Debian: python3-numpy python3-open3d).

usage: landmark_consistency.py [--benches scan-dev ict-dev] [--out DIR] [--binary PATH]
"""
import argparse, json, os, subprocess, sys
from concurrent.futures import ThreadPoolExecutor
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, '..', 'shared')
sys.path.insert(0, os.path.join(SHARED, 'tools'))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from score import read_obj  # noqa: E402  (the scorer's OBJ reader: positions, faces fanned into triangles)
from bench_common import name_of, read_obj_vertices  # noqa: E402

GROUPS = {'jaw': range(0, 17), 'brows': range(17, 27), 'nose': range(27, 36), 'eye corners': [36, 39, 42, 45],
          'lids': [37, 38, 40, 41, 43, 44, 46, 47], 'mouth': range(48, 68)}


def detect(binary, mesh, out):
    """The landmarks facexfer detects on `mesh` (written to `out`), or None when it fails."""
    if subprocess.run([binary, 'landmarks', mesh, '--refine', 'none', '-o', out, '-q']).returncode != 0:
        return None
    return json.load(open(out))['landmarks']


def main():
    import open3d as o3d
    ap = argparse.ArgumentParser()
    ap.add_argument('--benches', nargs='+', default=['scan-dev', 'ict-dev'])
    ap.add_argument('--out', default=os.path.join(ROOT, 'out', 'landmark-consistency'))
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'facexfer'))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    tdir = os.path.join(SHARED, 'data', 'ict-facekit', 'template')
    N, F = read_obj(os.path.join(tdir, 'neutral.obj'))
    jobs = [('template', os.path.join(tdir, 'neutral.obj'))]
    for bench in a.benches:
        bdir = os.path.join(SHARED, 'bench', bench)
        for c in sorted(os.listdir(bdir)):
            cj = os.path.join(bdir, c, 'case.json')
            if os.path.isfile(cj) and os.path.isfile(os.path.join(bdir, c, 'gt_neutral.obj')):
                jobs.append(((bench, c), os.path.join(bdir, c, json.load(open(cj))['target'])))
    with ThreadPoolExecutor(2) as pool:
        found = dict(zip([j[0] for j in jobs], pool.map(
            lambda j: detect(a.binary, j[1], os.path.join(a.out, (j[0] if j[0] == 'template' else '-'.join(j[0])) + '.json')),
            jobs)))
    template = found.pop('template')
    if template is None:
        sys.exit('landmark_consistency: facexfer landmarks failed on the template')
    keys = [k for k in range(68) if name_of(k) in template]
    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(o3d.core.Tensor(N.astype(np.float32)), o3d.core.Tensor(F.astype(np.uint32)))
    q = scene.compute_closest_points(o3d.core.Tensor(np.array([template[name_of(k)]['xyz'] for k in keys], np.float32)))
    tri, uv = q['primitive_ids'].numpy().astype(int), q['primitive_uvs'].numpy()
    bary = np.c_[1 - uv.sum(1), uv]
    print('%-26s %6s %6s  %s' % ('case', 'points', 'mean', '  '.join('%11s' % g for g in GROUPS)))
    for (bench, case), target in found.items():
        if target is None:
            print('%-26s failed' % case)
            continue
        cj = json.load(open(os.path.join(SHARED, 'bench', bench, case, 'case.json')))
        gt = read_obj_vertices(os.path.join(SHARED, 'bench', bench, case, 'gt_neutral.obj'))
        mm = 10.0 / cj['similarity']['scale']  # target units -> template cm -> mm
        err = {}
        for i, k in enumerate(keys):
            if name_of(k) in target:
                truth = bary[i] @ gt[F[tri[i]]]
                err[k] = np.linalg.norm(np.array(target[name_of(k)]['xyz']) - truth) * mm
        by_group = ['%11s' % ('%.2f' % np.mean([err[k] for k in r if k in err]) if any(k in err for k in r) else '-')
                    for r in GROUPS.values()]
        mean = '%6.2f' % np.mean(list(err.values())) if err else '%6s' % '-'
        print('%-26s %6d %s  %s' % (case, len(err), mean, '  '.join(by_group)))


if __name__ == '__main__':
    main()
