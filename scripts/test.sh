#!/usr/bin/env bash
# The whole test suite: unit, integration, property and CLI tests, doc tests, and every benchmark
# run once as a test. Everything builds in the release profile, which the main job shares.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo test --release --locked --all-targets
cargo test --release --locked --doc
