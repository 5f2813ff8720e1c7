#!/usr/bin/env bash
# The selection rule's development set: the evaluation's source grasps transferred onto three
# fresh instances per category (datasets/dev.toml, seed 2) that the default evaluation never
# sees, evaluated once per selection rule of f_g (`--selection reference`, the paper's eq. 9,
# and `--selection contacts`). A rule is chosen here, then evaluated once on the default set.
# Writes datasets/dev/ (git-ignored) and target/selection-dev/RULE/ (report.md and CSVs);
# about 7 minutes per rule on 2 cores. Extra arguments go to `warpgrasp eval` (e.g. `--pregrasp
# open` for the other pre-grasp).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --locked
bin=./target/release/warpgrasp
rm -rf datasets/dev
"$bin" dataset generate --manifest datasets/dev.toml --out datasets/dev -q
for rule in reference contacts; do
    "$bin" eval datasets/eval-dev.toml --out "target/selection-dev/$rule" --selection "$rule" \
        --no-sheets -q "$@"
    grep -E "^- (All|The paper|With warps)" "target/selection-dev/$rule/report.md" | sed "s/^/$rule: /"
done
