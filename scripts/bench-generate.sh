#!/usr/bin/env bash
# Throughput of the generator: the default manifest (or MANIFEST) end to end on 1 and 2 threads,
# first with the physics validation off (`--validate none`: the candidates alone, the figure the
# throughput targets are stated in), then with the manifest's own validation (best first by
# default); wall time, computed candidates/s per core (skipped rows are not computed), thread-
# seconds per transfer, the parallel efficiency and the peak memory of each; then a profiled run
# on one thread (`generate --profile`): per stage and per query, calls and time per candidate.
#
# Each run also prints one machine-readable line, `bench-generate {JSON}` (commit, manifest,
# validation, threads, candidates, computed, wall_s, computed_per_core_s, core_s_per_transfer,
# peak_rss_mib), for a CI job to keep as a history. With BENCH_HISTORY=FILE the lines are
# appended to FILE (JSON lines) and each run is compared with the last line of FILE for the same
# manifest, validation and threads (the previous commit's run on the same runner): the ratio of
# computed candidates/s per core, new over old. With BENCH_MAX_SLOWDOWN=R as well (for instance
# 1.3), the script exits with status 6 after every run when any run was more than R times slower
# than its previous one.
# WARPGRASP=BINARY runs that binary instead of building target/release/warpgrasp.
# Usage: bash scripts/bench-generate.sh [MANIFEST]
set -euo pipefail
cd "$(dirname "$0")/.."
manifest="${1:-datasets/generate.toml}"
warpgrasp="${WARPGRASP:-}"
if [ -z "$warpgrasp" ]; then
    cargo build --release --locked -q
    warpgrasp=./target/release/warpgrasp
fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
history="${BENCH_HISTORY:-}"
: > "$out/slow"
for validation in none manifest; do
    if [ "$validation" = none ]; then
        flags=(--validate none)
        echo "physics validation off:"
    else
        flags=()
        echo "physics validation as the manifest says:"
    fi
    declare -A wall
    for threads in 1 2; do
        run="$validation-$threads"
        "$warpgrasp" -q --json generate "$manifest" --out "$out/db-$run" \
            --threads "$threads" "${flags[@]}" > "$out/summary-$run.json"
        wall[$threads]=$(python3 -c "import json; print(json.load(open('$out/summary-$run.json'))['wall_s'])")
        python3 - "$out/summary-$run.json" "$commit" "$manifest" "$validation" "$history" \
            "${BENCH_MAX_SLOWDOWN:-}" "$out/slow" <<'PY'
import json, sys
from pathlib import Path
summary = json.load(open(sys.argv[1]))
commit, manifest, validation, history, limit, slow = sys.argv[2:8]
line = {
    "commit": commit,
    "manifest": manifest,
    "validation": validation,
    "threads": summary["threads"],
    "units": summary["units"],
    "candidates": summary["candidates"],
    "computed": summary["computed"],
    "wall_s": round(summary["wall_s"], 3),
    "computed_per_core_s": round(summary["computed_per_core_s"], 1),
    "core_s_per_transfer": round(summary["core_s_per_transfer"], 3),
    "peak_rss_mib": None if summary["peak_rss_mib"] is None else round(summary["peak_rss_mib"], 1),
}
rss = "?" if line["peak_rss_mib"] is None else f"{line['peak_rss_mib']:.0f}"
print(f"  {line['threads']} thread(s): {line['computed']} computed candidates in {line['wall_s']:.1f} s = "
      f"{line['computed_per_core_s']:.1f} per core, {line['core_s_per_transfer']:.2f} core-s per "
      f"transfer ({line['units']} units), peak RSS {rss} MiB")
if history:
    path = Path(history)
    same = lambda old: all(old.get(k) == line[k] for k in ("manifest", "validation", "threads"))
    previous = [json.loads(l) for l in path.read_text().splitlines() if l.strip()] if path.is_file() else []
    previous = [old for old in previous if same(old)]
    if previous:
        old = previous[-1]
        ratio = line["computed_per_core_s"] / old["computed_per_core_s"]
        print(f"    vs {old['commit']}: {ratio:.2f} times its computed candidates/s per core")
        if limit and ratio < 1 / float(limit):
            with open(slow, "a") as f:
                f.write(f"{manifest} {validation} {line['threads']} thread(s): {1 / ratio:.2f} times slower\n")
    with path.open("a") as f:
        f.write(json.dumps(line) + "\n")
print("bench-generate " + json.dumps(line))
PY
    done
    python3 -c "print(f'  parallel efficiency (2 threads vs 1): {${wall[1]} / (2 * ${wall[2]}) * 100:.0f} %')"
    unset wall
done
echo "profile (1 thread, validation as the manifest says; timing every call makes this run slower):"
"$warpgrasp" generate "$manifest" --out "$out/db-profile" --threads 1 --profile \
    2> /dev/null | sed -n '/operation/,/^  open it/p' | grep -v '^  open it'
if [ -s "$out/slow" ]; then
    echo "slower than BENCH_MAX_SLOWDOWN=${BENCH_MAX_SLOWDOWN}:" >&2
    cat "$out/slow" >&2
    exit 6
fi
