#!/usr/bin/env bash
# Installs the dependencies, configures and builds the given CMake preset (default: release).
# Shared by run.sh and test.sh.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
preset=${1:-release}
bash "$here/deploy/install-deps.sh"
cd "$here"
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
