#!/usr/bin/env python3
"""Part labels for the YCB scans in ../shared/objects/ycb/, by documented geometric rules.

Writes datasets/ycb/parts/<folder>.json (the sidecar `warpgrasp` reads: the category's part
names and one part index per vertex of nontextured.ply, in file order). Deterministic: rerunning
it rewrites the same files. Needs numpy (target/pyenv has it: scripts/setup.sh).

The scans stand on the table plane, z up (the hammer lies flat). Rules, all on vertices:

- mug (025_mug): its axis is vertical through the middle of its lowest 10 % of height; in each
  5 mm slice of height the body's radius is the slice's 75th percentile of distances from the
  axis (the handle covers a small sector, the inner wall is nearer); a vertex farther than that
  radius plus 4 mm is the handle, the rest the body.
- bottles (006_mustard_bottle, 021_bleach_cleanser): the same axis; the radius of each 5 mm slice
  is its 90th percentile; the neck starts at the first slice above the widest one whose radius is
  under 60 % of the widest; above it, the lower half of the remaining height is the neck and the
  upper half the cap; below, the body.
- hammer (048_hammer): its long axis is the vertices' first principal direction in the table
  plane; in each 5 mm slice along it the width across is the slice's extent in the other
  direction of the plane; slices wider than 1.8 times the median slice width are the head, the
  rest the handle.

- drill (035_power_drill, lying on its side, barrel along x, grip along y): in 5 mm slices of
  y, the grip is the longest run of slices narrower (in x) than half the widest; above it the
  barrel, below it the battery (the barrel must be the wider end); the barrel's front 30 % (the
  end farther from the grip's median x) is the chuck, the rest of it the body; the trigger is the
  grip's front 15 mm (per slice) in the upper half of the grip's height.
- spray bottle (022_windex_bottle): the sprayer head is the piece above the largest empty band
  of height in the upper half; the bottle's top 20 % of height is the shoulder, the rest the body;
  the front is the side the head overhangs the bottle most (in y), and the trigger the head's
  vertices within 25 mm of its front and below its top 12 mm.

Usage: python3 scripts/label-ycb-parts.py [YCB_FOLDER]
"""

import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SLICE = 0.005


def read_ply_vertices(path):
    """The vertex positions of an ASCII PLY file, in file order."""
    with open(path) as f:
        count = 0
        line = f.readline()
        if not line.startswith("ply"):
            raise SystemExit(f"{path}: not a PLY file")
        while True:
            line = f.readline()
            if not line:
                raise SystemExit(f"{path}: no end_header")
            if line.startswith("format") and "ascii" not in line:
                raise SystemExit(f"{path}: only ASCII PLY is read here")
            if line.startswith("element vertex"):
                count = int(line.split()[2])
            if line.startswith("end_header"):
                break
        return np.array([[float(x) for x in f.readline().split()[:3]] for _ in range(count)])


def vertical_axis(v):
    """The xy centre of the lowest 10 % of the object's height."""
    z = v[:, 2]
    low = v[z < z.min() + 0.1 * (z.max() - z.min())]
    return 0.5 * (low[:, :2].min(0) + low[:, :2].max(0))


def slice_radii(v, centre, percentile):
    """Per vertex: its distance from the vertical axis, and its height slice's percentile."""
    radial = np.linalg.norm(v[:, :2] - centre, axis=1)
    index = np.floor((v[:, 2] - v[:, 2].min()) / SLICE).astype(int)
    radius = np.zeros(index.max() + 1)
    for i in range(len(radius)):
        if np.any(index == i):
            radius[i] = np.percentile(radial[index == i], percentile)
    return radial, index, radius


def label_mug(v):
    radial, index, radius = slice_radii(v, vertical_axis(v), 75)
    handle = radial > radius[index] + 0.004
    return ["body", "handle"], handle.astype(int)


def label_bottle(v):
    _, index, radius = slice_radii(v, vertical_axis(v), 90)
    widest = int(np.argmax(radius))
    narrow = [i for i in range(widest, len(radius)) if radius[i] < 0.6 * radius[widest]]
    neck_start = narrow[0] if narrow else len(radius)
    z = v[:, 2] - v[:, 2].min()
    start = neck_start * SLICE
    split = start + 0.5 * (z.max() - start)
    parts = np.where(z < start, 0, np.where(z < split, 1, 2))
    return ["body", "neck", "cap"], parts


