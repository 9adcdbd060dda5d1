# Finished jobs of one `clrvis experiment` folder linked into another's (hard links, so nothing
# is copied), for deploy/reproduce.sh: a mode whose jobs include another mode's runs them once.
# `clrvis experiment` then checks each linked job's config against what it plans, and refuses
# one that differs. Sourced; tests/reuse_jobs_test.sh tests it.

# reuse_job SEEDS JOB DEST: the finished job folder JOB (its seed, after the last "-s", below
# SEEDS) as DEST, unless DEST exists
reuse_job() {
  local seeds=$1 job=$2 dest=$3 seed=${2##*-s}
  if [[ -f $job/DONE && ! -e $dest && $seed =~ ^[0-9]+$ && $seed -lt $seeds ]]; then
    mkdir -p "$(dirname "$dest")"
    cp -al "$job" "$dest"
    rm -f "$dest/.lock"  # its own lock, not a hard link to the other folder's
  fi
}

# reuse SEEDS FROM OUT PATTERN...: FROM's finished jobs PATTERN-sK (PATTERN a glob), K < SEEDS,
# into OUT under their own names
reuse() {
  local seeds=$1 from=$2 to=$3 pattern job
  shift 3
  for pattern in "$@"; do
    for job in "$from/jobs/"$pattern-s*; do
      if [[ -d $job ]]; then reuse_job "$seeds" "$job" "$to/jobs/${job##*/}"; fi
    done
  done
}

# reuse_as SEEDS FROM OUT NAME AS: FROM's finished jobs NAME-sK, K < SEEDS, into OUT as AS-sK
reuse_as() {
  local seeds=$1 from=$2 to=$3 name=$4 as=$5 job
  for job in "$from/jobs/$name"-s*; do
    if [[ -d $job ]]; then reuse_job "$seeds" "$job" "$to/jobs/$as-s${job##*-s}"; fi
  done
}
