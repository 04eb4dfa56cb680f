#!/usr/bin/env bash
# One task of a campaign's Slurm job array: task K of N runs shard K/N of the campaign
# (the runs i with i % N == K - 1) into OUT/shard-K-of-N; `homing merge` combines them
# (submit.sh submits the array and the merge after it). Each task runs its shard's runs
# SLURM_CPUS_PER_TASK at a time, one thread each.
#   sbatch --array=1-N [--cpus-per-task=C] campaign.sbatch CAMPAIGN.yaml OUT [HOMING [N]]
# With N given, task K is shard K/N whatever the array (so one task can be resubmitted
# alone: --array=K); without it, N is the array's size.
#SBATCH --job-name=homing-campaign
#SBATCH --cpus-per-task=1
#SBATCH --output=homing-campaign-%A_%a.log
set -euo pipefail
campaign="$1"
out="$2"
homing="${3:-homing}"
if [ -n "${4:-}" ]; then
  n="$4"
  k="$SLURM_ARRAY_TASK_ID"
else
  n="$SLURM_ARRAY_TASK_COUNT"
  k=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1))
fi
exec "$homing" campaign "$campaign" --out "$out/shard-$k-of-$n" --shard "$k/$n" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --threads-per-run 1 --quiet
