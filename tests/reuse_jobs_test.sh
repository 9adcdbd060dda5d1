#!/usr/bin/env bash
# deploy/reuse_jobs.sh: finished jobs below the seed count linked in under their own or a new
# name, unfinished ones and existing destinations left alone, the job's lock not shared, and
# the caller's variables untouched (a loop variable named like the caller's once renamed every
# later run folder of deploy/reproduce.sh).
set -euo pipefail
source "$1/deploy/reuse_jobs.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "reuse_jobs_test: $*" >&2; exit 1; }
from=$dir/experiment-reacher-short  # "-s" in the folder's name too
mkdir -p "$from/jobs"/{clrvis-s0,clrvis-s1,clrvis-s12,oracle-s0,drlhp-s0,drlhp-3000-s2}
touch "$from/jobs"/{clrvis-s0,clrvis-s12,oracle-s0,drlhp-3000-s2}/DONE
echo result > "$from/jobs/clrvis-s0/results.csv"
touch "$from/jobs/clrvis-s0/.lock"
name=-short pattern=kept job=kept
reuse 10 "$from" "$dir/out" clrvis oracle "drlhp-*"
[[ $name == -short && $pattern == kept && $job == kept ]] || fail "the caller's variables changed"
got=$(cd "$dir/out/jobs" && ls | tr '\n' ' ')
[[ $got == "clrvis-s0 drlhp-3000-s2 oracle-s0 " ]] || fail "reuse linked '$got'"
[[ ! -e $dir/out/jobs/clrvis-s0/.lock ]] || fail "the lock was linked"
[[ -e $from/jobs/clrvis-s0/.lock ]] || fail "the source's lock was removed"
[[ $(stat -c %h "$dir/out/jobs/clrvis-s0/results.csv") == 2 ]] || fail "not a hard link"
# an existing destination is kept as it is
rm "$dir/out/jobs/oracle-s0/DONE"
reuse 10 "$from" "$dir/out" oracle
[[ ! -e $dir/out/jobs/oracle-s0/DONE ]] || fail "an existing job was replaced"
# the seed count bounds by number, not by text (12 is not below 2)
reuse 2 "$from" "$dir/two" clrvis
got=$(cd "$dir/two/jobs" && ls | tr '\n' ' ')
[[ $got == "clrvis-s0 " ]] || fail "reuse with 2 seeds linked '$got'"
reuse_as 10 "$from" "$dir/sweep" clrvis clrvis-m6
got=$(cd "$dir/sweep/jobs" && ls | tr '\n' ' ')
[[ $got == "clrvis-m6-s0 " ]] || fail "reuse_as linked '$got'"
# nothing to reuse: no error, nothing made
reuse 10 "$dir/none" "$dir/empty" clrvis
reuse_as 10 "$dir/none" "$dir/empty" clrvis clrvis-m6
[[ ! -e $dir/empty ]] || fail "an empty folder was made"
echo "reuse_jobs_test: finished jobs linked in by name and seed, the rest left alone"
