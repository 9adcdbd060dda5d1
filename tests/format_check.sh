#!/bin/sh
# The C++ sources are as clang-format (.clang-format) writes them: each file that is not is
# named with its first differences, and the check fails. Fix with
#   git ls-files '*.cc' '*.h' | xargs clang-format -i
#   tests/format_check.sh REPOSITORY_ROOT
set -eu
root=${1:?usage: format_check.sh REPOSITORY_ROOT}
cd "$root"
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  files=$(git ls-files '*.cc' '*.h')
else  # a source tree without its git folder (an exported tarball)
  files=$(find . -path ./build -prune -o -path '*/node_modules' -prune -o \
    \( -name '*.cc' -o -name '*.h' \) -print)
fi
# shellcheck disable=SC2086
if ! clang-format --dry-run --Werror $files 2> /tmp/format_check.$$; then
  grep "error:" /tmp/format_check.$$ | cut -d: -f1 | sort | uniq -c |
    awk '{print "format_check: " $2 ": " $1 " spot(s) not as clang-format writes them"}'
  head -40 /tmp/format_check.$$
  rm -f /tmp/format_check.$$
  exit 1
fi
rm -f /tmp/format_check.$$
echo "format_check: every C++ source as clang-format writes it"
