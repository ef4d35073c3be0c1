#!/bin/sh
# One shard of a sweep per array task: `--shard auto` reads the task's
# number and the array's size from Slurm, so the script needs no arithmetic.
# Submit from the folder the outputs should go under:
#   sbatch --array=1-8 scripts/slurm/sweep-array.sbatch scenes/sweeps/engine-steering.toml
# Each task writes target/sweeps/<name>/shard-K-of-8; then
#   caster sweep merge --out target/sweeps/<name>/merged target/sweeps/<name>/shard-*-of-8
# CASTER names the binary (default: `caster` on PATH).
#SBATCH --job-name=caster-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -eu
exec "${CASTER:-caster}" sweep "$1" --shard auto --threads "${SLURM_CPUS_PER_TASK:-1}" --no-rrd
