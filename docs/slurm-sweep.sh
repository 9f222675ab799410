#!/bin/bash
# A cofre sweep over a Slurm cluster: one array task per slice, then one
# merge job. Submit with
#     jobid=$(sbatch --parsable docs/slurm-sweep.sh)
#     sbatch --dependency=afterok:$jobid --wrap \
#         'cofre experiment --merge sweep-parts/part-* --out sweep-results'
# Each task runs slice I of N (instance i of the sweep is in slice i mod N + 1,
# so every slice gets a share of every cell); `--merge` checks that every
# instance is there exactly once and that all parts ran the same sweep
# (their sweep.toml), and writes the results.csv, summary.md and plots a
# single machine would have written (solve times aside).
#SBATCH --job-name=cofre-sweep
#SBATCH --array=1-16
#SBATCH --cpus-per-task=4
#SBATCH --mem=4G
#SBATCH --time=01:00:00
#SBATCH --output=sweep-parts/log-%a.txt

set -euo pipefail
mkdir -p sweep-parts
cofre experiment --config docs/dense-sweep.toml \
    --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
    --threads "${SLURM_CPUS_PER_TASK}" \
    --out "sweep-parts/part-${SLURM_ARRAY_TASK_ID}"
