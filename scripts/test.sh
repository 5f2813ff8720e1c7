#!/usr/bin/env bash
# The whole test suite: doc tests, then unit, integration (tests/suite/), property and CLI tests,
# and every benchmark run once as a test. Everything builds in the release profile, which the
# main job shares. The doc tests come first: run last in a clean clone, they found qhull-sys
# stale and rebuilt it and warpgrasp (about 2 minutes); first, they share the one build.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo test --release --locked --doc
cargo test --release --locked --all-targets
