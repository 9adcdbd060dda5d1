#!/usr/bin/env bash
# The human-time model's table (labeler/human_time_model.h): for each env, one CLRVis run of
# deploy/configs/ENV.yaml (seed SEED) recorded by bench/record_rounds.sh (its LabelFrames and
# StateMaps among its rounds' topics, by the run's own recorder), then `clrvis human-time` has a scripted person in the labeling page (Chromium)
# give the simulated human's ranking of ROUNDS of its maps for each M of MS, and converts the
# operations to seconds; then has a scripted person answer PAIRS (20) of DRLHP's pairs of each
# of those rounds on the comparison page (`clrvis human-time --compare`). Writes
# results/human_time/ENV/{rankings,table}.csv, results/human_time/ENV/compare/, and
# results/human_time/table.csv and compare_table.csv (every env), and build.txt (the build that
# made them, when every table is one build's).
#   ENVS="reacher swimmer half_cheetah" MS=4,6,8,12,16 ROUNDS=0,3,7 SEED=0 deploy/human_time.sh
# A finished env's capture in runs/human-time-ENV/ is reused.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/deploy/build.sh" release
cd "$here"
clrvis=build/release/deploy/clrvis
ms=${MS:-4,6,8,12,16}
rounds=${ROUNDS:-0,3,7}
seed=${SEED:-0}
for env in ${ENVS:-reacher swimmer half_cheetah}; do
  work=runs/human-time-$env
  mkdir -p "$work"
  if [[ ! -f $work/DONE ]]; then
    rm -rf "$work/run" "$work/frames.mcap"
    sed -e '/^learner:/a\  frame_readers: 4' -e "s/^  seed: .*/  seed: $seed/" \
      "deploy/configs/$env.yaml" > "$work/config.yaml"
    # the run's rounds recorded by the run's own recorder (`clrvis record --run-id`), which
    # the actors wait for among the frames' readers, so it misses no frame
    CLRVIS="$clrvis" bash bench/record_rounds.sh "$env" "$seed" "$work/frames.mcap" \
      > "$work/record.log" 2>&1 || { tail -20 "$work/record.log" >&2; exit 1; }
    touch "$work/DONE"
  fi
  start=$(date +%s)
  "$clrvis" human-time "$work/frames.mcap" --config "$work/config.yaml" --ranked-clusters "$ms" \
    --rounds "$rounds" --out "results/human_time/$env"
  echo "human_time.sh: $env ranked in $(($(date +%s) - start)) s"
  # DRLHP's comparisons by the same model: PAIRS pairs of each of ROUNDS on the comparison page
  "$clrvis" human-time "$work/frames.mcap" --config "$work/config.yaml" --compare \
    --pairs "${PAIRS:-20}" --rounds "$rounds" --out "results/human_time/$env/compare"
done
{
  echo "env,ranked_clusters,rankings,mean_s,sd_s,median_s,min_s,max_s"
  for t in results/human_time/*/table.csv; do tail -n +2 "$t"; done
} > results/human_time/table.csv
{
  echo "env,rounds,pairs_per_round,mean_s,sd_s,min_s,max_s"
  for t in results/human_time/*/compare/compare_table.csv; do tail -n +2 "$t"; done
} > results/human_time/compare_table.csv
# the build that made the merged tables (each table's build.txt, by `clrvis human-time`): named
# only when it is one build; a table of another build or of none leaves the folder unnamed
rm -f results/human_time/build.txt
builds=$(for t in results/human_time/*/table.csv results/human_time/*/compare/compare_table.csv; do
  b=$(dirname "$t")/build.txt
  if [[ -f $b ]]; then cat "$b"; else echo "(none: $b)"; fi
done | sort -u)
if [[ $(wc -l <<< "$builds") == 1 && $builds != "(none"* ]]; then
  echo "$builds" > results/human_time/build.txt
else
  echo "human_time.sh: warning: the tables are not one build's, so results/human_time/ names none:" >&2
  echo "$builds" >&2
fi
echo "human_time.sh: results/human_time/table.csv, results/human_time/compare_table.csv"
