#!/usr/bin/env bash
# Run one `sandhopper sweep` as a Slurm job array: N tasks, task I runs the shard `--shard I/N`
# (the cases i with i % N == I) into DIR/shards/I; `sandhopper sweep-merge` joins them afterwards
# into the results.csv/results.json the unsharded sweep would have written, byte for byte.
#
#   tools/slurm_sweep.sh [OPTIONS] SCENE [--vary KEY=LIST]... [--set KEY=VALUE]... [--engine E]
#
# The sweep is everything from SCENE on, exactly as `sandhopper sweep` takes it (without --out,
# --shard, --resume, --jobs, --json, --plot: this script sets those). Run it from the directory
# the scene path is relative to (e.g. the workspace root), on a login node. It checks the sweep's
# keys, writes DIR/job.sh (a plain job script with the sweep, N and the paths fixed in it),
# creates DIR/logs and DIR/shards, and submits DIR/job.sh with sbatch.
#
# Options (each also from the environment variable in brackets):
#   --tasks N          array tasks = shards [SWEEP_TASKS, default 16; at most the number of cases]
#   --cpus C           CPUs per task, the cases each task runs at once [SWEEP_CPUS, default 1]
#   --mem-per-cpu M    Slurm --mem-per-cpu [SWEEP_MEM_PER_CPU, default 500M]
#   --time T           Slurm --time per task [SWEEP_TIME, default 02:00:00]
#   --max-running K    at most K tasks at once (--array=0-(N-1)%K) [SWEEP_MAX_RUNNING]
#   --dir DIR          where job.sh, logs/ and shards/ go [SWEEP_DIR, default sweeps/<scene name>]
#   --sbatch OPT       one more sbatch option, e.g. --sbatch --partition=short (repeatable)
#   --no-submit        write DIR/job.sh and stop
#   binary: $SANDHOPPER, default target/release/sandhopper of this workspace (build it with
#   `cargo build --release -p sandhopper --no-default-features`); on a cluster it must be on a
#   file system the compute nodes see, like DIR and the scene.
#
# Watch with `squeue --me`. A task that is killed, cancelled or requeued (preemption, time
# limit) continues where it stopped when it runs again: job.sh always passes --resume, which
# skips the cases already in its shards/I/cases.jsonl (each case is appended and synced as soon
# as it finishes). Resubmit the failed tasks with the same job script:
#
#   sbatch --array=3,7 DIR/job.sh
#
# (or the whole array: `sbatch DIR/job.sh`; or this script again with the same arguments).
# When every task is done, merge (sweep-merge checks that the shards are of one sweep and that no
# case is missing or duplicated):
#
#   target/release/sandhopper sweep-merge DIR/shards/* --out DIR/merged [--plot DIR/sweep.png]
#
# A task's exit code: 0 all its cases fine, 2 bad input (nothing ran), 3 some cases failed
# numerically (recorded with complete=false; the other rows are valid).
set -euo pipefail

die() {
    echo "slurm_sweep.sh: $*" >&2
    exit 2
}

# (sbatch runs a copy of its script named slurm_script)
[[ $(basename "${BASH_SOURCE[0]}") != slurm_script ]] ||
    die "this script submits the job array itself: run \`tools/slurm_sweep.sh SCENE ...\` on the login node, not \`sbatch tools/slurm_sweep.sh\`"
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
tasks=${SWEEP_TASKS:-16}
cpus=${SWEEP_CPUS:-1}
mem=${SWEEP_MEM_PER_CPU:-500M}
time_limit=${SWEEP_TIME:-02:00:00}
max_running=${SWEEP_MAX_RUNNING:-}
dir=${SWEEP_DIR:-}
bin=${SANDHOPPER:-$here/../target/release/sandhopper}
submit=1
extra=()

need_value() { [[ $# -ge 2 && -n $2 ]] || die "$1 needs a value"; }
while [[ $# -gt 0 ]]; do
    case $1 in
        --tasks) need_value "$@"; tasks=$2; shift 2 ;;
        --cpus) need_value "$@"; cpus=$2; shift 2 ;;
        --mem-per-cpu) need_value "$@"; mem=$2; shift 2 ;;
        --time) need_value "$@"; time_limit=$2; shift 2 ;;
        --max-running) need_value "$@"; max_running=$2; shift 2 ;;
        --dir) need_value "$@"; dir=$2; shift 2 ;;
        --sbatch) need_value "$@"; extra+=("$2"); shift 2 ;;
        --no-submit) submit=0; shift ;;
        -h | --help) sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
        -*) die "unknown option $1 (before SCENE: --tasks --cpus --mem-per-cpu --time --max-running --dir --sbatch --no-submit; see --help)" ;;
        *) break ;;
    esac
