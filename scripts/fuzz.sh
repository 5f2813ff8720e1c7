#!/usr/bin/env bash
# Fuzzes every parser with cargo fuzz (libFuzzer, nightly toolchain): OBJ, STL, PLY (target
# mesh), URDF +
# hand sidecar, the TOML inputs (grasp, manifest, recipe) and contacts JSON. Seed corpora come
# from the committed fixtures and datasets. Usage: bash scripts/fuzz.sh [SECONDS] [TARGET...]
# (default 30 s per target: a smoke run; give 600 for the 10-minute runs). A crash leaves its
# input in fuzz/artifacts/TARGET/; turn it into a regression test in tests/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(mesh urdf toml_files contacts)
rustup toolchain list | grep -q nightly || rustup toolchain install nightly --profile minimal
command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked

seed() { # target files...
    local dir="fuzz/corpus/$1"
    shift
    mkdir -p "$dir"
    for f in "$@"; do cp "$f" "$dir/$(basename "$f")"; done
}
# Mesh seeds carry the format byte the target reads first (0 OBJ, 1 STL, 2 PLY).
mkdir -p fuzz/corpus/mesh
for f in tests/fixtures/*.obj tests/fixtures/*.stl tests/fixtures/*.ply; do
    case $f in *.obj) b='\0' ;; *.stl) b='\1' ;; *.ply) b='\2' ;; esac
    { printf "$b"; cat "$f"; } > "fuzz/corpus/mesh/$(basename "$f")"
done
seed toml_files datasets/grasps/*.toml datasets/recipes/*.toml datasets/*.toml datasets/demo/*.toml
# A hand's own recipes share their names with the shared ones: copied under the hand's prefix.
for f in datasets/recipes/*/*.toml; do
    cp "$f" "fuzz/corpus/toml_files/$(basename "$(dirname "$f")")_$(basename "$f")"
done
seed contacts tests/fixtures/*.json
mkdir -p fuzz/corpus/urdf
for hand in datasets/hands/dlr_hit2/dlr_hit2; do
    # URDF, a NUL, then the sidecar without its urdf line (the target writes that itself).
    { cat "$hand.urdf"; printf '\0'; grep -v '^urdf' "$hand.toml"; } > fuzz/corpus/urdf/dlr_hit2
done
for target in "${targets[@]}"; do
    echo "fuzzing $target for $seconds s" >&2
    (cd fuzz && cargo +nightly fuzz run "$target" "corpus/$target" -- -max_total_time="$seconds" \
        -print_final_stats=1 2>&1 | grep -E "stat::number_of_executed_units|cov:|ERROR|panicked" | tail -3)
done
