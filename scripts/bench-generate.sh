#!/usr/bin/env bash
# Throughput of the generator: the default manifest (or MANIFEST) end to end on 1 and 2 threads,
# first with the physics validation off (`--validate none`: the candidates alone, the figure the
# throughput targets are stated in), then with the manifest's own validation (best first by
# default); wall time, candidates/s, the parallel efficiency and the peak memory of each; then
# a profiled run on one thread (`generate --profile`): per stage and per query, calls and time
# per candidate.
# Usage: bash scripts/bench-generate.sh [MANIFEST]
set -euo pipefail
cd "$(dirname "$0")/.."
manifest="${1:-datasets/generate.toml}"
cargo build --release --locked -q
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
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
        /usr/bin/time -f "%e %M" -o "$out/time-$run" ./target/release/warpgrasp -q --json \
            generate "$manifest" --out "$out/db-$run" --threads "$threads" "${flags[@]}" \
            > "$out/summary-$run.json"
        read -r seconds kbytes < "$out/time-$run"
        wall[$threads]=$seconds
        python3 - "$out/summary-$run.json" "$threads" "$kbytes" <<'PY'
import json, sys
summary = json.load(open(sys.argv[1]))
threads, kbytes = int(sys.argv[2]), int(sys.argv[3])
wall = summary["wall_s"]
print(f"  {threads} thread(s): {summary['candidates']} candidates in {wall:.1f} s = "
      f"{summary['candidates'] / wall:.1f} candidates/s ({summary['candidates'] / wall / threads:.1f} per core), "
      f"{summary['units']} units, peak RSS {kbytes / 1024:.0f} MiB")
PY
    done
    python3 -c "print(f'  parallel efficiency (2 threads vs 1): {${wall[1]} / (2 * ${wall[2]}) * 100:.0f} %')"
    unset wall
done
echo "profile (1 thread, validation as the manifest says; timing every call makes this run slower):"
./target/release/warpgrasp generate "$manifest" --out "$out/db-profile" --threads 1 --profile \
    2> /dev/null | sed -n '/operation/,/^  open it/p' | grep -v '^  open it'
