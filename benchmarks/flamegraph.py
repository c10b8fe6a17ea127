#!/usr/bin/python3
"""A flame graph (Gregg, "The Flame Graph", CACM 59(6), 2016) of a `perf record -g` profile, as a
self-contained SVG: each box a function, its width the share of samples with it on the stack,
stacked callee over caller. Debian 12 packages no flame graph tool, hence this one.

  perf record -F 499 --call-graph dwarf,16384 -o fit.data build/facexfer fit ...
  perf script -i fit.data | benchmarks/flamegraph.py --title "facexfer fit, ict-01" > flame.svg

Functions under `--min-percent` of the samples are left out (with their callees); names are
shortened (arguments and templates dropped) for reading, and given whole in each box's tooltip.
Stacks perf could not unwind to `_start` or a thread's `clone3` are towers rooted at their
outermost known frame.
"""
import argparse, html, re, sys, zlib
from collections import defaultdict


def read_stacks(lines):
    """Folded stacks from `perf script` text: {(outermost, ..., innermost): samples}."""
    stacks, frames = defaultdict(int), []
    for line in lines:
        line = line.rstrip('\n')
        if not line.strip():
            if frames:
                stacks[folded(frames)] += 1
            frames = []
        elif line.startswith((' ', '\t')):
            parts = line.strip().split(None, 1)
            if len(parts) == 2:
                name = re.sub(r'\+0x[0-9a-f]+$', '', parts[1].rsplit(' (', 1)[0])
                frames.append(name)
        # a sample's header line (command, pid, time, event) starts at column 0: skipped
    if frames:
        stacks[folded(frames)] += 1
    return stacks


def folded(frames):
    """Outermost first, unknown frames (JIT code) left out. A stack perf could not unwind to its
    root (`_start`, or `clone3` for a thread) keeps its outermost known frame as its root: a tower
    of its own, not grafted onto a guessed caller."""
    return tuple(f for f in reversed(frames) if f != '[unknown]')


def short(name):
    """A function's name without arguments and template parameters."""
    out, depth = [], 0
    for ch in name:
        if ch in '<(':
            depth += 1
        elif ch in '>)':
            depth = max(0, depth - 1)
        elif depth == 0:
            out.append(ch)
    s = ''.join(out).replace('(anonymous namespace)::', '')
    return s.split(' ')[-1] or name


def tree(stacks):
    """Nested {name: [samples, children]} from the folded stacks."""
    root = [0, {}]
    for stack, n in stacks.items():
        root[0] += n
        node = root
        for f in stack:
            node = node[1].setdefault(f, [0, {}])
            node[0] += n
    return root


def svg(root, title, width=1200, row=16, min_share=0.005):
    total = root[0]
    boxes = []

    def walk(node, x, depth):
        for name, child in sorted(node[1].items(), key=lambda kv: -kv[1][0]):
            w = child[0] / total
            if w < min_share:
                continue
            boxes.append((x, depth, w, name, child[0]))
            walk(child, x, depth + 1)
            x += w

    walk(root, 0.0, 0)
    depth = max((b[1] for b in boxes), default=0) + 1
    height = (depth + 2) * row
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="monospace" font-size="11">',
           f'<text x="4" y="{row - 4}">{html.escape(title)} ({total} samples; width = share of samples '
           f'with the function on the stack)</text>']
    for x, d, w, name, n in boxes:
        px, pw, py = x * width, w * width, height - (d + 1) * row
        hue = 20 + zlib.crc32(short(name).encode()) % 40  # warm colours, the same for a name in every run
        label = short(name)
        chars = int(pw / 7)
        text = label if len(label) <= chars else (label[:max(0, chars - 2)] + '..' if chars > 3 else '')
        out.append(f'<g><title>{html.escape(name)}: {n} samples, {100 * n / total:.1f} %</title>'
                   f'<rect x="{px:.1f}" y="{py}" width="{max(pw - 0.5, 0.5):.1f}" height="{row - 1}" '
                   f'fill="hsl({hue},85%,60%)"/>'
                   f'<text x="{px + 2:.1f}" y="{py + row - 4}">{html.escape(text)}</text></g>')
    out.append('</svg>')
    return '\n'.join(out) + '\n'


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--title', default='perf profile')
    ap.add_argument('--min-percent', type=float, default=0.5)
    ap.add_argument('--width', type=int, default=1200)
    a = ap.parse_args()
    sys.stdout.write(svg(tree(read_stacks(sys.stdin)), a.title, a.width, min_share=a.min_percent / 100))


if __name__ == '__main__':
    main()