def label_hammer(v):
    xy = v[:, :2] - v[:, :2].mean(0)
    _, _, axes = np.linalg.svd(xy, full_matrices=False)
    along, across = xy @ axes[0], xy @ axes[1]
    index = np.floor((along - along.min()) / SLICE).astype(int)
    width = np.zeros(index.max() + 1)
    for i in range(len(width)):
        if np.any(index == i):
            width[i] = np.ptp(across[index == i])
    head = width[index] > 1.8 * np.median(width[width > 0])
    return ["handle", "head"], head.astype(int)


def slices(values, step=SLICE):
    """Per vertex: the index of its `step`-wide slice of `values`."""
    return np.floor((values - values.min()) / step).astype(int)


def label_drill(v):
    x, y = v[:, 0], v[:, 1]
    index = slices(y)
    width = np.array([np.ptp(x[index == i]) if np.any(index == i) else 0 for i in range(index.max() + 1)])
    # The grip: the longest run of slices under half the widest, between the wide ones at the
    # top (barrel) and the bottom (battery); the barrel is the wider of the two ends.
    runs, start = [], None
    for i, w in enumerate(list(width < 0.5 * width.max()) + [False]):
        if w and start is None:
            start = i
        if not w and start is not None:
            runs.append((i - start, start, i - 1))
            start = None
    _, grip_lo, grip_hi = max(runs)
    top, bottom = index > grip_hi, index < grip_lo
    if width[index[bottom]].max(initial=0) > width[index[top]].max(initial=0):
        raise SystemExit("drill: expected the barrel at +y, the battery at -y")
    grip = ~top & ~bottom
    # The front (the chuck's side) is the barrel's end farther from the grip's middle.
    grip_middle = np.median(x[grip])
    front = -1.0 if grip_middle - x[top].min() > x[top].max() - grip_middle else 1.0
    ahead = front * (x - grip_middle)
    barrel_front = ahead[top].max()
    parts = np.zeros(len(v), dtype=int)  # body
    parts[bottom] = 3  # battery
    parts[top & (ahead > barrel_front - 0.3 * np.ptp(ahead[top]))] = 4  # chuck
    parts[grip] = 1
    # The trigger: the grip's front 15 mm in the upper half of its height.
    grip_front = np.array([ahead[grip & (index == i)].max() if np.any(grip & (index == i)) else 0
                           for i in range(index.max() + 1)])
    upper = y > y[grip].min() + 0.5 * np.ptp(y[grip])
    parts[grip & upper & (ahead > grip_front[index] - 0.015)] = 2
    return ["body", "grip", "trigger", "battery", "chuck"], parts


def label_spray_bottle(v):
    y, z = v[:, 1], v[:, 2]
    # The head is a separate piece above the largest empty band of height in the upper half.
    levels = np.sort(z)
    gaps = np.diff(levels)
    upper = levels[:-1] > z.min() + 0.5 * np.ptp(z)
    cut = levels[np.argmax(np.where(upper, gaps, 0))] + 1e-6
    head, bottle = z > cut, z <= cut
    parts = np.zeros(len(v), dtype=int)  # body
    parts[bottle & (z > z[bottle].min() + 0.8 * np.ptp(z[bottle]))] = 1  # shoulder
    parts[head] = 2
    # The front is the side the head overhangs the bottle most; the trigger hangs there, below
    # the head's top 12 mm and within 25 mm of its front.
    middle = np.median(y[bottle])
    front = 1.0 if y[head].max() - middle > middle - y[head].min() else -1.0
    ahead = front * (y - middle)
    parts[head & (ahead > ahead[head].max() - 0.025) & (z < z[head].max() - 0.012)] = 3
    return ["body", "shoulder", "head", "trigger"], parts


RULES = {
    "025_mug": label_mug,
    "006_mustard_bottle": label_bottle,
    "021_bleach_cleanser": label_bottle,
    "048_hammer": label_hammer,
    "035_power_drill": label_drill,
    "022_windex_bottle": label_spray_bottle,
}


def main():
    ycb = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT.parent / "shared/objects/ycb"
    out = ROOT / "datasets/ycb/parts"
    out.mkdir(parents=True, exist_ok=True)
    for folder, rule in RULES.items():
        vertices = read_ply_vertices(ycb / folder / "nontextured.ply")
        names, parts = rule(vertices)
        counts = {n: int(np.sum(parts == i)) for i, n in enumerate(names)}
        labels = {"parts": names, "vertex_parts": [int(p) for p in parts]}
        path = out / f"{folder}.json"
        path.write_text(json.dumps(labels, separators=(",", ":")) + "\n")
        print(f"{path.relative_to(ROOT)}: {counts}")


if __name__ == "__main__":
    main()
