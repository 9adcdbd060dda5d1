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
trap 'kill $round_pid $rollout_pid 2>/dev/null || true' EXIT

"$clrvis" record --out "$work/round.mcap" --domain "$domain" --partition "$partition" \
  --topics clrvis/SampleRequest,clrvis/LabelFrame,clrvis/StateMap,clrvis/ClusterRanking,clrvis/RewardModelWeights \
  > "$work/record-round.log" 2>&1 &
round_pid=$!
"$clrvis" record --out "$work/rollout.mcap" --domain "$domain" --partition "$partition" \
  --topics clrvis/NodeStatus,clrvis/PolicyWeights,clrvis/RolloutChunk \
  > "$work/record-rollout.log" 2>&1 &
rollout_pid=$!
sleep 2  # the recorders are up before the run's first message
"$clrvis" run "$here/captures/reacher.yaml" --out "$work/run" --domain "$domain" \
  --partition "$partition" --status-every 5
sleep 1
kill -INT $round_pid $rollout_pid
wait $round_pid $rollout_pid
trap - EXIT
cp "$work/round.mcap" "$work/rollout.mcap" "$here/captures/"
"$clrvis" --version | sed -n 2p > "$here/captures/build.txt"
"$clrvis" capture info "$here/captures/round.mcap"
"$clrvis" capture info "$here/captures/rollout.mcap"
echo "make_captures: written to $here/captures/ (the run: $work/run)"
