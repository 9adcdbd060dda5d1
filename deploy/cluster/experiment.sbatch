#!/bin/bash
# A Slurm job array over the lines of a plan of `clrvis experiment --plan PLAN`, one job of the
# experiment per array task (docs/experiment.md, "On a cluster"):
#
#   sbatch --array=0-$(( $(wc -l < PLAN) - 1 ))%K deploy/cluster/experiment.sbatch PLAN
#
# K: how many jobs at once. Task i runs line i+1 of PLAN, a whole command
# (`clrvis experiment --from OUT --plan-id ID --job NAME`) that writes only inside its job's
# folder of OUT, which every node must see at the same path (NFS or similar), and finds
# `clrvis` where the plan says (install the same .deb on every node: deploy/package.sh).
# scancel stops a task with SIGTERM: its job keeps its checkpoint, and the task run again
# (sbatch again, or --requeue) goes on from it. Then, anywhere:
# clrvis experiment --from OUT --collect.
#SBATCH --job-name=clrvis-experiment
#SBATCH --cpus-per-task=2
#SBATCH --output=clrvis-experiment-%A_%a.out
set -euo pipefail
plan=${1:?usage: sbatch --array=0-N%K experiment.sbatch PLAN}
task=${SLURM_ARRAY_TASK_ID:?not an array task: sbatch --array=0-N%K}
line=$(sed -n "$((task + 1))p" "$plan")
if [[ -z "$line" ]]; then
  echo "experiment.sbatch: $plan has no line $((task + 1)) (array task $task)" >&2
  exit 2
fi
exec bash -c "$line"
