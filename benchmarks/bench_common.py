"""Shared helpers of the ict-dev benchmark scripts."""
import numpy as np

# The 9 named points and their iBUG-68 indices (subject's own left/right), as facexfer names them.
NAMED = [('right_eye_outer', 36), ('right_eye_inner', 39), ('left_eye_inner', 42), ('left_eye_outer', 45),
         ('nose_tip', 30), ('subnasale', 33), ('right_mouth_corner', 48), ('left_mouth_corner', 54), ('chin', 8)]


def split_extra(argv):
    """The script's own arguments and the fit options after a `--` (passed on to facexfer)."""
    if '--' not in argv:
        return argv, []
    return argv[:argv.index('--')], argv[argv.index('--') + 1:]


def name_of(k):
    """facexfer's name of iBUG point k: its semantic name, else ibug68_NN."""
    for n, i in NAMED:
        if i == k:
            return n
    return 'ibug68_%02d' % k


def read_obj_vertices(path):
    """The `v` rows of an OBJ file as an N x 3 array."""
    V = []
    with open(path) as f:
        for line in f:
            if line.startswith('v '):
                V.append([float(x) for x in line.split()[1:4]])
    return np.array(V)
