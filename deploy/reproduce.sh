#!/usr/bin/env bash
# The paper's short-term comparison (its "time-limited performance" figure), made by this
# system: `clrvis experiment` — CLRVis with the simulated human, DRLHP at equal human time and
# PPO on the oracle reward, SEEDS seeds each — on Reacher, Swimmer and HalfCheetah, then the
# CSVs, report and figures copied to results/ENV/. Interrupted, the same command resumes.
#   SEEDS=5 JOBS=2 ENVS="reacher swimmer half_cheetah" deploy/reproduce.sh
# (two runs at a time use the 2-core VM better than one: results/README.md, "Time")
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/deploy/build.sh" release
cd "$here"
seeds=${SEEDS:-5}
jobs=${JOBS:-2}
for env in ${ENVS:-reacher swimmer half_cheetah}; do
  out=runs/experiment-$env-short
  start=$(date +%s)
  build/release/deploy/clrvis experiment "deploy/configs/$env.yaml" --seeds "$seeds" \
    --jobs "$jobs" --out "$out" --status-every 60
  mkdir -p "results/$env"
  cp "$out"/{results.csv,summary.csv,report.md,return_vs_human_seconds.png,return_vs_env_steps.png} \
    "results/$env/"
  [[ -f "$out/tsne_progression.png" ]] && cp "$out/tsne_progression.png" "results/$env/"
  echo "reproduce.sh: $env done in $(($(date +%s) - start)) s -> results/$env/"
done
