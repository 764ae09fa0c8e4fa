#!/usr/bin/env bash
# docs/suite.md's Slurm recipe on a one-node Slurm cluster of the test's own (label scheduler,
# only with -DSHADELAB_SCHEDULER_TESTS=ON: root, and apt for Debian's slurmctld, slurmd and
# munge when missing): munged with a key of its own, slurmctld and slurmd on this host with a
# slurm.conf in the test's folder, stopped whatever happens. The recipe's shard.sh, merge.sh and
# submission lines, between the doc's fences, run as the doc shows them from a checkout holding
# the shipped suite (CPUS=1: two shards at a time on two CPUs). The merged results.csv holds the
# unsharded run's status for every case, and the submission's exit status is the merge's.
# Negative controls: a case crashed in one shard (its exit 1) still reaches the merge, which
# exits 1 with that case's crash; without a shard's folder merge.sh exits 2; a shard asking for
# more CPUs than the node has pends, as the doc says.
# Usage: slurm_test.sh SHADELAB_BINARY SOURCE_DIR
set -euo pipefail
shadelab=$(realpath "$1")
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d)
ulimit -c 0 # the crashed case's worker leaves no core file behind

# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

[ "$(id -u)" -eq 0 ] || { echo "slurm_test.sh: runs as root (SlurmUser=root)"; exit 2; }
if ! command -v slurmctld slurmd sbatch munged >/dev/null; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends slurmctld slurmd \
        slurm-client munge >"$work/apt.log" 2>&1 || { cat "$work/apt.log"; exit 2; }
fi

