#!/usr/bin/python3
"""Every kind of .glb facexfer writes passes the Khronos glTF validator with 0 errors and 0 warnings.

Fits ict-dev's coarse case (its manual landmarks: quick) twice with the facexfer binary: once as
it comes (the neutral with 53 morph targets and the template's materials, and overlay/target.glb), once
with an animation and the shells dropped; then runs tests/validator/validate.mjs (npm
gltf-validator, which scripts/setup-debian.sh installs) on the three files.

usage: validator_test.py FACEXFER_BINARY SHARED_DIR
"""
import os, shutil, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SKIPPED = 77  # ctest's SKIP_RETURN_CODE for this test


def main():
    binary, shared = sys.argv[1], sys.argv[2]
    installed = os.path.isfile(os.path.join(HERE, 'node_modules', 'gltf-validator', 'package.json'))
    missing = [what for what, ok in (('node', shutil.which('node')), ('gltf-validator (tests/validator/node_modules)', installed),
                                     (shared, os.path.isdir(shared))) if not ok]
    if missing:
        if os.environ.get('CI'):
            print('FAIL: missing %s (install with scripts/setup-debian.sh)' % ', '.join(missing)); return 1
        print('skipped: missing %s' % ', '.join(missing)); return SKIPPED
    case = os.path.join(shared, 'bench', 'ict-dev', 'ict-04-coarse-zup')
    env = dict(os.environ, FACEXFER_DATA=os.path.join(shared, 'data'))
    with tempfile.TemporaryDirectory() as tmp:
        files = []
        for name, extra in (('plain', []), ('animated', ['--sweep', '8', '--shells', 'drop'])):
            out = os.path.join(tmp, name)
            r = subprocess.run([binary, 'fit', '--target', os.path.join(case, 'target.obj'), '--target-landmarks',
                                os.path.join(case, 'manual_landmarks.pp'), '--out', out, '-q', '--no-previews'] + extra,
                               capture_output=True, text=True, env=env)
            if r.returncode != 0:
                print('FAIL: facexfer fit %s exited %d: %s' % (name, r.returncode, r.stderr.strip())); return 1
            files.append(os.path.join(out, name + '.glb'))
        files.append(os.path.join(tmp, 'plain', 'overlay', 'target.glb'))
        r = subprocess.run(['node', os.path.join(HERE, 'validate.mjs')] + files, capture_output=True, text=True)
        print(r.stdout.strip())
        if r.returncode != 0:
            print('FAIL: the validator found errors or warnings (exit %d) %s' % (r.returncode, r.stderr.strip())); return 1
        print('ok   %d .glb files: 0 errors, 0 warnings' % len(files))
    return 0


if __name__ == '__main__':
    sys.exit(main())
