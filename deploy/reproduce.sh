#!/usr/bin/env bash
# The paper's short-term comparison (its "time-limited performance" figure), made by this
# system: `clrvis experiment` — CLRVis with the simulated human, DRLHP at equal human time and
# PPO on the oracle reward, SEEDS seeds each — on Reacher, Swimmer and HalfCheetah, then the
# CSVs, report and figures copied to results/ENV/. Interrupted, the same command resumes.
#   SEEDS=10 JOBS=2 ENVS="reacher swimmer half_cheetah" deploy/reproduce.sh
# MODE=long makes the paper's long-term figure instead (DRLHP with DRLHP_TOTALS comparisons
# over the run, default "1000 3000 10000"; the paper runs it on Reacher and HalfCheetah) into
# results/ENV-long/ (SEEDS defaults to 5 there: seeds 0-4 of the short-term runs are reused):
#   MODE=long ENVS="reacher half_cheetah" deploy/reproduce.sh
# CLRVIS_ROUNDS=R runs CLRVis for R rounds there instead of the config's 8, as the paper's
# long-term figure does (CLRVis to 1330 s on Reacher, 1800 s on HalfCheetah; at the configs'
# 161.5-165.6 s a ranking, M = 6, the 8 rounds reach 1292-1325 s and 16 rounds pass both), into
# results/ENV-long-clrvisR/; the DRLHP and oracle runs are the same as without it, so finished
# ones in runs/experiment-ENV-long/ are reused (hard links), not run again, as MODE=long reuses
# the CLRVis and oracle runs of runs/experiment-ENV-short/:
#   MODE=long SEEDS=10 DRLHP_TOTALS="1000 3000 5000 10000" CLRVIS_ROUNDS=16 ENVS=reacher \
#     deploy/reproduce.sh
# MODE=break-even sweeps CLRVis over M (RANKED, default "4,6,8,12,16"; each charged its
# modelled seconds from results/human_time/ENV/table.csv, deploy/human_time.sh) and DRLHP over
# comparisons per round (BUDGETS, default "10,30,100,300"), and finds the seconds per ranking
# below which CLRVis beats DRLHP at equal human time (deploy/experiment/break_even.h), into
# results/ENV-break-even/ (SEEDS defaults to 3 there; its CLRVis at the config's own M is the
# short-term CLRVis, so finished runs/experiment-ENV-short/clrvis-sK are reused as clrvis-mM-sK):
#   MODE=break-even ENVS="reacher half_cheetah" deploy/reproduce.sh
# MODE=ablation runs CLRVis without the mixed policy, without the reward embedding and without
# the contrastive one, beside CLRVis and DRLHP (reused from runs/experiment-ENV-short/), into
# results/ENV-ablation/; MODE=noise CLRVis with a simulated human who errs at NOISE (percent,
# default "0,10,20,30"; NOISE_KIND swap, mix or both), beside DRLHP, into results/ENV-noise/:
#   MODE=ablation ENVS="reacher half_cheetah" deploy/reproduce.sh
# COMPARISON_SECONDS=S charges (and budgets) a DRLHP comparison S seconds instead of the
# paper's 3 (`--comparison-seconds`; the human-time model's is results/human_time/
# compare_table.csv): both methods by one time model, into results/ENV-MODE-modelled/:
#   COMPARISON_SECONDS=5.35 ENVS="reacher half_cheetah" deploy/reproduce.sh
# DRLHP is run at its strongest everywhere (results/drlhp-study/): queries by ensemble
# disagreement and 10 epochs a round after each later round; DRLHP_SELECTION=uniform
# DRLHP_EPOCHS=2 give the paper's baseline instead.
# After each environment, seed 0 is run again into runs/rerun-ENV-MODE/ and its rows must be
# the experiment's byte for byte (RERUN_CHECK=0 skips it); at the end results/README.md's tables
# are made again from the CSVs (`clrvis tables --readme results/README.md`).
# (two runs at a time use the 2-core VM better than one: results/README.md, "Time")
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/deploy/build.sh" release
cd "$here"
seeds=${SEEDS:-10}
jobs=${JOBS:-2}
mode=${MODE:-short}
case $mode in
  short) extra=() suffix="" name=-short ;;  # results/ENV/, runs/experiment-ENV-short/
  long) seeds=${SEEDS:-5}
        read -r -a totals <<<"${DRLHP_TOTALS:-1000 3000 10000}"
        extra=(--drlhp-totals "${totals[@]}") suffix=-long
        if [[ -n ${CLRVIS_ROUNDS:-} ]]; then
          extra+=(--clrvis-rounds "$CLRVIS_ROUNDS") suffix=-long-clrvis$CLRVIS_ROUNDS
        fi
        name=$suffix ;;
  break-even) seeds=${SEEDS:-3}
        extra=(--ranked-clusters "${RANKED:-4,6,8,12,16}" --drlhp-per-round "${BUDGETS:-10,30,100,300}")
        suffix=-break-even name=$suffix ;;
  ablation) extra=() suffix=-ablation name=$suffix ;;
  noise) extra=(--noise-levels "${NOISE:-0,10,20,30}" --noise-kind "${NOISE_KIND:-both}")
        suffix=-noise name=$suffix ;;
  *) echo "reproduce.sh: MODE must be short, long, break-even, ablation or noise, not '$mode'" >&2
     exit 2 ;;
