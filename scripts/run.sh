#!/usr/bin/env bash
# The main job on the embedded default data. Until the generator lands this inspects the bundled
# demo mesh; extra arguments go to `warpgrasp inspect` (for example --json).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --locked
./target/release/warpgrasp inspect datasets/demo/bottle.obj "$@"
