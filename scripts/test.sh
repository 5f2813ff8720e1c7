#!/usr/bin/env bash
# The whole test suite: doc tests, then unit, integration (tests/suite/), property and CLI tests,
# and every benchmark run once as a test. Everything builds in the release profile, which the
# main job shares (scripts/setup.sh builds qhull-sys first, so that the crates above it are
# built once).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo test --release --locked --doc
# Built first, so that the Python packages install while it builds; the tests need them.
cargo test --release --locked --all-targets --no-run
wait_for_python
cargo test --release --locked --all-targets
