#!/bin/sh
# Regenerates the committed captures in tests/data/captures/ from a real run: `clrvis run` of
# captures/reacher.yaml (two CLRVis rounds on Reacher: 2 actors, embedder, simulated labeler,
# learner, each its own process over DDS), recorded by two `clrvis record` processes:
#   round.mcap    SampleRequest, LabelFrame, StateMap, ClusterRanking, RewardModelWeights
#                 (the rounds' frames with their maps and rankings, and the reward models)
#   rollout.mcap  NodeStatus, PolicyWeights, RolloutChunk (the actors, the policies published
#                 and the rollouts they made)
#   build.txt     the recording build's flavour (`clrvis --version`'s second line: compiler,
#                 flags, instruction sets): the replay tests expect the recorded bytes only of
#                 a build of the same flavour, and skip, saying why, on any other
# Usage: tests/data/make_captures.sh [CLRVIS_BINARY]   (default build/release/deploy/clrvis)
# The tests that replay them (tests/capture_replay_test.cc) run the nodes with the same config.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
clrvis=${1:-$root/build/release/deploy/clrvis}
[ -x "$clrvis" ] || { echo "make_captures: no clrvis at $clrvis (build first: deploy/build.sh)" >&2; exit 2; }
domain=${CLRVIS_CAPTURE_DOMAIN:-171}
partition=captures-$$
work=$(mktemp -d /tmp/clrvis-captures.XXXXXX)
# the rollout recorder first (no rollout missed; it records whatever the partition carries),
# then the run, then the round recorder as the run's own (--run-id): the actors wait for it among
# their frame readers (frame_readers 4 in the config), so it misses no frame
# (tests/recorded_rounds_test.cc); the round's other topics are transient-local
"$clrvis" record --out "$work/rollout.mcap" --domain "$domain" --partition "$partition" \
  --topics clrvis/NodeStatus,clrvis/PolicyWeights,clrvis/RolloutChunk \
  > "$work/record-rollout.log" 2>&1 &
rollout_pid=$!
trap 'kill ${rollout_pid:-} ${run_pid:-} ${round_pid:-} 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  grep -q "^record: .* topics" "$work/record-rollout.log" && break
  sleep 0.1
done
"$clrvis" run "$here/captures/reacher.yaml" --out "$work/run" --domain "$domain" \
  --partition "$partition" --status-every 5 &
run_pid=$!
run_id=""
for _ in $(seq 300); do
  run_id=$(sed -n 's/.*"run_id": *"\([0-9a-f]*\)".*/\1/p' "$work/run/launch.json" 2>/dev/null || true)
  [ -n "$run_id" ] && break
  sleep 0.1
done
[ -n "$run_id" ] || { echo "make_captures: the run wrote no launch.json" >&2; exit 1; }
"$clrvis" record --out "$work/round.mcap" --domain "$domain" --partition "$partition" \
  --run-id "$run_id" \
  --topics clrvis/SampleRequest,clrvis/LabelFrame,clrvis/StateMap,clrvis/ClusterRanking,clrvis/RewardModelWeights \
  > "$work/record-round.log" 2>&1 &
round_pid=$!
wait $run_pid
kill -INT $round_pid $rollout_pid
wait $round_pid $rollout_pid
trap - EXIT
cp "$work/round.mcap" "$work/rollout.mcap" "$here/captures/"
"$clrvis" --version | sed -n 2p > "$here/captures/build.txt"
"$clrvis" capture info "$here/captures/round.mcap"
"$clrvis" capture info "$here/captures/rollout.mcap"
echo "make_captures: written to $here/captures/ (the run: $work/run)"
