#!/usr/bin/env bash
# Which DRLHP should the figures report? The 3-seed study of results/drlhp-study/ (issue 38):
# for each env, DRLHP with uniform pairs or queries by ensemble disagreement, each with the
# paper's 2 epochs a round ("e0": no --drlhp-epochs-per-round) or 10 ("e10"), against the same
# CLRVis runs (short-term, deploy/configs/ENV.yaml, no oracle), each a `clrvis experiment`
# folder runs/study-ENV-SEL-eE copied to results/drlhp-study/ENV-SEL-eE/, then the study's
# README tables (`clrvis tables`). CLRVis's finished jobs and those of the DRLHP that
# deploy/reproduce.sh runs (disagreement, 10 epochs) are linked in from
# runs/experiment-ENV-short/ when it has them (`clrvis experiment` checks their configs).
# Interrupted, the same command resumes.
#   SEEDS=3 JOBS=2 ENVS="reacher half_cheetah" deploy/drlhp_study.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/deploy/build.sh" release
cd "$here"
source deploy/reuse_jobs.sh
clrvis=build/release/deploy/clrvis
seeds=${SEEDS:-3}
jobs=${JOBS:-2}
for env in ${ENVS:-reacher half_cheetah}; do
  for selection in uniform disagreement; do
    for epochs in 0 10; do
      name=$env-$selection-e$epochs
      out=runs/study-$name
      short=runs/experiment-$env-short
      reuse "$seeds" "$short" "$out" clrvis
      fit=()
      if [[ $epochs != 0 ]]; then fit=(--drlhp-epochs-per-round "$epochs"); fi
      if [[ $selection == disagreement && $epochs == 10 ]]; then
        reuse "$seeds" "$short" "$out" drlhp
      fi
      start=$(date +%s)
      "$clrvis" experiment "deploy/configs/$env.yaml" --seeds "$seeds" --no-oracle \
        --drlhp-selection "$selection" "${fit[@]}" --jobs "$jobs" --out "$out" --status-every 60
      mkdir -p "results/drlhp-study/$name"
      cp "$out"/{results.csv,summary.csv,report.md,jobs.csv} "results/drlhp-study/$name/"
      echo "drlhp_study.sh: $name done in $(($(date +%s) - start)) s -> results/drlhp-study/$name/"
    done
  done
done
if ! "$clrvis" tables --readme results/drlhp-study/README.md; then
  echo "drlhp_study.sh: results/drlhp-study/README.md's tables not written" >&2
fi
