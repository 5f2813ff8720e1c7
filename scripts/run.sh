#!/usr/bin/env bash
# The main job: the grasp database of the default manifest (datasets/generate.toml: the demo
# bottle's grasp transferred onto the default dataset's bottles, warped and naive, every
# candidate) written to db/ as Parquet. Extra arguments go to `warpgrasp generate`
# (for example --threads 1, --json, --resume).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --locked
./target/release/warpgrasp generate datasets/generate.toml --out db "$@"
# The Python packages (for scripts/analyze.py on the database) installed meanwhile.
wait_for_python
