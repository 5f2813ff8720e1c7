#!/usr/bin/env python3
"""Reference wrench-hull quality through SciPy's ConvexHull (qhull via SciPy): a code path
independent of warpgrasp's. Reads {"sets": [[[w1..w6], ...], ...]} from argv[1], writes
[{"epsilon", "volume", "inside"}, ...] to argv[2]. Used by tests/suite/quality_scipy.rs."""
import json
import sys

import numpy as np
from scipy.spatial import ConvexHull

with open(sys.argv[1]) as f:
    sets = json.load(f)["sets"]
out = []
for points in sets:
    hull = ConvexHull(np.asarray(points, dtype=float))
    offsets = hull.equations[:, -1]  # normal . x + offset <= 0 inside, unit outward normals
    out.append({
        "epsilon": float(max(0.0, np.min(-offsets))),
        "volume": float(hull.volume),
        "inside": bool(np.all(offsets < 0.0)),
    })
with open(sys.argv[2], "w") as f:
    json.dump(out, f)
