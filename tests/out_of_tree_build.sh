#!/bin/sh
# A second build of the project out of tree (cmake -S SRC -B a temporary folder) of `clrvis`
# and the experiment test, and that test run from there: nothing a command needs is found
# relative to where its binary was built (ctest label "slow": ~6 min on 2 cores).
#   sh tests/out_of_tree_build.sh SRC
set -eu
src=$1
dir=$(mktemp -d /tmp/clrvis-out-of-tree.XXXXXX)
trap 'rm -rf "$dir"' EXIT
cmake -S "$src" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCLRVIS_BUILD_BENCH=OFF >/dev/null
cmake --build "$dir" --target clrvis experiment_test >/dev/null
"$dir/tests/experiment_test" --gtest_filter='ExperimentTest.RunsResumesAndWritesTheFigures'
