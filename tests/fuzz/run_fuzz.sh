#!/bin/sh
# Runs a fuzzer for SECONDS from a fresh seed corpus in WORK; any crash, leak, timeout or
# allocation over 512 MiB fails (libFuzzer leaves the input as WORK/crash-*).
# Usage: run_fuzz.sh FUZZER SECONDS WORK SEEDS DICT
#   SEEDS  a program that writes seeds into the folder it is given, or a folder of seeds
#   DICT   a libFuzzer dictionary, or - for none
# A campaign (bench/RESULTS.md): the same with SECONDS=600, keeping WORK/corpus.
set -eu
fuzzer=$(readlink -f "$1") seconds=$2 work=$3 seeds=$(readlink -f "$4") dict=$5
if [ "$dict" != - ]; then dict=$(readlink -f "$dict"); fi
mkdir -p "$work/corpus" "$work/seeds"
if [ -d "$seeds" ]; then
  cp "$seeds"/* "$work/seeds/"
else
  "$seeds" "$work/seeds"
fi
set --
if [ "$dict" != - ]; then set -- -dict="$dict"; fi
cd "$work"
exec "$fuzzer" -max_total_time="$seconds" -malloc_limit_mb=512 -rss_limit_mb=2048 -timeout=10 \
  -max_len=65536 -print_final_stats=1 "$@" corpus seeds
