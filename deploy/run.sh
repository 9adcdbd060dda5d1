#!/usr/bin/env bash
# The main job. Installs the dependencies, builds, and runs the most complete real thing the
# project has so far: the full CLRVis run on Reacher with the simulated human does not exist
# yet (issues 3-9), so this renders random-policy frames of each of the three environments
# with real MuJoCo physics and OSMesa, into runs/render/ENV/ (PNG frames + states.csv).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/deploy/build.sh" release
cd "$here"
clrvis=build/release/deploy/clrvis
echo "run.sh: the full CLRVis run is not built yet; rendering the three environments instead"
for env in reacher swimmer half_cheetah; do
  "$clrvis" render --env "$env" --seed 0 --steps 200 --every 10 --out "runs/render/$env"
done
echo "run.sh: frames in runs/render/"
