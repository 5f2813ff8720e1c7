#!/usr/bin/env bash
# Grasp-quality benchmark: criterion for warpgrasp, then SciPy's ConvexHull on the very same
# wrench sets (one thread each), so the speed ratio comes from one run on one machine.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo bench --locked --bench stages -- --noplot quality/ 2>&1 | grep -E "^quality|time:" | grep -v "change"
wait_for_python
"$WARPGRASP_PYTHON" - <<'PY'
import json, time
import numpy as np
from scipy.spatial import ConvexHull
for points in json.load(open("target/quality-bench-sets.json")):
    p = np.asarray(points)
    runs = 200
    start = time.perf_counter()
    for _ in range(runs):
        h = ConvexHull(p)
        eps, vol = -h.equations[:, -1].max(), h.volume
    print(f"scipy ConvexHull {len(p):4d} wrenches: {(time.perf_counter() - start) / runs * 1e3:8.3f} ms")
PY
