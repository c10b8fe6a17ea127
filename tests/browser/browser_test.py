#!/usr/bin/python3
"""Browser test of the batch report and the 3D viewer, in headless Chromium (Debian `chromium`).

A small batch (ict-dev's coarse case with its manual landmarks, and a broken target) is run with
the facexfer binary; then Chromium, with no network, opens report.html and viewer.html from
file:// and the test checks: no console errors, one table row per target, the viewer loads the
.glb and its 53 expressions, the head is drawn (non-background pixels where the face is), and
moving an expression slider (viewer.html?weights=jawOpen:1) changes the picture, the template's
material groups arrive as the .glb's primitives, the eyes show sclera-white pixels (the
see-through shells blended over them, not opaque flaps), which the cheek does not, and
iris-coloured ones, and no dark band lies under them (the lash cards are left out).

usage: browser_test.py FACEXFER_BINARY SHARED_DIR
"""
import html, json, os, re, shutil, subprocess, sys, tempfile

import numpy as np
from PIL import Image

CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
                  '--allow-file-access-from-files', '--no-first-run', '--disable-extensions', '--disable-background-networking',
                  '--proxy-server=127.0.0.1:9', '--window-size=1000,700', '--virtual-time-budget=30000',
                  '--enable-logging=stderr', '--v=0']
BACKGROUND = np.array([0x30, 0x30, 0x30])
VIEW = 700  # px: the 3D view of a 1000 x 700 window (the panel takes 300 on the right)
SKIPPED = 77  # ctest's SKIP_RETURN_CODE for this test


def chromium(extra, url, profile):
    p = subprocess.run(['chromium'] + CHROMIUM_FLAGS + ['--user-data-dir=' + profile] + extra + [url],
                       capture_output=True, text=True, timeout=180)
    errors = [l for l in p.stderr.splitlines() if 'CONSOLE' in l and re.search(r'Uncaught|Error|error', l)
              and 'GL Driver Message' not in l]
    return p.stdout, errors


# Landmarks bounding each eye's opening and a patch of cheek (names as landmarks.json has them).
EYES = (['right_eye_outer', 'ibug68_37', 'ibug68_38', 'right_eye_inner', 'ibug68_40', 'ibug68_41'],
        ['left_eye_inner', 'ibug68_43', 'ibug68_44', 'left_eye_outer', 'ibug68_46', 'ibug68_47'])
CHEEK = ['ibug68_02', 'ibug68_03', 'ibug68_31', 'ibug68_29']


def whitish_fraction(shot, points):
    """Share of the pixels in the points' bounding box that are bright and nearly grey (sclera),
    where lit skin is clearly reddish (its red exceeds its blue by far more)."""
    if len(points) < 3:
        return 0.0
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    x0, x1 = int(max(0, min(xs))), int(min(shot.shape[1] - 1, max(xs)))
    y0, y1 = int(max(0, min(ys))), int(min(shot.shape[0] - 1, max(ys)))
    if x1 <= x0 or y1 <= y0:
        return 0.0
    box = shot[y0:y1 + 1, x0:x1 + 1].astype(float)
    top, bottom = box.max(axis=2), box.min(axis=2)
    return float(((top > 130) & (top - bottom < 0.12 * top)).mean())


def box_of(shot, points, below=0.0):
    """The pixels of the points' bounding box; with `below`, the strip that many box heights tall
    under it instead."""
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    x0, x1 = int(max(0, min(xs))), int(min(shot.shape[1] - 1, max(xs)))
    y0, y1 = int(max(0, min(ys))), int(min(shot.shape[0] - 1, max(ys)))
    if below:
        y0, y1 = y1 + 1, int(min(shot.shape[0] - 1, y1 + 1 + below * (y1 - y0)))
    return shot[y0:y1 + 1, x0:x1 + 1].astype(float)