# --- the cluster: munged, slurmctld, slurmd, all in $work ------------------------------------
cluster=$work/cluster
export SLURM_CONF=$cluster/slurm.conf # sbatch, squeue, scontrol and the jobs read it
stop() {
    if [ -f "$cluster/slurmctld.pid" ]; then
        scancel --user root 2>/dev/null || true
        for _ in $(seq 20); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.5; done
    fi
    local pids=() pid
    for pid in slurmd.pid slurmctld.pid munge/munged.pid; do
        [ -f "$cluster/$pid" ] && pids+=("$(cat "$cluster/$pid")")
    done
    [ ${#pids[@]} -eq 0 ] || kill "${pids[@]}" 2>/dev/null || true
    # They take a moment to end: gone before their folder is.
    for _ in $(seq 50); do kill -0 "${pids[@]}" 2>/dev/null || break; sleep 0.2; done
    rm -rf "$work"
}
trap stop EXIT
mkdir -p "$cluster/munge" "$cluster/state" "$cluster/spool" "$cluster/log"
# munged's socket wants every folder above it searchable by all; the key, no one else's reading.
chmod 755 "$work" "$cluster" "$cluster/munge"
dd if=/dev/urandom of="$cluster/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$cluster/munge/munge.key"
munged --key-file="$cluster/munge/munge.key" --socket="$cluster/munge/munge.socket" \
    --pid-file="$cluster/munge/munged.pid" --log-file="$cluster/munge/munged.log" \
    --seed-file="$cluster/munge/munged.seed" || { echo "munged did not start"; exit 2; }
node=$(hostname -s)
cpus=$(nproc)
# Ports of its own, beside a cluster the machine may run; no accounting (nothing to store it).
cat >"$SLURM_CONF" <<EOF
ClusterName=shadelab-test
SlurmctldHost=$node
SlurmUser=root
SlurmctldPort=26817
SlurmdPort=26818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$cluster/munge/munge.socket
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/log/slurmctld.log
SlurmdLogFile=$cluster/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=$node CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF" && slurmd -f "$SLURM_CONF" \
    || { echo "slurmctld or slurmd did not start"; tail "$cluster"/log/*.log; exit 2; }
for _ in $(seq 60); do [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break; sleep 0.5; done
[ "$(sinfo -h -o %T 2>/dev/null)" = idle ] \
    || { echo "the node is not idle after 30 s: $(sinfo 2>&1)"; tail "$cluster"/log/*.log; exit 2; }

# --- the checkout the recipe is submitted from -----------------------------------------------
repo=$work/checkout
checkout "$repo"
mkdir -p "$repo/build"
ln -s "$shadelab" "$repo/build/shadelab" # the recipe's build/shadelab
recipe '#### Slurm' 1 >"$repo/shard.sh" || exit 2
recipe '#### Slurm' 2 >"$repo/merge.sh" || exit 2
recipe '#### Slurm' 3 >"$repo/submit.sh" || exit 2
cd "$repo"

rc=0
timeout -k 5 120 build/shadelab suite run tests/suite/shipped.toml --out base \
    >"$work/base.out" 2>&1 || rc=$?
[ "$rc" -eq 0 ] && pass || fail "the unsharded run: exit $rc: $(tail -3 "$work/base.out")"

# submit NAME: the recipe's submission lines (with CPUS=1), the shards' job id in $jobid, the
# exit status in $rc (the merge's); their output in $work/NAME.out. A job that pends for a
# reason that never passes (the node cannot hold it) ends the wait at once.
submit() {
    local waiting reason
    CPUS=1 timeout -k 5 300 bash -c "$(cat submit.sh)"'
        status=$?; echo "shards $JOBID"; exit $status' >"$work/$1.out" 2>&1 &
    waiting=$!
    while kill -0 "$waiting" 2>/dev/null; do
        reason=$(squeue -h -t PD -o '%i %r' 2>/dev/null \
            | grep -E ' (PartitionConfig|BadConstraints|ReqNodeNotAvail)' || true)
        if [ -n "$reason" ]; then
            fail "$1: pending for ever: $reason"
            scancel --user root
        fi
        sleep 1
    done
    rc=0
    wait "$waiting" || rc=$?
    jobid=$(sed -n 's/^shards \([0-9]*\)$/\1/p' "$work/$1.out")
    [ -n "$jobid" ] && pass || fail "$1: the submission printed no job id: $(cat "$work/$1.out")"
}
# exit_code JOB: scontrol's ExitCode of JOB (an array task as JOB_K), its status:signal.
exit_code() {
    scontrol show job "$1" 2>/dev/null | grep -o 'ExitCode=[0-9:]*' | head -1 | cut -d= -f2
}

# --- the recipe: four shards, then the merge ---------------------------------------------------
submit clean
expect clean 0 "$rc" "the submission's exit status, the merge's"
for k in 1 2 3 4; do
    # -j "$SLURM_CPUS_PER_TASK": one worker, as CPUS=1 asked
    log=shard-${jobid}_$k.log
    grep -qs "^suite shipped shard $k/4: [0-9]* of 132 cases: .* (1 worker); nothing unexpected\$" \
        "$log" && pass || fail "clean: $log: $(tail -3 "$log" 2>&1)"
    expect clean 0:0 "$(exit_code "${jobid}_$k")" "task $k's ExitCode"
done
grep -qs '^suite shipped: 4 shards merged: 132 cases: .*; nothing unexpected$' merge-*.log && pass \
    || fail "clean: the merge's log: $(cat merge-*.log 2>&1)"
same_statuses clean "results/$jobid/merged/results.csv" base/results.csv
rm -f merge-*.log

# --- a shard that finds a failure: afterany still merges, and the merge gives the verdict -----
crashed=$(sed -n 78p <(csvq base/results.csv status | cut -d, -f1))
export SHADELAB_SUITE_WORKER_FAULT=abort:$crashed # sbatch hands the jobs its environment
submit crash
unset SHADELAB_SUITE_WORKER_FAULT
expect crash 1 "$rc" "the submission's exit status, the merge's"
ended=$(for k in 1 2 3 4; do exit_code "${jobid}_$k"; done | sort | tr '\n' ' ')
expect crash "0:0 0:0 0:0 1:0 " "$ended" "the tasks' ExitCodes"
grep -qs "^suite shipped: 4 shards merged: 132 cases: .* 1 crash; .*1 unexpected" merge-*.log \
    && pass || fail "crash: the merge's log: $(cat merge-*.log 2>&1)"
same_statuses crash "results/$jobid/merged/results.csv" base/results.csv "$crashed"
rm -f merge-*.log

# --- a shard's folder missing: merge.sh refuses ----------------------------------------------
mkdir -p results/missing
for k in 1 2 4; do cp -r "results/$jobid/shard-$k" results/missing/; done
rc=0
timeout -k 5 120 sbatch --wait --export=ALL,SHARDS=missing merge.sh >"$work/missing.out" 2>&1 \
    || rc=$?
[ "$rc" -eq 2 ] && grep -q 'shard 3/4 is missing' merge-*.log 2>/dev/null && pass \
    || fail "missing: merge.sh without shard-3: exit $rc: $(cat merge-*.log 2>&1)"

# --- more CPUs than a node has: accepted, and pending for ever -------------------------------
big=$(sbatch --parsable --cpus-per-task=$((cpus * 4)) shard.sh)
for _ in $(seq 20); do
    reason=$(squeue -h -j "$big" -o %r | sort -u)
    [ "$reason" = PartitionConfig ] && break
    sleep 0.5
done
expect big PartitionConfig "$reason" "--cpus-per-task=$((cpus * 4)): the reason it pends"
scancel "$big"

verdict scheduler_slurm
