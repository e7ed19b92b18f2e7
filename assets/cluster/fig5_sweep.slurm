#!/bin/bash
# The paper's Fig. 5 sweep (SPH, the paper's 50 x 25 x 50 box at dx = a/3, N = 4..11) on a
# Slurm cluster, resumable across job time limits. Not runnable on a workstation; read
# docs/sweeps.md ("On a cluster") first. Submit the chain of jobs once:
#   for i in 1 2 3 4 5 6; do sbatch assets/cluster/fig5_sweep.slurm; done
# --dependency=singleton (below) runs them one after another: each continues the sweep
# recorded in $SWEEP_DIR (sweep --resume), losing at most the trials in flight when the
# previous job hit its limit, and those continue from their last checkpoint (every
# --checkpoint-every seconds). A job that finds the sweep finished prints the table and ends.
#
#SBATCH --job-name=magchain-fig5
#SBATCH --dependency=singleton
#SBATCH --nodes=10
#SBATCH --ntasks-per-node=8        # ranks per node: trials at once per node
#SBATCH --cpus-per-task=8          # cores of one trial (its OpenMP threads)
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@300          # SIGTERM 5 min before the limit (recorded trials are safe anyway)
#SBATCH --output=magchain-fig5-%j.log
set -euo pipefail

MAGCHAIN=${MAGCHAIN:-magchain}                    # the installed program (built with MAGCHAIN_MPI=ON)
SWEEP_DIR=${SWEEP_DIR:-$SLURM_SUBMIT_DIR/fig5_sweep}  # on a file system every node sees
export OMP_NUM_THREADS=$SLURM_CPUS_PER_TASK
export OMP_PROC_BIND=close OMP_PLACES=cores

if [ -f "$SWEEP_DIR/sweep.json" ]; then
  args=(--resume "$SWEEP_DIR")                     # the recorded scenario and options
else
  # 8 frequencies per round: each round of one N is one wave of 8 trials; all 8 N at once
  # keep the 80 ranks busy. The options are recorded and must not change between jobs.
  # Bracket [0.5, 2] x w_c(Eq. 27) and tolerance 0.01: the sweep's defaults. One rotation
  # per trial: 67 k steps near w_c (docs/paper-box.md).
  args=(sph_paper_box --n 4..11 --points 8 --rotations 1
        --set fluid.threads="$SLURM_CPUS_PER_TASK" --out "$SWEEP_DIR")
fi
# One trial per rank at a time; --checkpoint-every 1800: a trial cut by the time limit
# loses at most half an hour of its run.
srun --cpu-bind=cores "$MAGCHAIN" sweep "${args[@]}" --threads 1 --checkpoint-every 1800 --csv \
  > "$SWEEP_DIR.table.$SLURM_JOB_ID.csv"
