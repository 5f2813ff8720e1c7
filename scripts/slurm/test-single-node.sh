#!/usr/bin/env bash
# Starts a real single-node Slurm on localhost (munge, slurmctld, slurmd; see
# ../shared/notes/slurm-single-node.md), submits a 4-task array of scripts/slurm/generate.sbatch
# over MANIFEST, waits, and checks with pandas that the union of the parts equals a
# single-process run. Every daemon it started is stopped by pid on exit, also on failure.
# Usage (repository root, as root, after `cargo build --release`; WARPGRASP overrides the binary):
#   bash scripts/slurm/test-single-node.sh MANIFEST PYTHON
set -euo pipefail
manifest="$1"
python="$2"
root="$(pwd)"
binary="${WARPGRASP:-$root/target/release/warpgrasp}"
work="$(mktemp -d /tmp/warpgrasp-slurm.XXXXXX)"
pids=()
cleanup() {
    for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
    sleep 0.5
    for pid in "${pids[@]}"; do kill -9 "$pid" 2>/dev/null || true; done
    rm -rf "$work"
}
trap cleanup EXIT

if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
    echo "installing slurm and munge (Debian packages)" >&2
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        slurmctld slurmd slurm-client munge >/dev/null
fi

host="$(hostname -s)"
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log"
chmod 755 "$work/munge"
mungekey -c -k "$work/munge.key" >/dev/null 2>&1 || /usr/sbin/mungekey -c -k "$work/munge.key"
chmod 400 "$work/munge.key"
munged -S "$work/munge/socket" --key-file="$work/munge.key" --log-file="$work/log/munged.log" \
    --pid-file="$work/munged.pid" --seed-file="$work/munge.seed" --force
for _ in $(seq 50); do [ -s "$work/munged.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/munged.pid")")

cat > "$work/slurm.conf" <<CONF
ClusterName=warpgrasp
SlurmctldHost=${host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
ReturnToService=2
MinJobAge=300
NodeName=${host} NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=ci Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF"
for _ in $(seq 100); do [ -s "$work/slurmctld.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/slurmctld.pid")")
slurmd -f "$SLURM_CONF" -N "$host"
for _ in $(seq 100); do [ -s "$work/slurmd.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/slurmd.pid")")
for _ in $(seq 300); do [ "$(sinfo -h -N -o %t 2>/dev/null)" = "idle" ] && break; sleep 0.2; done
[ "$(sinfo -h -N -o %t)" = "idle" ] || { echo "slurm did not come up" >&2; cat "$work/log/"*.log >&2; exit 1; }

# The array: 4 shards, one CPU each.
job=$(cd "$root" && WARPGRASP="$binary" sbatch --parsable --array=0-3 -c1 \
    --chdir="$root" --output="$work/log/task-%a.log" \
    scripts/slurm/generate.sbatch "$manifest" "$work/sharded" -q)
while [ -n "$(squeue -h -j "$job" 2>/dev/null)" ]; do sleep 0.2; done
if scontrol show job "$job" | grep -o 'ExitCode=[0-9]*:[0-9]*' | grep -qv 'ExitCode=0:0'; then
    echo "an array task failed:" >&2
    cat "$work/log/task-"*.log >&2
    exit 1
fi
ls "$work/sharded"/part-*-of-4.parquet | wc -l | grep -qx 4 || { echo "not 4 parts" >&2; exit 1; }

# The same manifest in one process, and the comparison.
"$binary" -q generate "$manifest" --out "$work/single" >/dev/null
same_rows() {
"$python" - "$1" "$work/single" "$2" <<'PY'
import sys
import pandas as pd
keys = ["category", "source_object", "source_grasp", "target_object", "method", "variant", "stage", "sample"]
def load(path):
    df = pd.read_parquet(path).drop(columns=["time_us"])
    for column in df.columns:
        if isinstance(df[column].dtype, pd.CategoricalDtype):
            df[column] = df[column].astype(str)
    return df.sort_values(keys).reset_index(drop=True)
sharded, single = load(sys.argv[1]), load(sys.argv[2])
assert len(sharded) == len(single) > 0, (len(sharded), len(single))
for column in single.columns:
    a, b = sharded[column], single[column]
    if a.dtype == object:
        same = all(str(x) == str(y) for x, y in zip(a, b))
    else:
        same = a.equals(b)
    assert same, f"column {column} differs"
print(f"slurm: {sys.argv[3]} gave the same {len(single)} rows as one process")
PY
}
same_rows "$work/sharded" "4 array tasks"

# The nightly recipe's Slurm path: the array submitted by scripts/nightly.sh, waited for, then
# its evaluation, diff and summary.
(cd "$root" && WARPGRASP="$binary" WARPGRASP_PYTHON="$python" NIGHTLY_SLURM=1 NIGHTLY_SHARDS=4 \
    NIGHTLY_THREADS=1 NIGHTLY_NAME=n1 bash scripts/nightly.sh "$manifest" "$work/nights" >/dev/null)
ls "$work/nights/n1/db"/part-*-of-4.parquet | wc -l | grep -qx 4 || { echo "nightly: not 4 parts" >&2; exit 1; }
ls "$work/nights/n1"/slurm-*.log | wc -l | grep -qx 4 || { echo "nightly: not 4 task logs" >&2; exit 1; }
grep -q "Previous night: none" "$work/nights/n1/summary.md" || { echo "nightly: no summary" >&2; exit 1; }
# The tasks' summaries, one per shard, in the night's throughput line.
"$python" - "$work/nights" <<'PY' || { echo "nightly: throughput of the array wrong" >&2; exit 1; }
import json, sys
night = json.loads(open(f"{sys.argv[1]}/throughput.jsonl").read().splitlines()[-1])
assert night["shards"] == 4 and night["threads"] == 1, night
PY
same_rows "$work/nights/n1/db" "the nightly recipe's 4-task array"
