#!/bin/bash
# SPDX-License-Identifier: MIT
# Installs missing packages, then configures and builds rkg into ${RKG_BUILD_DIR:-build}.
# Extra arguments go to cmake's configure step (e.g. -DRKG_WERROR=ON).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${RKG_BUILD_DIR:-$root/build}"
bash "$root/deploy/install-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${RKG_BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build "$build" -j"${RKG_JOBS:-$(nproc)}"
