#!/usr/bin/env bash
# Installs every Debian package the project needs to build, test and run. Idempotent: a
# second run installs nothing and exits quickly. Nothing is fetched from outside the
# Debian and npm registries.
set -euo pipefail

packages=(
  # build
  build-essential cmake ninja-build pkg-config git
  # middleware and its code generator / tools
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # physics (Debian's mujoco CMake config names the qhull headers), rendering, maths, images
  libmujoco-dev libqhull-dev libosmesa6-dev libeigen3-dev libopencv-dev
  # command line, config, logging, json, http
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libcpp-httplib-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # reference tools used by tests, benchmarks and figures (plots)
  python3-numpy gnuplot-nox
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
