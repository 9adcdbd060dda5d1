#!/usr/bin/env bash
# The test suite: installs every dependency, builds, and runs all ctest tests (unit,
# integration with real processes over real Fast DDS, and the `slow` learning tests).
#   deploy/test.sh                 everything (of the chaos suite, three faults: bench/chaos_bench
#                                  runs them all)
#   CLRVIS_SKIP_SLOW=1 deploy/test.sh   without the tests labelled slow
#   CLRVIS_PRESET=asan deploy/test.sh   under AddressSanitizer + UBSan
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
preset=${CLRVIS_PRESET:-release}
bash "$here/deploy/build.sh" "$preset"
cd "$here"
# the tests' files (::testing::TempDir()) in a folder of this run's: a passed suite leaves
# nothing behind, a failed one keeps them to look at and says where
tests_tmp=$(mktemp -d /tmp/clrvis-tests.XXXXXX)
export TEST_TMPDIR=$tests_tmp
trap 'rc=$?; if [[ $rc == 0 ]]; then rm -rf "$tests_tmp"; else echo "test.sh: the tests'"'"' files are in $tests_tmp" >&2; fi' EXIT
# every test runs once: a retry would hide a race a user meets
args=(--preset "$preset" -j "$(nproc)" --output-on-failure --timeout 900)
# the chaos suite (tests/chaos_test.cc: a run across network namespaces under each fault) is
# bench/chaos_bench's; the suite runs three of its faults
chaos_subset='ChaosTest.*/(handshake|never_deliver|kill_learner)( |$)'
if [[ "${CLRVIS_SKIP_SLOW:-0}" == 1 ]]; then
  ctest "${args[@]}" --label-exclude 'slow|chaos|scale'
else
  ctest "${args[@]}" --label-exclude 'chaos|scale'
  ctest "${args[@]}" --label-regex chaos --tests-regex "$chaos_subset"
fi
