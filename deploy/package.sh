#!/usr/bin/env bash
# Builds the Debian package of clrvis, build/package/clrvis_VERSION_ARCH.deb: the `package`
# preset (Release without -march=native, so it runs on any x86-64 host; no tests), then CPack.
# On another host: `apt install ./clrvis_*.deb` (its Depends are Debian's runtime packages).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/deploy/build.sh" package
cd "$here/build/package"
cpack -G DEB >/dev/null
ls "$here"/build/package/clrvis_*.deb
