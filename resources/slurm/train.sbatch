#!/bin/bash
# Data-parallel training of a MotionStyle model on a Slurm cluster, one task (rank) per node:
#   sbatch resources/slurm/train.sbatch ae --data /shared/bandai/dataset-1 --out /shared/models/ae.msm
#   sbatch --nodes=4 resources/slurm/train.sbatch stylizer --ae /shared/models/ae.msm --data ... --out ...
# The arguments are those of `motionstyle train`; --batch stays the global batch (a multiple of the
# number of tasks, twice it for the stylizer). The data, the output folder and the feature cache
# (--cache) must be on storage every node sees; rank 0 writes the model, its checkpoints and the log.
# Resume after a time limit or a preemption with the same command and --resume.
#SBATCH --job-name=motionstyle-train
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=8
#SBATCH --time=12:00:00
#SBATCH --output=motionstyle-train-%j.log
set -euo pipefail

# Optional: the interface the ranks talk over (e.g. ib0); MASTER_PORT overrides the port derived
# from the job id.
# export GLOO_SOCKET_IFNAME=ib0

# Stop with a checkpoint a few minutes before the time limit: --max-minutes, or Slurm's SIGTERM.
srun --kill-on-bad-exit=1 motionstyle train "$@" --threads "${SLURM_CPUS_PER_TASK:-1}" --distributed
