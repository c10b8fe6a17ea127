#!/usr/bin/python3
"""How far the hidden walls of a scan-like case are from their ground truth because of the fit
around them: per scan-dev case, the mean error (mm) over score.py's hidden face vertices of
  - the fit as written (OUT/<case>/neutral.obj, e.g. from bench_scans.py),
  - the hidden vertices refilled in the template's own shape (uniform-Laplacian editing, as the
    fit fills absent parts; rest: the template placed by its best similarity onto the ground
    truth's visible vertices) from the fit's visible vertices, and
  - the same from the ground truth's visible vertices: the floor of filling in the template's
    shape, with a perfect visible fit.

usage: hidden_fill.py OUT [--bench DIR] [--template DIR]     (OUT holds <case>/neutral.obj)
"""
import argparse, json, os, sys

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_common import read_obj_vertices  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, '..', 'shared')
UNIT_MM = {'mm': 1.0, 'cm': 10.0, 'm': 1000.0}


def read_obj_triangles(path):
    F = []
    for line in open(path):
        if line.startswith('f '):
            idx = [int(t.split('/')[0]) - 1 for t in line.split()[1:]]
            F += [[idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1)]
    return np.array(F)


def uniform_laplacian(F, n):
    E = np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    E = np.vstack([E, E[:, ::-1]])
    A = sp.coo_matrix((np.ones(len(E)), (E[:, 0], E[:, 1])), shape=(n, n)).tocsr()
    A.data[:] = 1
    degree = np.maximum(np.asarray(A.sum(1)).ravel(), 1)
    return sp.identity(n) - sp.diags(1 / degree) @ A


def similarity(A, B):
    """The similarity taking points A onto B (least squares, Umeyama)."""
    ma, mb = A.mean(0), B.mean(0)
    U, S, Wt = np.linalg.svd((B - mb).T @ (A - ma))
    D = np.diag([1, 1, np.sign(np.linalg.det(U @ Wt))])
    R, s = U @ D @ Wt, (S * np.diag(D)).sum() / ((A - ma) ** 2).sum()
    return lambda X: s * (X - ma) @ R.T + mb


def fill(L, values, unknown, rest):
    """values with the `unknown` rows replaced so that their Laplacian matches rest's."""
    Q = (L.T @ L).tocsr()
    u, k = np.where(unknown)[0], np.where(~unknown)[0]
    out = values.copy()
    out[u] = sla.spsolve(Q[u][:, u].tocsc(), (L.T @ (L @ rest))[u] - Q[u][:, k] @ values[k])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('out')
    ap.add_argument('--bench', default=os.path.join(SHARED, 'bench', 'scan-dev'))
    ap.add_argument('--template', default=os.path.join(SHARED, 'data', 'ict-facekit', 'template'))
    a = ap.parse_args()
    T = read_obj_vertices(os.path.join(a.template, 'neutral.obj'))
    L = uniform_laplacian(read_obj_triangles(os.path.join(a.template, 'neutral.obj')), len(T))
    print('| case | hidden fit as written | refilled from the fit\'s visible part | refilled from the true visible part |')
    print('|---|---|---|---|')
    for case in sorted(os.listdir(a.bench)):
        cj = os.path.join(a.bench, case, 'case.json')
        if not os.path.isfile(cj) or not os.path.isfile(os.path.join(a.out, case, 'neutral.obj')):
            continue
        c = json.load(open(cj))
        if 'visible_vertices' not in c:
            continue
        lo, hi = c['eval_vertices']
        mm = c.get('unit_mm', UNIT_MM[c['units']])
        G = read_obj_vertices(os.path.join(a.bench, case, 'gt_neutral.obj'))
        X = read_obj_vertices(os.path.join(a.out, case, 'neutral.obj'))
        hidden = np.zeros(len(T), bool)
        hidden[lo:hi] = True
        hidden[np.array(c['visible_vertices'])] = False
        visible = np.zeros(len(T), bool)
        visible[np.array(c['visible_vertices'])] = True
        rest = similarity(T[visible], G[visible])(T)
        err = lambda P: np.linalg.norm(P[hidden] - G[hidden], axis=1).mean() * mm
        print('| %s | %.2f | %.2f | %.2f |' % (case, err(X), err(fill(L, X, hidden, rest)), err(fill(L, G, hidden, rest))))


if __name__ == '__main__':
    main()
