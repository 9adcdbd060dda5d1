#!/usr/bin/env bash
# The main job: a full CLRVis run on Reacher with the simulated human, as the paper (8 rounds of
# 2000 states, 250k PPO steps after each), every node its own process over Fast DDS
# (`clrvis run`), next to PPO on the oracle reward, then the figures. A few minutes on 2 cores.
#   runs/clrvis-reacher/return_vs_human_seconds.png   oracle return after each round of feedback
#   runs/clrvis-reacher/return_vs_env_steps.png       learning curve against the oracle baseline
#   runs/clrvis-reacher/metrics.csv, curve.csv        the numbers; logs/ of every node
#   runs/oracle-reacher/                              the oracle PPO baseline (2M steps)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/deploy/build.sh" release
cd "$here"
clrvis=build/release/deploy/clrvis
run=runs/clrvis-reacher
oracle=runs/oracle-reacher
if [[ -e "$run" ]]; then
  echo "run.sh: replacing the previous $run"
  rm -rf "$run"
fi
$clrvis run deploy/configs/reacher.yaml --out "$run"
echo "run.sh: the oracle PPO baseline (the same 2M steps)"
$clrvis oracle --env reacher --steps 2000000 --seed 0 --out "$oracle" --frames 0
gnuplot -e "dir='$oracle'; env='reacher'" deploy/plot_oracle.gp
gnuplot -e "dir='$run'; oracle='$oracle'; env='reacher'" deploy/plot_run.gp
echo "run.sh: figures in $run/return_vs_human_seconds.png and $run/return_vs_env_steps.png"
column -s, -t < "$run/metrics.csv"