def iris_fraction(shot, points):
    """Share of the eye's box with the iris' colour: bluer than red by a margin (the built-in
    look's grey-blue iris), where the sclera is grey and skin, lids and lashes are reddish."""
    if len(points) < 3:
        return 0.0
    box = box_of(shot, points)
    return float((box[..., 2] > box[..., 0] + 12).mean()) if box.size else 0.0


def luminance(pixels):
    return 0.2126 * pixels[..., 0] + 0.7152 * pixels[..., 1] + 0.0722 * pixels[..., 2]


def under_eye_shade(shot, eye, cheek):
    """How dark the strip under the eye's box is (half the box tall) against the cheek: its
    10th-percentile luminance over the cheek's median (a band of lash cards drew it dark)."""
    strip, patch = box_of(shot, eye, below=0.5), box_of(shot, cheek)
    if not strip.size or not patch.size:
        return 0.0
    return float(np.percentile(luminance(strip), 10) / np.median(luminance(patch)))


def main():
    binary, shared = sys.argv[1], sys.argv[2]
    failures = []
    def check(ok, what):
        print(('ok   ' if ok else 'FAIL ') + what)
        if not ok:
            failures.append(what)

    if shutil.which('chromium') is None or not os.path.isdir(shared):
        missing = 'chromium' if shutil.which('chromium') is None else shared
        if os.environ.get('CI'):
            print('FAIL: %s missing (install with scripts/setup-debian.sh)' % missing); return 1
        print('skipped: %s missing' % missing); return SKIPPED
    case = os.path.join(shared, 'bench', 'ict-dev', 'ict-04-coarse-zup')
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, 'broken.obj'), 'w') as f:
            f.write('v 0 0 0\nf 1 2 3\n')
        with open(os.path.join(tmp, 'list.csv'), 'w') as f:
            f.write('mesh,landmarks,name\n%s,%s,coarse\nbroken.obj,,broken\n' % (
                os.path.join(case, 'target.obj'), os.path.join(case, 'manual_landmarks.pp')))
        out = os.path.join(tmp, 'out')
        env = dict(os.environ, FACEXFER_DATA=os.path.join(shared, 'data'))  # the template, wherever the build is
        r = subprocess.run([binary, 'batch', '--targets', os.path.join(tmp, 'list.csv'), '--out', out, '--sweep', '8', '-q',
                            '--cache-dir', os.path.join(tmp, 'cache')],
                           capture_output=True, text=True, env=env)
        check(r.returncode == 6, 'batch exits 6 with one broken target (got %d: %s)' % (r.returncode, r.stderr.strip()))
        for f in ('report.html', 'viewer.html', 'three/three.min.js', 'coarse/coarse.glb', 'coarse/preview.png'):
            check(os.path.exists(os.path.join(out, f)), f + ' written')
        profile = os.path.join(tmp, 'profile')

        dom, errors = chromium(['--dump-dom'], 'file://' + os.path.join(out, 'report.html'), profile)
        check(not errors, 'report.html: no console errors %s' % errors)
        rows = re.findall(r'<tr class="(\w+)"', dom)
        check(len(rows) == 2, 'report.html: one row per target (%d)' % len(rows))
        check(rows[:1] == ['failed'], 'report.html: failures first (%s)' % rows)
        check('facexfer batch report: 2 targets' in dom, 'report.html: its script ran (title)')

        viewer = 'file://' + os.path.join(out, 'viewer.html') + '?target=coarse'
        dom, errors = chromium(['--dump-dom'], viewer, profile)
        check(not errors, 'viewer.html: no console errors %s' % errors)
        check('data-ready="53"' in dom, 'viewer.html: the .glb and its 53 expressions loaded')
        check('data-errors' not in dom, 'viewer.html: no error reported by the page')
        # Drawn on demand: the empty page and the loaded head (at least 2 frames), then over the
        # 30 s of virtual time an idle page adds none (drawing continuously: about 1800).
        frames = re.search(r'data-frames="(\d+)"', dom)
        frames = int(frames.group(1)) if frames else 0
        check(2 <= frames <= 20, 'viewer.html: drawn when something changed, not continuously (%d frames)' % frames)

        materials = re.search(r'data-materials="([^"]*)"', dom)
        materials = materials.group(1).split(',') if materials else []
        check(len(materials) == 17 and 'M_ScleraLeft' in materials and 'M_ScleraLeft.clear' in materials
              and 'M_IrisLeft.iris' in materials and 'M_IrisRight.pupil' in materials and 'M_EyeLashes' not in materials,
              'viewer.html: one mesh per template material group drawn, clear cornea, iris and pupil, no lash cards (%d: %s)'
              % (len(materials), materials))

        # Where the fitted eyes and a cheek are on the picture (the page projects landmarks.json).
        dom, errors = chromium(['--dump-dom'], viewer + '&probe=1', profile)
        probe = re.search(r'data-landmark-view="([^"]*)"', dom)
        check(probe is not None and not errors, 'viewer.html?probe=1: landmark positions reported %s' % errors)
        view = json.loads(html.unescape(probe.group(1))) if probe else {}
        # Half view heights from the centre, y up -> pixels of the screenshot's 700 x 700 view.
        pixels = {n: (VIEW / 2 + x * VIEW / 2, VIEW / 2 - y * VIEW / 2) for n, (x, y) in view.items()}

        shots = []
        for i, query in enumerate(('', '&weights=jawOpen:1')):
            png = os.path.join(tmp, 'shot%d.png' % i)
            chromium(['--screenshot=' + png], viewer + query, profile)
            check(os.path.exists(png), 'screenshot %d taken' % i)
            shots.append(np.asarray(Image.open(png).convert('RGB')).astype(int) if os.path.exists(png) else None)
        if all(s is not None for s in shots):
            canvas = shots[0][:, :VIEW]  # the 3D view (the panel is on the right)
            head = np.abs(canvas - BACKGROUND).sum(axis=2) > 30
            check(head.mean() > 0.2, 'the head is drawn: %.0f %% of the view is not background' % (100 * head.mean()))
            centre = head[250:450, 250:450].mean()
            check(centre > 0.9, 'the face fills the middle of the view (%.0f %%)' % (100 * centre))
            changed = (np.abs(shots[1][:, :700] - shots[0][:, :700]).sum(axis=2) > 30).mean()
            check(changed > 0.005, 'moving the jawOpen slider changes the picture (%.2f %% of pixels)' % (100 * changed))
            if pixels:
                for eye in EYES:
                    # measured: 29-43 % here (40-42 % before the irises); 5 % with --shells opaque, whose grey flaps cover the eyes
                    white = whitish_fraction(shots[0], [pixels[n] for n in eye if n in pixels])
                    check(white > 0.15, 'sclera-white pixels in the eye around %s (%.0f %%)' % (eye[0], 100 * white))
                    # measured: 18-22 % here; 0 % before the irises were drawn (black dots)
                    iris = iris_fraction(shots[0], [pixels[n] for n in eye if n in pixels])
                    check(iris > 0.1, 'iris-coloured pixels in the eye around %s (%.1f %%)' % (eye[0], 100 * iris))
                cheek = [pixels[n] for n in CHEEK if n in pixels]
                for eye in EYES:
                    # measured: 0.92-0.93 here; 0.55-0.64 with the lash cards drawn (a dark band)
                    shade = under_eye_shade(shots[0], [pixels[n] for n in eye if n in pixels], cheek)
                    check(shade > 0.75, 'no dark band under the eye around %s (%.2f of the cheek)' % (eye[0], shade))
                white = whitish_fraction(shots[0], cheek)
                check(len(cheek) == len(CHEEK) and white < 0.02, 'the cheek is skin, not white (%.1f %%)' % (100 * white))
    print('%d failure(s)' % len(failures))
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
