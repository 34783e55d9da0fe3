#!/usr/bin/env bash
# Example Slurm job array for a large `sandhopper sweep`: 16 tasks, each running one shard
# (every 16th case) on the cores of its node, into shards/<task id>.
#
#   sbatch tools/slurm_sweep.sh            # submit (from the workspace root)
#   squeue -u "$USER"                      # watch
#
# A task that is killed or requeued (preemption, time limit) continues where it stopped: the
# command always passes --resume, which skips the cases already in shards/<id>/cases.jsonl
# (each case is appended and synced there as soon as it finishes) and starts afresh when the
# directory is empty. Resubmit the same array (or `sbatch --array=<ids>` for the failed ones).
#
# When all tasks are done, merge the shards into one results.csv/results.json, byte-identical to
# what the unsharded sweep would have written (sweep-merge checks that the shards are of the same
# sweep and that no case is missing or duplicated):
#
#   sandhopper sweep-merge shards/* --out merged --plot merged/sweep.png
#
# Every task must be given the same scene, --vary and --set (and the same N in --shard I/N):
# keep them in this one file.
#
#SBATCH --job-name=sandhopper-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=8
#SBATCH --mem-per-cpu=500M
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=logs/sweep_%A_%a.out
#SBATCH --error=logs/sweep_%A_%a.err

set -euo pipefail

# The binary: built once beforehand with `cargo build --release -p sandhopper`.
SANDHOPPER=${SANDHOPPER:-target/release/sandhopper}
SCENE=${SCENE:-scenes/paper_vertical.toml}

mkdir -p logs shards

"$SANDHOPPER" sweep "$SCENE" \
    --vary stepper.slope_deg=10:90:2.5 \
    --vary medium.zeta=1,1.5,2,3,4 \
    --vary hopper.spring_stiffness_n_per_m=800:1400:100 \
    --set stop.at=apex \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
    --out "shards/$SLURM_ARRAY_TASK_ID" \
    --resume

# Exit code: 0 all cases fine, 2 bad input (nothing ran), 3 some cases failed numerically
# (recorded with complete=false; the other rows are valid).
