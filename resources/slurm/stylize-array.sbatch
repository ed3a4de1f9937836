#!/bin/bash
# motionstyle stylize --batch as a Slurm array job: task K of an array of M takes the clips whose index
# i in the sorted list has i % M == K (--shard K/M), so the tasks share the work without talking to
# each other, and together write exactly the files one 'motionstyle stylize --batch' would.
#
#   sbatch --array=0-31 stylize-array.sbatch LIST_OR_DIR -o OUTDIR (--label NAME | --prior | --reference REF)
#          [other 'motionstyle stylize' options]
#
# The arguments are those of 'motionstyle stylize --batch' (LIST_OR_DIR first), relative to the folder
# sbatch was started in. Each task runs one process with one LibTorch thread per CPU it was given
# (--cpus-per-task, default 1; a --threads of your own wins). Failed clips are listed in
# OUTDIR/failed-K.csv, one file per task; a task with failures exits with status 3. A task that was
# stopped can be submitted again: clips whose files are all there are skipped. MOTIONSTYLE names the
# program when it is not 'motionstyle' on PATH.
#SBATCH --job-name=motionstyle-stylize
#SBATCH --cpus-per-task=1
#SBATCH --output=motionstyle-stylize-%A_%a.out

set -eu
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
    echo "stylize-array.sbatch: submit it as an array job: sbatch --array=0-31 $0 LIST_OR_DIR -o OUTDIR ..." >&2
    exit 2
fi
if [ $# -lt 1 ]; then
    echo "stylize-array.sbatch: needs LIST_OR_DIR and the options of 'motionstyle stylize --batch'" >&2
    exit 2
fi
# Shards count from the array's first index, so --array=1-32 works as well as 0-31; a stepped or
# sparse array (0-31:2, 1,5,9) would leave clips out, and is refused.
first=${SLURM_ARRAY_TASK_MIN:-0}
count=$((SLURM_ARRAY_TASK_MAX - first + 1))
if [ "$count" != "${SLURM_ARRAY_TASK_COUNT:-$count}" ]; then
    echo "stylize-array.sbatch: the array must be a plain range such as --array=0-31 (got ${SLURM_ARRAY_TASK_COUNT} tasks from $first to $SLURM_ARRAY_TASK_MAX)" >&2
    exit 2
fi
exec "${MOTIONSTYLE:-motionstyle}" stylize --batch "$@" --shard "$((SLURM_ARRAY_TASK_ID - first))/$count" \
    --threads "${SLURM_CPUS_PER_TASK:-1}"