esac
# finished jobs of another mode's experiment linked in, not run again (deploy/reuse_jobs.sh)
source "$here/deploy/reuse_jobs.sh"
# FIRST_SEED=F runs seeds F.. instead of 0.. (held-out seeds to choose a setting on, e.g. M by
# MODE=break-even FIRST_SEED=100 SEEDS=3), into results/ENV-MODE-heldout/
extra+=(--drlhp-selection "${DRLHP_SELECTION:-disagreement}"
        --drlhp-epochs-per-round "${DRLHP_EPOCHS:-10}")
first=${FIRST_SEED:-0}
if [[ $first != 0 ]]; then
  extra+=(--first-seed "$first")
  suffix=$suffix-heldout name=$name-heldout
fi
if [[ -n ${COMPARISON_SECONDS:-} ]]; then
  extra+=(--comparison-seconds "$COMPARISON_SECONDS")
  suffix=$suffix-modelled name=$name-modelled
fi
for env in ${ENVS:-reacher swimmer half_cheetah}; do
  out=runs/experiment-$env$name
  start=$(date +%s)
  # finished jobs another mode ran with the same config are reused (hard links), not run again;
  # `clrvis experiment` refuses one whose config is not what this invocation asks for
  if [[ $suffix == -long-clrvis* ]]; then
    reuse "$seeds" runs/experiment-$env-long "$out" "drlhp-*" oracle
  elif [[ $mode == long ]]; then
    reuse "$seeds" runs/experiment-$env-short "$out" clrvis oracle
  elif [[ $mode == ablation || $mode == noise ]]; then
    reuse "$seeds" "runs/experiment-$env-short${COMPARISON_SECONDS:+-modelled}" "$out" clrvis drlhp
  elif [[ -n ${COMPARISON_SECONDS:-} && $first == 0 ]]; then  # short: CLRVis and the oracle
    # are the same as short mode's
    reuse "$seeds" runs/experiment-$env-short "$out" clrvis oracle
  elif [[ $mode == break-even && $first == 0 ]]; then  # the sweep's CLRVis of the config's M
    # is the short-term CLRVis (the same config text: `clrvis experiment` checks it)
    m=$(awk '$1 == "ranked_clusters:" {print $2; exit}' "deploy/configs/$env.yaml")
    if [[ -n $m && ,${RANKED:-4,6,8,12,16}, == *,$m,* ]]; then
      reuse_as "$seeds" runs/experiment-$env-short "$out" clrvis "clrvis-m$m"
    fi
  fi
  modelled=()
  if [[ $mode == break-even && -f results/human_time/$env/table.csv ]]; then
    modelled=(--human-time "results/human_time/$env/table.csv")
  fi
  build/release/deploy/clrvis experiment "deploy/configs/$env.yaml" --mode "$mode" \
    "${extra[@]}" "${modelled[@]}" --seeds "$seeds" --jobs "$jobs" --out "$out" --status-every 60
  dest=results/$env$suffix
  mkdir -p "$dest"
  cp "$out"/{results.csv,summary.csv,report.md,return_vs_human_seconds.png,return_vs_env_steps.png} \
    "$dest/"
  # jobs.csv: where and how long each job ran (report.md); maps.csv: the maps seed by seed
  for file in tsne_progression.png end_behaviour.png break_even.png break_even.csv \
    drlhp_budgets.csv jobs.csv maps.csv; do
    if [[ -f "$out/$file" ]]; then cp "$out/$file" "$dest/"; fi
  done
  echo "reproduce.sh: $env ($mode) done in $(($(date +%s) - start)) s -> $dest/"
  # the rerun check: the first seed run again by this build into a fresh folder gives its rows
  # byte for byte (RERUN_CHECK=0 skips it)
  if [[ ${RERUN_CHECK:-1} == 1 ]]; then
    rerun=runs/rerun-$env$name
    rm -rf "$rerun"
    build/release/deploy/clrvis experiment "deploy/configs/$env.yaml" --mode "$mode" \
      "${extra[@]}" "${modelled[@]}" --seeds 1 --jobs "$jobs" --out "$rerun" --no-figures \
      --status-every 60
    if ! cmp -s <(awk -F, -v s="$first" 'NR == 1 || $3 == s' "$out/results.csv") \
        "$rerun/results.csv"; then
      echo "reproduce.sh: $env ($mode): seed $first run again gives other rows than" \
        "$out/results.csv (diff $out/results.csv $rerun/results.csv)" >&2
      exit 1
    fi
    if [[ -f $out/maps.csv ]] && ! cmp -s <(awk -F, -v s="$first" 'NR == 1 || $3 == s' \
        "$out/maps.csv") "$rerun/maps.csv"; then
      echo "reproduce.sh: $env ($mode): seed $first run again gives other maps than" \
        "$out/maps.csv (diff $out/maps.csv $rerun/maps.csv)" >&2
      exit 1
    fi
    echo "reproduce.sh: $env ($mode): seed $first run again gives its rows byte for byte"
  fi
done
# results/README.md's tables from the folders its marker names (docs/experiment.md)
if ! build/release/deploy/clrvis tables --readme results/README.md; then
  echo "reproduce.sh: results/README.md's tables not written (a folder it names is missing?)" >&2
fi
