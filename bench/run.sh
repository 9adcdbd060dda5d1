#!/usr/bin/env bash
# Runs the benchmarks of bench/ on one core (taskset -c 1), 5 repetitions each, medians only.
# Usage: bench/run.sh [BUILD_DIR]   (default build/release; build it first with deploy/build.sh)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$here/build/release}
common=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=1)
echo "== env_bench (stepping vs bare mj_step, rendering, PNG encoding), one core"
taskset -c 1 "$build/bench/env_bench" "${common[@]}" 2>&1 | grep -E "median|^Run on|^Benchmark"
echo "== ppo_bench (1M Reacher steps including all updates, next to bare env stepping), one core"
taskset -c 1 "$build/bench/ppo_bench" --steps 1000000 --runs 3 --curve "$build/ppo_bench_curve.csv"
echo "== embedder_bench (a full embedder round on 2000 Reacher frames, map-quality ablations), one core"
taskset -c 1 "$build/bench/embedder_bench" --frames 2000
echo "== t-SNE against scikit-learn (needs Debian's python3-sklearn), one core"
dpkg -s python3-sklearn >/dev/null 2>&1 || apt-get install -y -qq --no-install-recommends python3-sklearn
taskset -c 1 "$here/bench/tsne_vs_sklearn.py" --runs 5
echo "== DDS between processes: LabelFrame throughput, PolicyWeights broadcast to 4 actors"
"$build/bench/dds_bench" --runs 5
echo "== the whole system (clrvis run, 1/2/4 actors) against single-process PPO"
"$here/bench/system_bench.py" --build "$build" --runs 3
