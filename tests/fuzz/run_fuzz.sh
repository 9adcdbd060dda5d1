#!/bin/sh
# Runs the MCAP reader fuzzer for SECONDS from a fresh seed corpus in WORK; any crash, leak,
# timeout or allocation over 512 MiB fails (libFuzzer leaves the input as WORK/crash-*).
# Usage: run_fuzz.sh FUZZER SEED_MAKER SECONDS WORK
# A longer campaign (documented in README): the same with SECONDS=3600, keeping WORK/corpus.
set -eu
fuzzer=$1 seeds=$2 seconds=$3 work=$4
dict=$(cd "$(dirname "$0")" && pwd)/mcap.dict
mkdir -p "$work/corpus" "$work/seeds"
"$seeds" "$work/seeds"
cd "$work"
exec "$fuzzer" -max_total_time="$seconds" -malloc_limit_mb=512 -rss_limit_mb=2048 -timeout=10 \
  -max_len=65536 -dict="$dict" -print_final_stats=1 corpus seeds
