#!/bin/bash
# The lines of a plan of `clrvis experiment --plan PLAN` run by GNU parallel (Debian package
# `parallel`), J at a time on this machine, or on the hosts of HOSTS over ssh (each with the
# same `clrvis` at the path the plan names and the experiment's folder at the same path):
#
#   deploy/cluster/parallel.sh PLAN [-j J] [--sshloginfile HOSTS]
#
# which is `parallel --will-cite [OPTIONS] :::: PLAN`. A job interrupted (Ctrl-C) keeps its
# checkpoint; the same command again runs what is not done (a finished job's line does
# nothing). Then: clrvis experiment --from OUT --collect.
set -euo pipefail
plan=${1:?usage: parallel.sh PLAN [GNU parallel options, e.g. -j 4 --sshloginfile HOSTS]}
shift
exec parallel --will-cite --line-buffer "$@" :::: "$plan"
