#!/bin/sh
# Every relative link of the project's documents resolves inside the repository: a file or
# folder of this tree (an anchor after '#' aside), never a path outside it. Prints each broken
# link as FILE: TARGET and exits 1 if there is one.
#   tests/doc_links.sh REPOSITORY_ROOT
set -eu
root=$(cd "${1:?usage: doc_links.sh REPOSITORY_ROOT}" && pwd -P)
cd "$root"
broken=0
for doc in README.md CHANGELOG.md docs/*.md results/README.md results/HISTORY.md bench/RESULTS.md; do
  [ -f "$doc" ] || { echo "$doc: missing"; broken=1; continue; }
  dir=$(dirname "$doc")
  # the targets of [text](target) and ![alt](target), one per line
  for target in $(grep -o '\]([^)[:space:]]*)' "$doc" | sed 's/^](//; s/)$//'); do
    case $target in
      http://* | https://* | mailto:* | '#'*) continue ;;
    esac
    path=${target%%#*}
    resolved=$(cd "$dir" && realpath -m "$path")
    case $resolved in
      "$root" | "$root"/*) ;;
      *) echo "$doc: $target (outside the repository)"; broken=1; continue ;;
    esac
    [ -e "$resolved" ] || { echo "$doc: $target (no such file)"; broken=1; }
  done
done
[ $broken -eq 0 ] && echo "doc_links: every link resolves inside the repository"
exit $broken
