#!/usr/bin/env bash
# Throughput of the generator: the default manifest (or MANIFEST) end to end on 1 and 2 threads,
# with wall time, candidates/s, the parallel efficiency and the peak memory; then a profiled run
# on one thread (`generate --profile`): per stage and per query, calls and time per candidate.
# Usage: bash scripts/bench-generate.sh [MANIFEST]
set -euo pipefail
cd "$(dirname "$0")/.."
manifest="${1:-datasets/generate.toml}"
cargo build --release --locked -q
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
declare -A wall
for threads in 1 2; do
    /usr/bin/time -f "%e %M" -o "$out/time-$threads" ./target/release/warpgrasp -q --json generate \
        "$manifest" --out "$out/db-$threads" --threads "$threads" > "$out/summary-$threads.json"
    read -r seconds kbytes < "$out/time-$threads"
    wall[$threads]=$seconds
    python3 - "$out/summary-$threads.json" "$threads" "$kbytes" "$out/db-$threads" <<'PY'
import json, sys, glob, os
summary = json.load(open(sys.argv[1]))
threads, kbytes, db = int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
# Variants: warped units hold 1 + h_p + h_r rows per variant; count them from the summary's rows.
wall = summary["wall_s"]
print(f"{threads} thread(s): {summary['candidates']} candidates in {wall:.1f} s = "
      f"{summary['candidates'] / wall:.1f} candidates/s ({summary['candidates'] / wall / threads:.1f} per core), "
      f"{summary['units']} units, peak RSS {kbytes / 1024:.0f} MiB")
PY
done
python3 -c "print(f'parallel efficiency (2 threads vs 1): {${wall[1]} / (2 * ${wall[2]}) * 100:.0f} %')"
echo "profile (1 thread; timing every call makes this run slower than the ones above):"
./target/release/warpgrasp generate "$manifest" --out "$out/db-profile" --threads 1 --profile \
    2> /dev/null | sed -n '/operation/,/^  open it/p' | grep -v '^  open it'
