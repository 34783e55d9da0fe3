#!/usr/bin/env bash
# End-to-end test of tools/slurm_sweep.sh on a real, one-node Slurm on this machine (Debian or
# Ubuntu, as root; not run in CI):
#
#   1. installs Debian's slurm-wlm and munge if missing, writes /etc/slurm/slurm.conf for this
#      host (its CPUs and memory from `slurmd -C`), starts munged, slurmctld and slurmd;
#      running it again reuses what is there (it rewrites the config and restarts the daemons
#      only when the config changes, and never touches a slurm.conf it did not write);
#   2. runs the sweep unsharded (the reference);
#   3. submits the same sweep as a job array with tools/slurm_sweep.sh, cancels one array task
#      part-way (scancel), resubmits that task with `sbatch --array=<id> DIR/job.sh` and checks
#      that it resumed from the cases already recorded;
#   4. merges the shards with `sandhopper sweep-merge` and checks that the merged results.csv
#      and results.json are byte-identical to the unsharded sweep's.
#
# It prints the times and exits non-zero on any failure.
#
#   sudo tools/slurm_e2e.sh           # from the workspace root
#   sudo tools/slurm_e2e.sh --stop    # stop the slurmd and slurmctld it started
#
# Environment: SANDHOPPER (binary; default target/release/sandhopper, built without default
# features if missing), E2E_DIR (work directory, default sweeps/e2e), E2E_TASKS (array tasks,
# default 4), E2E_CPUS (CPUs per task, default 1). The sweep: the paper hop in the 3-D sandbox,
# 33 slopes x 5 zeta x 7 spring stiffnesses = 1 155 cases, each stopped at the apex.
set -euo pipefail

fail() {
    echo "slurm_e2e.sh: FAIL: $*" >&2
    exit 1
}
say() { echo "== $*"; }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
conf=/etc/slurm/slurm.conf
marker="# written by tools/slurm_e2e.sh (sandhopper): a one-node Slurm on this machine"
ctld_pid=/run/slurmctld.pid
slurmd_pid=/run/slurmd.pid

