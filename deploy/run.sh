#!/usr/bin/env bash
# The main job. Installs the dependencies, builds, and runs the most complete real thing the
# project has so far. The full CLRVis run on Reacher with the simulated human is not built yet
# (it needs the reward model, embedder, labelers and node processes of issues 4-7), so this runs
# the paper's oracle baseline: PPO on Reacher's oracle reward for 1M steps (about 20 s), then
# renders the trained policy and plots its learning curve.
#   runs/oracle-reacher/curve.png     learning curve (oracle episode return vs env steps)
#   runs/oracle-reacher/frames/       the trained policy's first evaluation episode
#   runs/oracle-reacher/*.csv         per-update and per-episode logs; final.ckpt
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/deploy/build.sh" release
cd "$here"
out=runs/oracle-reacher
echo "run.sh: the full CLRVis run is not built yet; running the oracle PPO baseline on Reacher"
build/release/deploy/clrvis oracle --env reacher --steps 1000000 --seed 0 --out "$out"
gnuplot -e "dir='$out'; env='reacher'" deploy/plot_oracle.gp
echo "run.sh: learning curve in $out/curve.png, frames of the trained policy in $out/frames/"
