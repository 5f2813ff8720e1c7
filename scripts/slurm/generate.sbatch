#!/usr/bin/env bash
# One shard of a grasp database per array task. Submit from the repository root, after
# `cargo build --release`, with as many tasks as shards:
#
#   sbatch --array=0-15 scripts/slurm/generate.sbatch MANIFEST OUT_DIR [more generate flags]
#
# Each task writes OUT_DIR/part-I-of-N.parquet; OUT_DIR is then one Parquet dataset. A task that
# was killed is rerun with the same command: --resume skips the units it had finished.
#SBATCH --job-name=warpgrasp
#SBATCH --cpus-per-task=1
#SBATCH --output=warpgrasp-%A_%a.log
set -euo pipefail
manifest="$1"
out="$2"
shift 2
exec "${WARPGRASP:-./target/release/warpgrasp}" generate "$manifest" --out "$out" \
    --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --resume "$@"