alive() { [[ -f $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null; }
stop_daemon() {
    if alive "$1"; then
        local pid
        pid=$(cat "$1")
        kill "$pid"
        for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
        fail "process $pid (from $1) did not stop"
    fi
}

[[ $(id -u) == 0 ]] || fail "run as root (it installs packages and starts the Slurm daemons)"
if [[ ${1:-} == --stop ]]; then
    grep -qxF "$marker" "$conf" 2>/dev/null || fail "$conf was not written by this script"
    stop_daemon "$slurmd_pid"
    stop_daemon "$ctld_pid"
    echo "stopped slurmd and slurmctld (munged left running)"
    exit 0
fi
[[ $# == 0 ]] || fail "unknown argument $1 (only --stop)"
tasks=${E2E_TASKS:-4}
cpus=${E2E_CPUS:-1}
[[ $tasks =~ ^[0-9]+$ ]] || fail "E2E_TASKS must be a whole number >= 2, got '$tasks'"
((tasks >= 2)) || fail "E2E_TASKS must be >= 2 (task 1 is the one cancelled), got $tasks"
[[ $cpus =~ ^[1-9][0-9]*$ ]] || fail "E2E_CPUS must be a whole number >= 1, got '$cpus'"

# --- 1. a one-node Slurm --------------------------------------------------------------------
t_setup=$(now)
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
    say "installing slurm-wlm and munge"
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge
fi

host=$(hostname -s)
node=$(slurmd -C | head -n 1)
[[ $node == "NodeName=$host "* ]] || fail "slurmd -C gave '$node', expected NodeName=$host ..."
new_conf=$(
    cat <<EOF
$marker
ClusterName=sandhopper-e2e
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=$ctld_pid
SlurmdPidFile=$slurmd_pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
# keep finished jobs visible to scontrol for an hour (the test reads their states)
MinJobAge=3600
$node State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
)
restart=0
if [[ -f $conf ]] && ! grep -qxF "$marker" "$conf"; then
    fail "$conf exists and was not written by this script; not touching it"
fi
if [[ ! -f $conf ]] || [[ $(cat "$conf") != "$new_conf" ]]; then
    say "writing $conf for $host"
    mkdir -p /etc/slurm
    printf '%s\n' "$new_conf" >"$conf"
    restart=1
fi
mkdir -p /var/spool/slurmctld /var/spool/slurmd /var/log/slurm

if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    say "starting munged"
    [[ -s /etc/munge/munge.key ]] || mungekey --create
    chown munge:munge /etc/munge/munge.key
    mkdir -p /run/munge
    chown munge:munge /run/munge
    runuser -u munge -- /usr/sbin/munged
    for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
    munge -n | unmunge >/dev/null || fail "munged does not answer"
fi
if ((restart)); then
    stop_daemon "$slurmd_pid"
    stop_daemon "$ctld_pid"
fi
if ! alive "$ctld_pid"; then
    say "starting slurmctld"
    slurmctld
fi
for _ in $(seq 100); do scontrol ping 2>/dev/null | grep -q 'is UP' && break; sleep 0.2; done
scontrol ping | grep -q 'is UP' || fail "slurmctld is not up (see /var/log/slurm/slurmctld.log)"
if ! alive "$slurmd_pid"; then
    say "starting slurmd"
    slurmd
fi
state=
for _ in $(seq 150); do
    state=$(sinfo -h -n "$host" -o %T | head -n 1)
    case $state in
        idle* | mixed* | allocated*) break ;;
        down* | drain* | fail*) scontrol update nodename="$host" state=resume 2>/dev/null || true ;;
    esac
    sleep 0.2
done
[[ $state == idle* || $state == mixed* || $state == allocated* ]] ||
    fail "node $host is '$state' (see /var/log/slurm/slurmd.log)"
say "Slurm up: $(sinfo -h -o '%P %D node(s) %c CPUs %m MB %T') ($(since "$t_setup") s)"

# --- the binary and the sweep ---------------------------------------------------------------
bin=${SANDHOPPER:-${CARGO_TARGET_DIR:-$root/target}/release/sandhopper}
if [[ ! -x $bin ]]; then
    [[ -z ${SANDHOPPER:-} ]] || fail "SANDHOPPER=$bin is not an executable"
    say "building $bin"
    cargo build --release -p sandhopper --no-default-features
fi
export SANDHOPPER=$bin
# shellcheck disable=SC2054 # the commas are --vary's
sweep=(scenes/paper_vertical.toml
    --vary stepper.slope_deg=10:90:2.5
    --vary medium.zeta=1,1.5,2,3,4
    --vary hopper.spring_stiffness_n_per_m=800:1400:100
    --set stop.at=apex)
work=$(realpath -m "${E2E_DIR:-sweeps/e2e}")
rm -rf "$work/unsharded" "$work/slurm" "$work/merged"
mkdir -p "$work"

# --- 2. the reference: unsharded -------------------------------------------------------------
say "unsharded sweep, --jobs $(nproc)"
t=$(now)
"$bin" sweep "${sweep[@]}" --jobs "$(nproc)" --out "$work/unsharded" >"$work/unsharded.log" 2>&1 ||
    fail "unsharded sweep failed (exit $?, see $work/unsharded.log)"
t_unsharded=$(since "$t")
total=$(($(wc -l <"$work/unsharded/results.csv") - 1))
((total >= 1000)) || fail "the sweep has $total cases, fewer than 1000"
say "unsharded: $total cases in $t_unsharded s"

# --- 3. the job array, one task cancelled part-way and resubmitted -----------------------------
wait_job() {
    while squeue -h -j "$1" 2>/dev/null | grep -q .; do sleep 0.5; done
}
task_state() { # job id, array task id -> "STATE EXITCODE"
    scontrol -o show job "$1" | tr ' ' '\n' |
        awk -v t="$2" -F= '$1 == "ArrayTaskId" { on = ($2 == t) }
            on && $1 == "JobState" { s = $2 } on && $1 == "ExitCode" { print s, $2; exit }'
}
t_array=$(now)
tools/slurm_sweep.sh --tasks "$tasks" --cpus "$cpus" --dir "$work/slurm" "${sweep[@]}"
job=$(cat "$work/slurm/last_job_id")
victim=1
jsonl=$work/slurm/shards/$victim/cases.jsonl
shard_cases=$(((total - victim + tasks - 1) / tasks))
say "job $job: waiting for task $victim to record 20 of its $shard_cases cases, then cancelling it"
for _ in $(seq 6000); do
    [[ -f $jsonl ]] && (($(wc -l <"$jsonl") >= 20)) && break
    sleep 0.1
done
if [[ ! -f $jsonl ]] || (($(wc -l <"$jsonl") < 20)); then
    fail "task $victim recorded no 20 cases in 10 min"
fi
scancel "${job}_${victim}"
while squeue -h -j "${job}_${victim}" 2>/dev/null | grep -q .; do sleep 0.2; done
done_before=$(wc -l <"$jsonl")
((done_before < shard_cases)) || fail "task $victim finished ($done_before cases) before it was cancelled"
read -r st _ <<<"$(task_state "$job" "$victim")"
[[ $st == CANCELLED ]] || fail "task ${job}_${victim} is $st after scancel, expected CANCELLED"
say "task ${job}_${victim} cancelled after $done_before of $shard_cases cases; resubmitting it"
re=$(sbatch --parsable --array="$victim" "$work/slurm/job.sh")
re=${re%%;*}
wait_job "$job"
wait_job "$re"
t_array=$(since "$t_array")
for ((i = 0; i < tasks; i++)); do
    [[ $i == "$victim" ]] && continue
    read -r st code <<<"$(task_state "$job" "$i")"
    [[ $st == COMPLETED && $code == 0:0 ]] || fail "task ${job}_$i ended $st (exit $code), see $work/slurm/logs/${job}_$i.*"
done
read -r st code <<<"$(task_state "$re" "$victim")"
[[ $st == COMPLETED && $code == 0:0 ]] || fail "resubmitted task ${re}_$victim ended $st (exit $code), see $work/slurm/logs/${re}_$victim.*"
relog=$work/slurm/logs/${re}_$victim.err
grep -q "($((shard_cases - done_before)) run now, $done_before resumed)" "$relog" ||
    fail "the resubmitted task did not resume from its $done_before cases: $(tail -n 1 "$relog")"
say "array: $tasks tasks x $cpus CPU, task $victim cancelled and resumed ($done_before cases kept): $t_array s from submission to the last task"

# --- 4. merge and compare ----------------------------------------------------------------------
t=$(now)
"$bin" sweep-merge "$work"/slurm/shards/* --out "$work/merged" >"$work/merge.log" 2>&1 ||
    fail "sweep-merge failed (exit $?, see $work/merge.log)"
t_merge=$(since "$t")
for f in results.csv results.json; do
    cmp "$work/unsharded/$f" "$work/merged/$f" || fail "merged $f differs from the unsharded sweep's"
done
say "merge: $t_merge s; merged results.csv and results.json byte-identical to the unsharded sweep's"
echo "PASS: $total cases; unsharded $t_unsharded s (--jobs $(nproc)); array $t_array s ($tasks tasks x $cpus CPU, one cancelled and resubmitted); merge $t_merge s"
