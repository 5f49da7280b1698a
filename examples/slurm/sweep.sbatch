#!/usr/bin/env bash
# A heliswim sweep as a Slurm job array: each array task computes one shard
# of the grid, and a dependent job merges the shards into the table one
# machine would have written (byte for byte).
#
# Submit (from the directory holding heliswim on the PATH and my.toml):
#   N=8 sbatch --array=0-7 examples/slurm/sweep.sbatch
#   # prints "Submitted batch job <ID>"; then the merge, after all tasks succeed:
#   sbatch --dependency=afterok:<ID> --wrap "heliswim sweep merge parts/part-*.csv --out table.csv"
# or let the last line of this script submit the merge itself (SUBMIT_MERGE=1).
# A task that is killed (time limit, preemption) resumes from its journal when
# resubmitted: `sbatch --array=K examples/slurm/sweep.sbatch`.
#
#SBATCH --job-name=heliswim-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --output=parts/slurm-%A_%a.out

set -euo pipefail

N="${N:-8}"                                  # shards: must match --array=0-(N-1)
K="${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=0-$((N - 1)))}"
CONFIG="${CONFIG:-my.toml}"                  # the base case (heliswim presets show base-case > my.toml)
MODEL="${MODEL:-bem}"                        # rft, bem or hi
mkdir -p parts

# The same --vary axes in every task and in every resubmission: the grid's
# fingerprint is recorded in each part and checked by the merge.
heliswim sweep --config "$CONFIG" --model "$MODEL" \
    --vary tail.amplitude=0.05:0.2:16 \
    --vary tail.wavelength=0.5:1.0:6 \
    --shard "$K/$N" --out "parts/part-$K.csv"

# The merge, once, as a dependent job of the whole array (first task only).
if [ "${SUBMIT_MERGE:-0}" = 1 ] && [ "$K" = 0 ]; then
    sbatch --dependency="afterok:${SLURM_ARRAY_JOB_ID}" --job-name=heliswim-merge \
        --output=parts/merge-%j.out \
        --wrap "heliswim sweep merge parts/part-*.csv --out table.csv"
fi