done
[[ $# -ge 1 ]] || die "give the sweep: SCENE [--vary KEY=LIST]... [--set KEY=VALUE]... (see --help)"
sweep=("$@")
scene=$1

whole='^[1-9][0-9]*$'
[[ $tasks =~ $whole ]] || die "--tasks/SWEEP_TASKS must be a whole number >= 1, got '$tasks'"
[[ $cpus =~ $whole ]] || die "--cpus/SWEEP_CPUS must be a whole number >= 1, got '$cpus'"
[[ -z $max_running || $max_running =~ $whole ]] ||
    die "--max-running/SWEEP_MAX_RUNNING must be a whole number >= 1, got '$max_running'"
for a in "${sweep[@]:1}"; do
    case $a in
        --out | --out=* | --shard | --shard=* | --resume | --jobs | --jobs=* | -j* | --json | --plot | --plot=*)
            die "do not pass $a: each task gets its own --out, --shard, --jobs and --resume (plot with sweep-merge --plot)" ;;
    esac
done
for a in "${sweep[@]}" ${extra[@]+"${extra[@]}"}; do
    [[ $a != *$'\n'* ]] || die "an argument holds a line break: '$a'"
done
for o in ${extra[@]+"${extra[@]}"}; do
    [[ $o != *[[:space:]]* ]] || die "--sbatch '$o' holds a space, which a #SBATCH line cannot carry"
done
[[ -f $scene ]] || die "scene file '$scene' not found (the path is taken relative to $(pwd), where the tasks run too)"
[[ -x $bin ]] || die "no sandhopper binary at '$bin': build it with \`cargo build --release -p sandhopper --no-default-features\` or set SANDHOPPER"
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")

if [[ -z $dir ]]; then
    name=$(basename "$scene")
    dir=sweeps/${name%.*}
fi
dir=$(realpath -m "$dir")
for p in "$dir" "$(pwd)"; do
    [[ $p != *[[:space:]]* ]] || die "'$p' holds a space, which #SBATCH lines cannot carry: use another --dir or directory"
done

# Check the sweep's keys and count its cases without running any: a shard that holds no case.
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
if ! "$bin" sweep "${sweep[@]}" --shard 999999999/1000000000 --out "$probe/sweep" >"$probe/log" 2>&1; then
    cat "$probe/log" >&2
    die "the sweep was rejected (above); nothing submitted"
fi
total=$(sed -n 's/^ *"total_cases": *\([0-9]*\).*/\1/p' "$probe/sweep/sweep.json")
[[ -n $total ]] || die "could not read the number of cases from $probe/sweep/sweep.json"
if ((tasks > total)); then
    echo "slurm_sweep.sh: $total cases: $tasks tasks reduced to $total" >&2
    tasks=$total
fi

# The job script: everything a task needs fixed in it, so that `sbatch --array=<ids> job.sh`
# reruns exactly those shards of exactly this sweep.
q() {
    if [[ $1 =~ ^[A-Za-z0-9_./:=,+@%-]+$ ]]; then
        printf '%s' "$1"
    else
        printf "'%s'" "${1//\'/\'\\\'\'}"
    fi
}
array=0-$((tasks - 1))${max_running:+%$max_running}
job=$dir/job.sh
new=$probe/job.sh
{
    echo '#!/usr/bin/env bash'
    echo "# One shard of a sandhopper sweep per array task; written by tools/slurm_sweep.sh."
    echo "# $total cases in $tasks shards. Resubmit failed tasks: sbatch --array=<ids> $(q "$job")"
    echo "# Merge when all are done: $(q "$bin") sweep-merge $(q "$dir")/shards/* --out $(q "$dir")/merged"
    echo "#SBATCH --job-name=sandhopper-$(basename "$dir")"
    echo "#SBATCH --array=$array"
    echo "#SBATCH --cpus-per-task=$cpus"
    echo "#SBATCH --mem-per-cpu=$mem"
    echo "#SBATCH --time=$time_limit"
    echo "#SBATCH --requeue"
    echo "#SBATCH --chdir=$(pwd)"
    echo "#SBATCH --output=$dir/logs/%A_%a.out"
    echo "#SBATCH --error=$dir/logs/%A_%a.err"
    for o in ${extra[@]+"${extra[@]}"}; do echo "#SBATCH $o"; done
    echo 'set -euo pipefail'
    printf 'exec %s sweep' "$(q "$bin")"
    for a in "${sweep[@]}"; do printf ' %s' "$(q "$a")"; done
    # shellcheck disable=SC2016 # expanded by the task, not here
    printf ' --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$SLURM_ARRAY_TASK_ID/%d"' "$tasks"
    # shellcheck disable=SC2016
    printf ' --out %s/shards/"$SLURM_ARRAY_TASK_ID" --resume\n' "$(q "$dir")"
} >"$new"
if [[ -e $job ]] && ! cmp -s "$job" "$new"; then
    die "$dir already holds another sweep (its job.sh differs: $(diff "$job" "$new" | grep -c '^[<>]') lines); choose another --dir or remove it"
fi
mkdir -p "$dir"
cp "$new" "$job"
chmod +x "$job"
# Slurm opens --output/--error before the script runs: the log directory must exist now.
mkdir -p "$dir/logs" "$dir/shards"

if ((submit == 0)); then
    echo "$job"
    exit 0
fi
command -v sbatch >/dev/null || die "sbatch not found: run this on a Slurm login node (or use --no-submit)"
id=$(sbatch --parsable "$job")
id=${id%%;*}
echo "submitted job $id: $total cases in $tasks tasks ($cpus CPU each); logs in $dir/logs"
echo "  resubmit failed tasks: sbatch --array=<ids> $job"
echo "  merge when done:       $bin sweep-merge $dir/shards/* --out $dir/merged"
echo "$id" >"$dir/last_job_id"
