#!/bin/bash
# A cofre sweep over a Slurm cluster: one array task per slice, then one
# merge job. From the repository's root (the default sweep's config path is
# relative to where you submit; the results land there too):
#     jobid=$(sbatch --parsable docs/slurm-sweep.sh)
#     sbatch --dependency=afterok:${jobid%%;*} --wrap \
#         'cofre experiment --merge sweep-parts/part-* --out sweep-results'
# Each task runs slice I of N (instance i of the sweep is in slice i mod N + 1,
# so every slice gets a share of every cell); `--merge` checks that every
# instance is there exactly once and that all parts ran the same sweep
# (their sweep.toml), and writes the results.csv, summary.md and plots a
# single machine would have written (solve times aside).
#
# What to change for your cluster: the #SBATCH lines below (or the same
# options on sbatch's command line, which win): --partition, --array
# (1-N for N slices: tasks are numbered from 1), --cpus-per-task, --mem,
# --time. Environment variables (pass them with sbatch
# --export=ALL,NAME=value,…; give paths absolute to submit from elsewhere):
#     COFRE             the cofre binary (default: `cofre` on the PATH)
#     COFRE_SWEEP_ARGS  the sweep (default: --config docs/dense-sweep.toml)
#     COFRE_SHARDS      the number of slices (default: the array's size)
# A task that failed or was cancelled leaves its slice missing: --merge
# refuses and names it. Resubmit only those slices with the same sweep and
# the same number of slices (an array of two tasks would otherwise cut the
# sweep in two), e.g. slices 3 and 7 of 16:
#     sbatch --array=3,7 --export=ALL,COFRE_SHARDS=16,COFRE=…,COFRE_SWEEP_ARGS=… docs/slurm-sweep.sh
# (repeating the COFRE and COFRE_SWEEP_ARGS first given, if any), then
# merge again.
# scripts/slurm-selftest runs this script on a one-node Slurm made on the
# spot and checks the merge against a single-machine run.
#SBATCH --job-name=cofre-sweep
#SBATCH --array=1-16
#SBATCH --cpus-per-task=4
#SBATCH --mem=4G
#SBATCH --time=01:00:00
#SBATCH --output=cofre-sweep-%A-%a.log

set -euo pipefail
COFRE="${COFRE:-cofre}"
# The number of slices: the array's size, unless COFRE_SHARDS fixes it
# (needed when resubmitting a few slices of a larger array).
SHARDS="${COFRE_SHARDS:-${SLURM_ARRAY_TASK_COUNT}}"
mkdir -p sweep-parts
# shellcheck disable=SC2086 # the sweep's arguments are words
"$COFRE" experiment ${COFRE_SWEEP_ARGS:---config docs/dense-sweep.toml} \
    --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --out "sweep-parts/part-${SLURM_ARRAY_TASK_ID}"
