#!/usr/bin/env bash
# One night of a nightly grasp database (issue 39): generate the manifest's database, evaluate it
# against the ground truth, diff it against the previous night's and write a one-page summary.
#
#   bash scripts/nightly.sh MANIFEST OUT [PREVIOUS]
#
# Writes OUT/NIGHT/ (NIGHT is $NIGHTLY_NAME, default the UTC date and time, 20261223T0300Z):
#   db/             the database (NIGHTLY_SHARDS=N: N shards, one after another here; with
#                   NIGHTLY_SLURM=1 an sbatch array of scripts/slurm/generate.sbatch, waited for,
#                   its tasks' logs in slurm-JOB_TASK.log)
#   generate.json   generate's JSON summary, one line per shard
#   eval/           `warpgrasp eval --db` (report.md, the CSV tables); without ground truth the
#                   report says so
#   diff.json, diff.txt   `warpgrasp diff PREVIOUS/db db` (the first night: db against itself)
#   summary.md      the page: the night, the previous night, throughput, the diff per category
#                   and method, the flips, what only one night holds, the thresholds
# and, over every night kept in OUT, OUT/throughput.jsonl (one line per night: candidates,
# wall time, threads, candidates/s) and OUT/rates.png (success and hold rates per category).
# PREVIOUS is a night folder (or a night's name in OUT); default the latest other night in OUT
# (by name).
# NIGHTLY_FAIL_ON="functional-drop=2 slowdown=1.5" gives diff its --fail-on thresholds; the
# script then exits 5 when one is exceeded, after writing the summary. Other environment:
# WARPGRASP (the binary, default target/release/warpgrasp), WARPGRASP_PYTHON (a Python with
# pandas and matplotlib, default target/pyenv/bin/python), NIGHTLY_THREADS (generate --threads;
# with Slurm, each task's CPUs).
set -euo pipefail
# The whole script is one compound command, so bash reads all of it before running any: a night
# runs the script as it was when the night began, even if the file is edited meanwhile.
{
if [ $# -lt 2 ] || [ $# -gt 3 ]; then
    sed -n '2,/^[^#]/{/^#/p}' "$0" >&2
    exit 2
fi
repo="$(cd "$(dirname "$0")/.." && pwd)"
manifest="$1"
out="$2"
previous="${3:-}"
warpgrasp="${WARPGRASP:-$repo/target/release/warpgrasp}"
python="${WARPGRASP_PYTHON:-$repo/target/pyenv/bin/python}"
night="${NIGHTLY_NAME:-$(date -u +%Y%m%dT%H%MZ)}"
shards="${NIGHTLY_SHARDS:-1}"
threads=()
[ -n "${NIGHTLY_THREADS:-}" ] && threads=(--threads "$NIGHTLY_THREADS")
here="$out/$night"
# A PREVIOUS that is not a night folder would fail only at the diff, after the whole night: a
# night's name in OUT is taken as that folder, anything else is refused before the work starts.
if [ -n "$previous" ] && [ ! -d "$previous/db" ]; then
    if [ -d "$out/$previous/db" ]; then
        previous="$out/$previous"
    else
        echo "nightly: PREVIOUS $previous is not a night folder (no $previous/db, nor" \
            "$out/$previous/db); give the folder of an earlier night" >&2
        exit 2
    fi
fi
mkdir -p "$here"
if [ -z "$previous" ]; then
    for candidate in "$out"/*/; do
        candidate="${candidate%/}"
        [ "$candidate" != "$here" ] && [ -d "$candidate/db" ] && previous="$candidate"
    done
fi

# Generate: every shard here, or the shards as a Slurm array.
: > "$here/generate.json"
status=0
if [ "${NIGHTLY_SLURM:-0}" != 0 ]; then
    WARPGRASP="$warpgrasp" sbatch --wait --export=ALL --array="0-$((shards - 1))" \
        ${NIGHTLY_THREADS:+--cpus-per-task="$NIGHTLY_THREADS"} --output="$here/slurm-%A_%a.log" \
        "$repo/scripts/slurm/generate.sbatch" "$manifest" "$here/db" -q --json || status=$?
    # Each task's log holds its JSON summary (and errors, if any).
    cat "$here"/slurm-*.log | grep '^{' >> "$here/generate.json" || true
else
    for ((shard = 0; shard < shards; shard++)); do
        "$warpgrasp" -q --json generate "$manifest" --out "$here/db" --shard "$shard/$shards" \
            --resume "${threads[@]}" >> "$here/generate.json" || status=$?
    done
fi
# 3: some units failed (their rows say why): the night goes on; anything else stops it.
if [ "$status" != 0 ] && [ "$status" != 3 ]; then
    echo "nightly: generate failed with status $status" >&2
    exit "$status"
fi

"$warpgrasp" -q --json eval "$manifest" --db "$here/db" --out "$here/eval" --no-sheets \
    > "$here/eval.json"

fail_on=()
for threshold in ${NIGHTLY_FAIL_ON:-}; do
    fail_on+=(--fail-on "$threshold")
done
against="${previous:-$here}"
verdict=0
"$warpgrasp" --json diff "$against/db" "$here/db" "${fail_on[@]}" > "$here/diff.json" || verdict=$?
"$warpgrasp" diff "$against/db" "$here/db" > "$here/diff.txt"
if [ "$verdict" != 0 ] && [ "$verdict" != 5 ]; then
    echo "nightly: diff failed with status $verdict" >&2
    exit "$verdict"
fi

"$python" "$repo/scripts/nightly-summary.py" "$out" "$night" "${previous:+$(basename "$previous")}"
echo "nightly: wrote $here/summary.md"
exit "$verdict"
}
