#!/usr/bin/env bash
# Installs every Debian package the project needs to build, test and run, and the web pages'
# npm packages (labeler/web, deploy/dashboard/page; exactly as their package-lock.json pin
# them). Idempotent: a second run installs nothing and exits quickly. Nothing is fetched from
# outside the Debian and npm registries.
set -euo pipefail

packages=(
  # build
  build-essential cmake ninja-build pkg-config git
  # middleware and its code generator / tools
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # DDS Security keystores (clrvis security init): OpenSSL, as Fast DDS itself uses
  libssl-dev
  # physics (Debian's mujoco CMake config names the qhull headers), rendering, maths, images
  libmujoco-dev libqhull-dev libosmesa6-dev libeigen3-dev libopencv-dev
  # command line, config, logging, json, http
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libcpp-httplib-dev
  # topic captures: MCAP chunks are zstd- or lz4-compressed
  libzstd-dev liblz4-dev
  # tests and benchmarks; clang + compiler-rt build the MCAP reader's libFuzzer target
  libgtest-dev libgmock-dev libbenchmark-dev clang-14 libclang-rt-14-dev
  # the sources' format, checked by the suite (tests/format_check.sh)
  clang-format
  # reference tools used by tests, benchmarks and figures (plots)
  python3-numpy python3-sklearn gnuplot-nox  # (sklearn: bench/tsne_vs_sklearn.py, ward_vs_sklearn.py)
  # the labeling page: Node.js builds it (esbuild), Chromium runs its browser test
  nodejs chromium fonts-dejavu-core
  # the actors-across-hosts test: network namespaces (ip), a private /dev/shm (unshare, mount)
  iproute2 util-linux mount
  # the chaos tests: packets dropped at random and partitions (iptables), slow links (tc, in
  # iproute2)
  iptables
  # the Debian package (cpack -G DEB finds its Depends with dpkg-shlibdeps)
  dpkg-dev
  # an experiment's plan run the cluster's ways (tests/cluster_experiment_test.cc): GNU parallel,
  # and a one-node Slurm the test starts (its daemons and client; auth/none between them, so no
  # munge)
  parallel slurmctld slurmd slurm-client
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
updated=0
apt_install() {
  if ((updated == 0)); then $SUDO apt-get update -qq; updated=1; fi
  $SUDO apt-get install -y -qq --no-install-recommends "$@"
}

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} Debian packages present"
else
  echo "install-deps: installing ${missing[*]}"
  apt_install "${missing[@]}"
fi
# Debian's nodejs comes without npm (NodeSource's includes it): add Debian's npm only if needed
if ! command -v npm > /dev/null; then
  echo "install-deps: installing npm"
  apt_install npm
fi

# npm packages (the labeling page, the dashboard's, the MCAP cross-check of the tests), each
# reinstalled only when its package-lock.json changed
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
for dir in labeler/web deploy/dashboard/page tests/mcap_js; do
  stamp="$root/$dir/node_modules/.clrvis-package-lock.sha256"
  want=$(sha256sum "$root/$dir/package-lock.json" | cut -d' ' -f1)
  if [[ -f "$stamp" && "$(cat "$stamp")" == "$want" ]]; then
    echo "install-deps: npm packages of $dir present"
  else
    echo "install-deps: npm ci in $dir"
    (cd "$root/$dir" && npm ci --no-audit --no-fund --loglevel=error)
    echo "$want" > "$stamp"
  fi
done
echo "install-deps: done"
