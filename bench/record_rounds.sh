#!/usr/bin/env bash
# Records the feedback rounds of one real CLRVis run for bench/encoder_budget: `clrvis run` of
# the shipped config of ENV with env.seed SEED, every round's SampleRequest, LabelFrame,
# StateMap, ClusterRanking and RewardModelWeights captured by `clrvis record --run-id` (the
# run's own recorder: with learner.frame_readers 4 the actors wait for it too, so it misses no
# frame of any round).
#   bench/record_rounds.sh ENV SEED OUT.mcap [ROUNDS]   (ROUNDS: learner.rounds, default the config's)
# Then: build/release/bench/encoder_budget --config deploy/configs/ENV.yaml OUT.mcap:SEED ...
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
env=${1:?ENV}
seed=${2:?SEED}
out=${3:?OUT.mcap}
rounds=${4:-}
clrvis=${CLRVIS:-$here/build/release/deploy/clrvis}
[[ -x "$clrvis" ]] || { echo "record_rounds: no clrvis at $clrvis (deploy/build.sh first)" >&2; exit 2; }
work=$(mktemp -d /tmp/clrvis-rounds.XXXXXX)
config="$work/config.yaml"
# the shipped config with this seed, its recorder among the frames' readers (and fewer rounds)
sed -e "0,/^  seed: .*/s//  seed: $seed/" -e "s/^learner:\$/learner:\n  frame_readers: 4/" \
  "$here/deploy/configs/$env.yaml" > "$config"
if [[ -n "$rounds" ]]; then sed -i "s/^  rounds: .*/  rounds: $rounds/" "$config"; fi
domain=${CLRVIS_RECORD_DOMAIN:-$((100 + RANDOM % 100))}
partition=rounds-$$
"$clrvis" run "$config" --out "$work/run" --domain "$domain" --partition "$partition" \
  --status-every 30 &
run=$!
trap 'kill $run ${recorder:-} 2>/dev/null || true' EXIT
run_id=""
for _ in $(seq 300); do  # the run's id, once its launch.json is written (at most 30 s)
  run_id=$(sed -n 's/.*"run_id": *"\([0-9a-f]*\)".*/\1/p' "$work/run/launch.json" 2>/dev/null || true)
  [[ -n "$run_id" ]] && break
  sleep 0.1
done
[[ -n "$run_id" ]] || { echo "record_rounds: the run wrote no launch.json" >&2; exit 1; }
"$clrvis" record --out "$out" --domain "$domain" --partition "$partition" --run-id "$run_id" \
  --topics clrvis/SampleRequest,clrvis/LabelFrame,clrvis/StateMap,clrvis/ClusterRanking,clrvis/RewardModelWeights \
  > "$work/record.log" 2>&1 &
recorder=$!
wait $run
kill -INT $recorder
wait $recorder || true
trap - EXIT
"$clrvis" capture info "$out"
echo "record_rounds: $out (the run: $work/run)"
